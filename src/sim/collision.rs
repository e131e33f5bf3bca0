//! Step 3: collisions, and the wheel particles' angular impulses. `shaders/collision.wgsl`.

use super::buffers::Buffers;
use super::kernel::{groups_for, module, Access::*, Kernel};

pub struct Collision {
    kernel: Kernel,
    groups: u32,
}

impl Collision {
    pub fn new(device: &wgpu::Device, b: &Buffers) -> Collision {
        let shader = module(
            device,
            "collision",
            include_str!("../../shaders/collision.wgsl"),
            true,
        );
        let kernel = Kernel::new(
            device,
            &shader,
            "collide",
            &[
                (&b.scene, Uniform),
                (&b.cell_start, Read),
                (&b.position, Read),
                (&b.velocity, Read),
                (&b.id, Read),
                (&b.wall_position, Read),
                (&b.scratch, ReadWrite),
                (&b.wheel_torque, ReadWrite),
            ],
            &[],
        );
        Collision {
            kernel,
            groups: groups_for(b.dynamic_count),
        }
    }

    /// The collided state goes to the scratch buffer; the caller copies it back.
    pub fn record(&self, pass: &mut wgpu::ComputePass) {
        self.kernel.dispatch(pass, self.groups);
    }
}
