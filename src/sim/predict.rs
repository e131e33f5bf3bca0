//! Step 2: gravity (and viscosity) and the escape check. `shaders/predict.wgsl`.

use super::buffers::Buffers;
use super::kernel::{groups_for, module, Access::*, Kernel};

pub struct Predict {
    kernel: Kernel,
    groups: u32,
}

impl Predict {
    pub fn new(device: &wgpu::Device, b: &Buffers, viscosity: bool) -> Predict {
        let shader = module(
            device,
            "predict",
            include_str!("../../shaders/predict.wgsl"),
            true,
        );
        let kernel = Kernel::new(
            device,
            &shader,
            "predict",
            &[
                (&b.scene, Uniform),
                (&b.cell_start, Read),
                (&b.position, ReadWrite),
                (&b.velocity, ReadWrite),
                (&b.scratch, Read),
                (&b.flow, ReadWrite),
            ],
            &[("VISCOSITY", viscosity as u8 as f64)],
        );
        Predict {
            kernel,
            groups: groups_for(b.dynamic_count),
        }
    }

    pub fn record(&self, pass: &mut wgpu::ComputePass) {
        self.kernel.dispatch(pass, self.groups);
    }
}
