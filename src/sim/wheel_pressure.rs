//! Beyond the seed, only built with `coupling = "impulse+pressure"`: the wheel particles'
//! pressure, extrapolated from the water against them, and the force it exerts on them.
//! `shaders/wheel_pressure.wgsl`.

use super::buffers::Buffers;
use super::kernel::{groups_for, module, Access::*, Kernel};

pub struct WheelPressure {
    kernel: Kernel,
    groups: u32,
}

impl WheelPressure {
    pub fn new(device: &wgpu::Device, b: &Buffers) -> WheelPressure {
        let shader = module(
            device,
            "wheel_pressure",
            include_str!("../../shaders/wheel_pressure.wgsl"),
            true,
        );
        let kernel = Kernel::new(
            device,
            &shader,
            "wheel_pressure",
            &[
                (&b.scene, Uniform),
                (&b.cell_start, Read),
                (&b.position, Read),
                (&b.velocity, ReadWrite),
                (&b.id, Read),
                (&b.wheel_torque, ReadWrite),
            ],
            &[],
        );
        WheelPressure {
            kernel,
            groups: groups_for(b.dynamic_count),
        }
    }

    /// After the pressure (step 5), before the pressure gradient (step 6).
    pub fn record(&self, pass: &mut wgpu::ComputePass) {
        self.kernel.dispatch(pass, self.groups);
    }
}
