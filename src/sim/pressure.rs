//! Step 5: number density and explicit pressure (eqs. 4, 8), for the moving particles and for
//! the walls near fluid. `shaders/pressure.wgsl`.

use super::kernel::{Context, Kernel, Shader};

pub struct Pressure {
    moving: Kernel,
    walls: Kernel,
    wall_base: Kernel,
    moving_count: u32,
    wall_count: u32,
}

impl Pressure {
    pub fn new(context: &Context, smooth_weight: bool) -> Pressure {
        let shader = Shader::new(
            context,
            "pressure",
            include_str!("../../shaders/pressure.wgsl"),
        );
        let weight = [("SMOOTH_WEIGHT", smooth_weight as u8 as f64)];
        Pressure {
            moving: shader.kernel(context, "moving_pressure", &weight),
            walls: shader.kernel(context, "wall_pressures", &weight),
            wall_base: shader.kernel(context, "wall_base_density", &weight),
            moving_count: context.buffers.dynamic_count,
            wall_count: context.buffers.wall_count,
        }
    }

    /// The walls' own part of their number density; once, before the first step.
    pub fn record_wall_base(&self, pass: &mut wgpu::ComputePass) {
        self.wall_base.dispatch(pass, self.wall_count);
    }

    pub fn record(&self, pass: &mut wgpu::ComputePass) {
        self.moving.dispatch(pass, self.moving_count);
        self.walls.dispatch(pass, self.wall_count);
    }
}
