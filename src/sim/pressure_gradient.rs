//! Step 6: pressure gradient and correction (eq. 9). `shaders/pressure_gradient.wgsl`.

use super::buffers::Buffers;
use super::kernel::{groups_for, module, Access::*, Kernel};

pub struct PressureGradient {
    kernel: Kernel,
    groups: u32,
}

impl PressureGradient {
    pub fn new(device: &wgpu::Device, b: &Buffers) -> PressureGradient {
        let shader = module(
            device,
            "pressure_gradient",
            include_str!("../../shaders/pressure_gradient.wgsl"),
            true,
        );
        let kernel = Kernel::new(
            device,
            &shader,
            "correct",
            &[
                (&b.scene, Uniform),
                (&b.cell_start, Read),
                (&b.position, Read),
                (&b.velocity, Read),
                (&b.wall_position, Read),
                (&b.wall_state, Read),
                (&b.neighbours, Read),
                (&b.scratch, ReadWrite),
            ],
            &[],
        );
        PressureGradient {
            kernel,
            groups: groups_for(b.dynamic_count),
        }
    }

    /// The corrected state goes to the scratch buffer; the caller copies it back.
    pub fn record(&self, pass: &mut wgpu::ComputePass) {
        self.kernel.dispatch(pass, self.groups);
    }
}
