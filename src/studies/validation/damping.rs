//! A damped settling phase for still-water cases, outside the method (METHOD.md runs
//! unchanged): between frames every moving particle's velocity is scaled by a factor, which
//! takes out the energy that the start from zero pressure and the lattice's collapse release.

use crate::gpu::Gpu;
use crate::sim::Simulation;

/// Velocities are multiplied by this once per frame while damping.
pub const FACTOR_PER_FRAME: f32 = 0.5;

/// Scale the velocity (xyz; the pressure in w is kept) of every moving particle. Meant for
/// scenes without a wheel, whose particles' velocities the wheel pass sets itself.
pub fn damp(gpu: &Gpu, simulation: &Simulation, factor: f32) {
    let velocity = &simulation.buffers.velocity;
    let bytes = 16 * simulation.buffers.dynamic_count as u64;
    let staging = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("damping readback"),
        size: bytes,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(velocity, 0, &staging, 0, bytes);
    gpu.queue.submit([encoder.finish()]);
    staging.map_async(wgpu::MapMode::Read, .., |result| {
        result.expect("mapping the damping readback failed");
    });
    gpu.device
        .poll(wgpu::PollType::wait_indefinitely())
        .expect("the GPU stopped answering");
    let mut state: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(
        &staging
            .get_mapped_range(..)
            .expect("a mapped damping readback"),
    );
    staging.unmap();
    for v in &mut state {
        for component in &mut v[..3] {
            *component *= factor;
        }
    }
    gpu.queue
        .write_buffer(velocity, 0, bytemuck::cast_slice(&state));
}
