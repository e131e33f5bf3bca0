//! The surface style's drawing pass by pass, for `bench speed`: each run of its passes from
//! the first to one of them drawn `DRAWS` times in one submission, the state held still,
//! timed by the CPU's clock (lavapipe's timestamps miss work, docs/PERFORMANCE.md); a pass
//! costs the difference between the run that ends with it and the one before.

use crate::gpu::Gpu;
use crate::render::{FrameRenderer, ParticleBuffers, SurfacePass};
use crate::sim::Simulation;
use std::time::Instant;

/// Frames drawn per submission, and rounds of every run (the median counts).
const DRAWS: u32 = 10;
const ROUNDS: usize = 5;

/// Milliseconds a frame of each surface pass, drawing `sim`'s state with `renderer` (which
/// must draw the surface style).
pub fn surface_passes(
    gpu: &Gpu,
    sim: &Simulation,
    renderer: &FrameRenderer,
) -> Vec<(SurfacePass, f64)> {
    let dynamic = ParticleBuffers::moving(sim);
    let mut times = vec![Vec::new(); SurfacePass::ALL.len()];
    for _ in 0..ROUNDS {
        for (last, samples) in SurfacePass::ALL.into_iter().zip(&mut times) {
            let started = Instant::now();
            let mut encoder = gpu.device.create_command_encoder(&Default::default());
            for _ in 0..DRAWS {
                renderer.encode_surface_until(&mut encoder, dynamic, last);
            }
            gpu.queue.submit([encoder.finish()]);
            gpu.device
                .poll(wgpu::PollType::wait_indefinitely())
                .expect("the GPU stopped answering");
            samples.push(started.elapsed().as_secs_f64() * 1e3 / DRAWS as f64);
        }
    }
    let mut before = 0.0;
    SurfacePass::ALL
        .into_iter()
        .zip(times)
        .map(|(pass, mut samples)| {
            samples.sort_by(f64::total_cmp);
            let upto = samples[samples.len() / 2];
            let ms = upto - before;
            before = upto;
            (pass, ms)
        })
        .collect()
}
