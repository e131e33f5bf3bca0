//! Step 3: collisions, and the wheel particles' angular impulses. `shaders/collision.wgsl`.

use super::kernel::{Context, Kernel, Shader};

pub struct Collision {
    kernel: Kernel,
}

impl Collision {
    pub fn new(context: &Context) -> Collision {
        let shader = Shader::new(
            context,
            "collision",
            include_str!("../../shaders/collision.wgsl"),
        );
        Collision {
            kernel: shader.kernel(context, "collide", &[]),
        }
    }

    /// The collided state goes to the scratch buffer; the caller copies it back.
    pub fn record(&self, pass: &mut wgpu::ComputePass, active: u32) {
        self.kernel.dispatch(pass, active);
    }
}
