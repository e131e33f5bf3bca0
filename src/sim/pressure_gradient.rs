//! Step 6: pressure gradient and correction (eq. 9). `shaders/pressure_gradient.wgsl`.

use super::kernel::{Context, Kernel, Shader};

pub struct PressureGradient {
    kernel: Kernel,
}

impl PressureGradient {
    pub fn new(context: &Context) -> PressureGradient {
        let wgsl = include_str!("../../shaders/pressure_gradient.wgsl");
        let shader = Shader::new(context, "pressure_gradient", wgsl);
        PressureGradient {
            kernel: shader.kernel(context, "correct", &[]),
        }
    }

    /// The corrected state goes to the scratch buffer; the caller copies it back.
    pub fn record(&self, pass: &mut wgpu::ComputePass) {
        self.kernel.dispatch_active(pass);
    }
}
