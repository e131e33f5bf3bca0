//! Step 2: gravity (and viscosity) and the escape check. `shaders/predict.wgsl`.

use super::kernel::{Context, Kernel, Shader};

pub struct Predict {
    kernel: Kernel,
}

impl Predict {
    pub fn new(context: &Context, viscosity: bool) -> Predict {
        let shader = Shader::new(
            context,
            "predict",
            include_str!("../../shaders/predict.wgsl"),
        );
        let viscosity = [("VISCOSITY", viscosity as u8 as f64)];
        Predict {
            kernel: shader.kernel(context, "predict", &viscosity),
        }
    }

    pub fn record(&self, pass: &mut wgpu::ComputePass, active: u32) {
        self.kernel.dispatch(pass, active);
    }
}
