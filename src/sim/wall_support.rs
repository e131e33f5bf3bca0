//! Between steps 5 and 6, only with `physics.wall_weight = "floor"`: each fluid particle's
//! vertical support near the side walls. `shaders/wall_support.wgsl`.

use super::kernel::{Context, Kernel, Shader};
use crate::physics::Constants;

pub struct WallSupport {
    kernel: Kernel,
}

impl WallSupport {
    pub fn new(context: &Context, constants: &Constants) -> WallSupport {
        let wgsl = include_str!("../../shaders/wall_support.wgsl");
        let shader = Shader::new(context, "wall_support", wgsl);
        let reconstructed = f64::from(u8::from(constants.viscosity_reconstruction));
        WallSupport {
            kernel: shader.kernel(
                context,
                "vertical_support",
                &[("RECONSTRUCTED", reconstructed)],
            ),
        }
    }

    pub fn record(&self, pass: &mut wgpu::ComputePass, active: u32) {
        self.kernel.dispatch(pass, active);
    }
}
