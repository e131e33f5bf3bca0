//! Between steps 5 and 6, only with `physics.viscosity_reconstruction`: the fluid's velocity
//! gradients. `shaders/velocity_gradient.wgsl`.

use super::kernel::{Context, Kernel, Shader};
use crate::physics::RECONSTRUCTION_DETERMINANT;

pub struct VelocityGradient {
    kernel: Kernel,
}

impl VelocityGradient {
    pub fn new(context: &Context) -> VelocityGradient {
        let wgsl = include_str!("../../shaders/velocity_gradient.wgsl");
        let shader = Shader::new(context, "velocity_gradient", wgsl);
        let options = [("RECONSTRUCTION_DETERMINANT", RECONSTRUCTION_DETERMINANT)];
        VelocityGradient {
            kernel: shader.kernel(context, "velocity_gradient_of", &options),
        }
    }

    pub fn record(&self, pass: &mut wgpu::ComputePass, active: u32) {
        self.kernel.dispatch(pass, active);
    }
}
