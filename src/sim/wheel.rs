//! Step 4, only built when the scene has a wheel: turn it by the collision impulses and put
//! its particles in place (seed eqs. 10-12). `shaders/wheel.wgsl`.

use super::kernel::{Context, Kernel, Shader};

pub struct Wheel {
    turn: Kernel,
    place: Kernel,
}

impl Wheel {
    pub fn new(context: &Context) -> Wheel {
        let shader = Shader::new(context, "wheel", include_str!("../../shaders/wheel.wgsl"));
        Wheel {
            turn: shader.kernel(context, "turn", &[]),
            place: shader.kernel(context, "place", &[]),
        }
    }

    pub fn record(&self, pass: &mut wgpu::ComputePass, active: u32) {
        // One workgroup sums the torques in a fixed order.
        self.turn.dispatch_groups(pass, 1);
        self.place.dispatch(pass, active);
    }
}
