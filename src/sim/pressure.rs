//! Step 5: number density and explicit pressure (eqs. 4, 8) of the moving particles, and
//! with `wall_weight = "floor"` the fluid's vertical supports (`shaders/pressure.wgsl`), and of the wall particles near fluid where the walls are
//! particles (`shaders/wall_pressure.wgsl`).

use super::kernel::{Context, Kernel, Shader};

pub struct Pressure {
    moving: Kernel,
    /// With wall particles: their pressure, and their own part of their number density.
    walls: Option<(Kernel, Kernel)>,
    wall_count: u32,
}

impl Pressure {
    /// `wheel_density`: the wheel's pressure comes from its own number density (the seed's
    /// impulse coupling), so it is summed; `floor_weight`: each fluid particle's vertical
    /// support is gathered too (`physics.wall_weight = "floor"`).
    pub fn new(context: &Context, wheel_density: bool, floor_weight: bool) -> Pressure {
        let shader = Shader::new(
            context,
            "pressure",
            include_str!("../../shaders/pressure.wgsl"),
        );
        let options = [
            ("WHEEL_DENSITY", wheel_density as u8 as f64),
            ("FLOOR_WEIGHT", floor_weight as u8 as f64),
        ];
        let wall_count = context.buffers.wall_count;
        let walls = (wall_count > 0).then(|| {
            let wgsl = include_str!("../../shaders/wall_pressure.wgsl");
            let walls = Shader::new(context, "wall_pressure", wgsl);
            (
                walls.kernel(context, "wall_pressures", &[]),
                walls.kernel(context, "wall_base_density", &[]),
            )
        });
        Pressure {
            moving: shader.kernel(context, "moving_pressure", &options),
            walls,
            wall_count,
        }
    }

    /// The walls' own part of their number density; once, before the first step.
    pub fn record_wall_base(&self, pass: &mut wgpu::ComputePass) {
        if let Some((_, base)) = &self.walls {
            base.dispatch(pass, self.wall_count);
        }
    }

    /// A thread sums for two of the `active` particles (`pressure.wgsl`).
    pub fn record(&self, pass: &mut wgpu::ComputePass, active: u32) {
        self.moving.dispatch(pass, active.div_ceil(2));
        if let Some((pressures, _)) = &self.walls {
            pressures.dispatch(pass, self.wall_count);
        }
    }
}
