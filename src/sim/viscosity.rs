//! Step 1, only built when nu > 0: the viscous Laplacian. `shaders/viscosity.wgsl`.

use super::kernel::{Context, Kernel, Shader};

pub struct Viscosity {
    kernel: Kernel,
    count: u32,
}

impl Viscosity {
    pub fn new(context: &Context) -> Viscosity {
        let wgsl = include_str!("../../shaders/viscosity.wgsl");
        let shader = Shader::new(context, "viscosity", wgsl);
        Viscosity {
            kernel: shader.kernel(context, "viscosity", &[]),
            count: context.buffers.dynamic_count,
        }
    }

    pub fn record(&self, pass: &mut wgpu::ComputePass) {
        self.kernel.dispatch(pass, self.count);
    }
}
