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
/// (the measurement examples' shaders: `examples/branch_cost.rs`, `load_cost.rs`,
/// `subgroup_cost.rs`).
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

/// Milliseconds of one dispatch of `workgroups` workgroups of `pipeline` with `group` bound:
/// the median of 5 batches of 5 (`examples/load_cost.rs`, `subgroup_cost.rs`).
pub fn dispatch_ms(
    gpu: &Gpu,
    pipeline: &wgpu::ComputePipeline,
    group: &wgpu::BindGroup,
    workgroups: u32,
) -> f64 {
    let batch = || {
        batch_ms(gpu, 5, |encoder| {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, group, &[]);
            pass.dispatch_workgroups(workgroups, 1, 1);
        })
    };
    median((0..5).map(|_| batch()).collect())
}

/// A buffer of `count` positions spread over a 3 m cube by the golden ratio, for the
/// searches' measurement examples (`examples/load_cost.rs`, `subgroup_cost.rs`), with the
/// positions themselves.
pub fn scattered_positions(gpu: &Gpu, count: u32) -> (wgpu::Buffer, Vec<[f32; 4]>) {
    let positions: Vec<[f32; 4]> = (0..count)
        .map(|i| {
            let h = (i as f32 * 0.618_034).fract();
            [
                h * 3.0,
                (h * 7.0).fract() * 3.0,
                (h * 13.0).fract() * 3.0,
                0.0,
            ]
        })
        .collect();
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("scattered positions"),
        size: 16 * u64::from(count),
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    gpu.queue
        .write_buffer(&buffer, 0, bytemuck::cast_slice(&positions));
    (buffer, positions)
}

/// The middle of `samples` (the upper one of an even count).
pub fn median(mut samples: Vec<f64>) -> f64 {
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}
