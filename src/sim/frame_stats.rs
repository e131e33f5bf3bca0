//! Once per frame: the run's health and the wheel's state in one small buffer.
//! `shaders/frame_stats.wgsl`.

use super::buffers::Buffers;
use super::kernel::{module, Access::*, Kernel};

pub struct FrameStatsPass {
    kernel: Kernel,
}

impl FrameStatsPass {
    pub fn new(device: &wgpu::Device, b: &Buffers) -> FrameStatsPass {
        let shader = module(
            device,
            "frame_stats",
            include_str!("../../shaders/frame_stats.wgsl"),
            true,
        );
        let kernel = Kernel::new(
            device,
            &shader,
            "frame_stats",
            &[
                (&b.scene, Uniform),
                (&b.cell_start, Read),
                (&b.position, Read),
                (&b.velocity, Read),
                (&b.number_density, Read),
                (&b.wheel_state, ReadWrite),
                (&b.stats, ReadWrite),
                (&b.flow, ReadWrite),
            ],
            &[],
        );
        FrameStatsPass { kernel }
    }

    pub fn record(&self, pass: &mut wgpu::ComputePass) {
        self.kernel.dispatch(pass, 1);
    }
}
