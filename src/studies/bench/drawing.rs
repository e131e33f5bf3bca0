//! The surface style's drawing pass by pass, for `bench speed`: each run of its passes from
//! the first to one of them drawn `DRAWS` times in one submission, the state held still,
//! timed by the CPU's clock (lavapipe's timestamps miss work, docs/PERFORMANCE.md); a pass
//! costs the difference between the run that ends with it and the one before. The batch
//! timer and the median serve the steps' profile in `speed.rs` too.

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
            samples.push(batch_ms(gpu, DRAWS, |encoder| {
                renderer.encode_surface_until(encoder, dynamic, last)
            }));
        }
    }
    let mut before = 0.0;
    SurfacePass::ALL
        .into_iter()
        .zip(times)
        .map(|(pass, samples)| {
            let upto = median(samples);
            let ms = upto - before;
            before = upto;
            (pass, ms)
        })
        .collect()
}

/// Wall-clock milliseconds per time of what `record` records, recorded `times` times into
/// one submission and waited for (the batches of `bench speed`'s profiles).
pub fn batch_ms(gpu: &Gpu, times: u32, mut record: impl FnMut(&mut wgpu::CommandEncoder)) -> f64 {
    let started = Instant::now();
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    for _ in 0..times {
        record(&mut encoder);
    }
    gpu.queue.submit([encoder.finish()]);
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .expect("the GPU stopped answering");
    started.elapsed().as_secs_f64() * 1e3 / times as f64
}

/// The compute pipeline of entry point `cs` of `module`, its layout derived from the shader
/// (the measurement examples' shaders, `examples/branch_cost.rs` and `load_cost.rs`).
pub fn measured_compute(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
) -> wgpu::ComputePipeline {
    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: None,
        layout: None,
        module,
        entry_point: Some("cs"),
        compilation_options: Default::default(),
        cache: None,
    })
}

/// The middle of `samples` (the upper one of an even count).
pub fn median(mut samples: Vec<f64>) -> f64 {
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}
