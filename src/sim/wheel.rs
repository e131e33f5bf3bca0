//! Step 4, only built when the scene has a wheel: turn it by the collision impulses and put
//! its particles in place (seed eqs. 10-12). `shaders/wheel.wgsl`.

use super::buffers::Buffers;
use super::kernel::{groups_for, module, Access::*, Kernel};

pub struct Wheel {
    turn: Kernel,
    place: Kernel,
    groups: u32,
}

impl Wheel {
    pub fn new(device: &wgpu::Device, b: &Buffers) -> Wheel {
        let shader = module(
            device,
            "wheel",
            include_str!("../../shaders/wheel.wgsl"),
            true,
        );
        let buffers = [
            (&b.scene, Uniform),
            (&b.cell_start, Read),
            (&b.wheel_torque, Read),
            (&b.wheel_state, ReadWrite),
            (&b.position, ReadWrite),
            (&b.velocity, ReadWrite),
            (&b.id, Read),
            (&b.wheel_rest, Read),
        ];
        Wheel {
            turn: Kernel::new(device, &shader, "turn", &buffers, &[]),
            place: Kernel::new(device, &shader, "place", &buffers, &[]),
            groups: groups_for(b.dynamic_count),
        }
    }

    pub fn record(&self, pass: &mut wgpu::ComputePass) {
        self.turn.dispatch(pass, 1);
        self.place.dispatch(pass, self.groups);
    }
}
