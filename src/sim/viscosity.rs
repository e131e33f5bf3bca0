//! Step 1, only built when nu > 0: the viscous Laplacian. `shaders/viscosity.wgsl`.

use super::kernel::{Context, Kernel, Shader};

pub struct Viscosity {
    kernel: Kernel,
}

impl Viscosity {
    pub fn new(context: &Context) -> Viscosity {
        let wgsl = include_str!("../../shaders/viscosity.wgsl");
        let shader = Shader::new(context, "viscosity", wgsl);
        Viscosity {
            kernel: shader.kernel(context, "viscosity", &[]),
        }
    }

    pub fn record(&self, pass: &mut wgpu::ComputePass, active: u32) {
        self.kernel.dispatch(pass, active);
    }
}
