//! Step 5: number density and explicit pressure (eqs. 4, 8), for the moving particles and for
//! the walls near fluid. `shaders/pressure.wgsl`.

use super::buffers::Buffers;
use super::kernel::{groups_for, module, Access::*, Kernel};

pub struct Pressure {
    moving: Kernel,
    walls: Kernel,
    wall_base: Kernel,
    moving_groups: u32,
    wall_groups: u32,
}

impl Pressure {
    pub fn new(device: &wgpu::Device, b: &Buffers, smooth_weight: bool) -> Pressure {
        let shader = module(
            device,
            "pressure",
            include_str!("../../shaders/pressure.wgsl"),
            true,
        );
        let buffers = [
            (&b.scene, Uniform),
            (&b.cell_start, Read),
            (&b.position, Read),
            (&b.velocity, ReadWrite),
            (&b.number_density, ReadWrite),
            (&b.wall_position, Read),
            (&b.wall_state, ReadWrite),
            (&b.wall_near_fluid, ReadWrite),
            (&b.neighbours, ReadWrite),
        ];
        let weight = [("SMOOTH_WEIGHT", smooth_weight as u8 as f64)];
        Pressure {
            moving: Kernel::new(device, &shader, "moving_pressure", &buffers, &weight),
            walls: Kernel::new(device, &shader, "wall_pressures", &buffers, &weight),
            wall_base: Kernel::new(device, &shader, "wall_base_density", &buffers, &weight),
            moving_groups: groups_for(b.dynamic_count),
            wall_groups: groups_for(b.wall_count),
        }
    }

    /// The walls' own part of their number density; once, before the first step.
    pub fn record_wall_base(&self, pass: &mut wgpu::ComputePass) {
        self.wall_base.dispatch(pass, self.wall_groups);
    }

    pub fn record(&self, pass: &mut wgpu::ComputePass) {
        self.moving.dispatch(pass, self.moving_groups);
        self.walls.dispatch(pass, self.wall_groups);
    }
}
