//! Step 6: pressure gradient and correction (eq. 9). `shaders/pressure_gradient.wgsl`.

use super::kernel::{Context, Kernel, Shader};
use crate::physics::{Constants, INTERIOR_DETERMINANT};

pub struct PressureGradient {
    kernel: Kernel,
}

impl PressureGradient {
    /// With the gradient's form, its correction, the shifting, the artificial viscosity
    /// and the walls' share of the weight that `constants` ask for.
    pub fn new(context: &Context, constants: &Constants) -> PressureGradient {
        let wgsl = include_str!("../../shaders/pressure_gradient.wgsl");
        let shader = Shader::new(context, "pressure_gradient", wgsl);
        let options = [
            (
                "CORRECTED",
                f64::from(u8::from(constants.gradient_correction)),
            ),
            (
                "SYMMETRIC",
                f64::from(u8::from(constants.symmetric_gradient())),
            ),
            ("SHIFTING", constants.shifting),
            ("ARTIFICIAL_VISCOSITY", constants.artificial_viscosity),
            (
                "RECONSTRUCTED",
                f64::from(u8::from(constants.viscosity_reconstruction)),
            ),
            ("INTERIOR_DETERMINANT", INTERIOR_DETERMINANT),
            (
                "FLOOR_WEIGHT",
                f64::from(u8::from(constants.floor_holds_weight())),
            ),
        ];
        PressureGradient {
            kernel: shader.kernel(context, "correct", &options),
        }
    }

    /// The corrected state goes to the scratch buffer; the caller copies it back.
    pub fn record(&self, pass: &mut wgpu::ComputePass, active: u32) {
        self.kernel.dispatch(pass, active);
    }
}
