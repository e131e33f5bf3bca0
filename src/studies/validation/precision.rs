//! The floor of f32: the same short run on the GPU (f32) and on the f64 CPU reference, from
//! the same initial state with the same steps, compared after every frame of ten steps. The scene is the scaled
//! cross wheel (`wheel::scaled_cross`) at l0 = 0.02 with water 0.12 deep around its lower
//! blade and the wheel turning at 3 rad/s, so that collisions, pressure and the wheel all act
//! from the first step.

use super::{set, wheel, Overrides};
use crate::gpu::Gpu;
use crate::particle::Kind;
use crate::reference::Reference;
use crate::scenario::{load, InitialState};
use crate::sim::{EachFrame, Stepper};
use anyhow::anyhow;
use std::ops::ControlFlow;

/// Differences after `step` steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Divergence {
    pub step: u64,
    pub time: f64,
    /// RMS and largest distance between the two solvers' fluid positions, in l0.
    pub position_rms: f64,
    pub position_max: f64,
    /// RMS difference of fluid pressure (Pa), and rho g h of the water's depth for scale.
    pub pressure_rms: f64,
    pub pressure_scale: f64,
    /// Wheel angle (rad) and angular velocity (rad/s) differences.
    pub wheel_angle: f64,
    pub wheel_omega: f64,
}

pub const SPACING: f64 = 0.02;

/// Simulated time per comparison: ten steps at the acoustic limit.
pub const FRAME_INTERVAL: f64 = 1.0 / 120.0;

/// `frames` frames on both solvers, compared after each; the reference takes each frame's
/// sub-steps from the GPU run's stepper, so both step alike.
pub fn run(gpu: &Gpu, frames: u32, overrides: &Overrides) -> anyhow::Result<Vec<Divergence>> {
    let mut all = wheel::scaled_cross(SPACING);
    all.extend([
        set("water.0.min", "[0.0, 0.0, 0.0]"),
        set("water.0.max", "[0.48, 0.12, 0.12]"),
        set("wheel.omega", 3.0),
        set("time.frame_interval", FRAME_INTERVAL),
    ]);
    all.extend_from_slice(overrides);
    let (scenario, _) = load("cross-drop", &all).map_err(|e| anyhow!("{e}"))?;
    let initial = InitialState::build(&scenario);
    let mut stepper = Stepper::new(gpu, &scenario, &initial)?;
    let mut reference = Reference::new(&initial, &scenario.physics);
    let c = &reference.constants;
    let pressure_scale = c.density * c.gravity.length() * 0.12;
    let mut checkpoints = Vec::new();
    let mut compare = EachFrame(
        |gpu: &Gpu, sim: &crate::sim::Simulation, frame: &crate::sim::Frame| {
            reference.advance(&frame.plan);
            checkpoints.push(divergence(&sim.snapshot(gpu), &reference, pressure_scale));
            Ok(ControlFlow::Continue(()))
        },
    );
    stepper.run(gpu, frames, &mut compare)?;
    Ok(checkpoints)
}

/// The two solvers' differences over the fluid, and in the wheel's state.
fn divergence(
    snapshot: &crate::sim::Snapshot,
    reference: &Reference,
    pressure_scale: f64,
) -> Divergence {
    let (mut position_square, mut position_max, mut pressure_square, mut count) =
        (0.0, 0.0f64, 0.0, 0);
    for i in (0..reference.position.len()).filter(|&i| reference.kind[i] == Kind::Fluid) {
        let gpu_position = glam::DVec3::from(snapshot.position[i].map(f64::from));
        let distance = (gpu_position - reference.position[i]).length() / SPACING;
        position_square += distance * distance;
        position_max = position_max.max(distance);
        pressure_square += (snapshot.pressure[i] as f64 - reference.pressure[i]).powi(2);
        count += 1;
    }
    let count = count.max(1) as f64;
    let wheel = reference.wheel.as_ref().expect("the scene has a wheel");
    let gpu_angle =
        snapshot.wheel.angle as f64 + std::f64::consts::TAU * snapshot.wheel.turns as f64;
    Divergence {
        step: reference.steps,
        time: reference.time,
        position_rms: (position_square / count).sqrt(),
        position_max,
        pressure_rms: (pressure_square / count).sqrt(),
        pressure_scale,
        wheel_angle: gpu_angle - wheel.angle,
        wheel_omega: snapshot.wheel.omega as f64 - wheel.omega,
    }
}
