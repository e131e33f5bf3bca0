//! Beyond the seed, only built with `coupling = "impulse+pressure"`: the wheel particles'
//! pressure, extrapolated from the water against them, and the force it exerts on them.
//! `shaders/wheel_pressure.wgsl`.

use super::kernel::{Context, Kernel, Shader};

pub struct WheelPressure {
    kernel: Kernel,
}

impl WheelPressure {
    pub fn new(context: &Context) -> WheelPressure {
        let wgsl = include_str!("../../shaders/wheel_pressure.wgsl");
        let shader = Shader::new(context, "wheel_pressure", wgsl);
        WheelPressure {
            kernel: shader.kernel(context, "wheel_pressure", &[]),
        }
    }

    /// After the pressure (step 5), before the pressure gradient (step 6).
    pub fn record(&self, pass: &mut wgpu::ComputePass, active: u32) {
        self.kernel.dispatch(pass, active);
    }
}
