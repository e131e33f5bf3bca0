//! Once per frame: the run's health and the wheel's state in one small buffer.
//! `shaders/frame_stats.wgsl`.

use super::kernel::{Context, Kernel, Shader};

pub struct FrameStatsPass {
    kernel: Kernel,
}

impl FrameStatsPass {
    pub fn new(context: &Context) -> FrameStatsPass {
        let wgsl = include_str!("../../shaders/frame_stats.wgsl");
        let shader = Shader::new(context, "frame_stats", wgsl);
        FrameStatsPass {
            kernel: shader.kernel(context, "frame_stats", &[]),
        }
    }

    pub fn record(&self, pass: &mut wgpu::ComputePass) {
        // One workgroup reduces in a fixed order.
        self.kernel.dispatch_groups(pass, 1);
    }
}
