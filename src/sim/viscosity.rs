//! Step 1, only built when nu > 0: the viscous Laplacian. `shaders/viscosity.wgsl`.

use super::buffers::Buffers;
use super::kernel::{groups_for, module, Access::*, Kernel};

pub struct Viscosity {
    kernel: Kernel,
    groups: u32,
}

impl Viscosity {
    pub fn new(device: &wgpu::Device, b: &Buffers, smooth_weight: bool) -> Viscosity {
        let shader = module(
            device,
            "viscosity",
            include_str!("../../shaders/viscosity.wgsl"),
            true,
        );
        let kernel = Kernel::new(
            device,
            &shader,
            "viscosity",
            &[
                (&b.scene, Uniform),
                (&b.cell_start, Read),
                (&b.position, Read),
                (&b.velocity, Read),
                (&b.wall_position, Read),
                (&b.scratch, ReadWrite),
            ],
            &[("SMOOTH_WEIGHT", smooth_weight as u8 as f64)],
        );
        Viscosity {
            kernel,
            groups: groups_for(b.dynamic_count),
        }
    }

    pub fn record(&self, pass: &mut wgpu::ComputePass) {
        self.kernel.dispatch(pass, self.groups);
    }
}
