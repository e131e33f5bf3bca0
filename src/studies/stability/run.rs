//! A run of a scene checked on every frame: `sim::Bounds` on the frame's statistics, the
//! particles that escaped, and the Courant numbers the run actually stepped at.

use crate::gpu::Gpu;
use crate::scenario::{InitialState, Scenario};
use crate::sim::{EachFrame, Ending, FrameStats, Stepper, Trouble};
use std::ops::ControlFlow;
use std::time::Instant;

/// One frame as the run saw it.
pub struct Frame<'a> {
    pub index: u32,
    /// Simulated time at the frame's end (s).
    pub time: f64,
    pub stats: &'a FrameStats,
    pub substeps: u32,
    pub dt: f64,
}

/// How a checked run went.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    pub frames: u32,
    pub steps: u64,
    /// The first health failure and the frame it came on; the run stops there.
    pub trouble: Option<(u32, Trouble)>,
    /// Fluid particles at the start.
    pub fluid: u32,
    /// Fluid particles that have left the domain, at the end.
    pub escaped: u32,
    /// Largest over the frames' ends.
    pub max_speed: f64,
    pub max_density_ratio: f64,
    /// Largest dt c / l0 and dt |u|max / l0 stepped at (|u|max at either end of the frame).
    pub acoustic_number: f64,
    pub flow_number: f64,
    /// Frames in which that limit alone asked for more sub-steps than the other: raising a
    /// number that never did leaves the run unchanged.
    pub acoustic_limited: u32,
    pub flow_limited: u32,
    /// Wall-clock seconds.
    pub seconds: f64,
}

impl Outcome {
    /// The health failure in a few words, or "-".
    pub fn health(&self) -> String {
        self.trouble.as_ref().map_or("-".into(), |(frame, t)| {
            format!("{} at frame {frame}", t.check)
        })
    }
}

/// Run `frames` frames of the scene from `initial` through the stepper, whose health check
/// (`sim::Bounds`) stops the run at the first failure. `each` sees every frame, the failing
/// one too; the run also stops when `each` breaks.
pub fn run(
    gpu: &Gpu,
    scenario: &Scenario,
    initial: &InitialState,
    frames: u32,
    mut each: impl FnMut(&Frame) -> ControlFlow<()>,
) -> anyhow::Result<Outcome> {
    let started = Instant::now();
    let mut stepper = Stepper::new(gpu, scenario, initial)?;
    let start = *stepper.stats();
    let l0 = initial.spacing;
    let c = stepper.sim.constants.sound_speed;
    let mut outcome = Outcome {
        frames: 0,
        steps: 0,
        trouble: None,
        fluid: start.fluid,
        escaped: start.escaped,
        max_speed: start.max_speed as f64,
        max_density_ratio: start.max_density_ratio as f64,
        acoustic_number: 0.0,
        flow_number: 0.0,
        acoustic_limited: 0,
        flow_limited: 0,
        seconds: 0.0,
    };
    let mut record = |frame: &crate::sim::Frame| {
        let (plan, stats) = (&frame.plan, &frame.stats);
        outcome.frames += 1;
        outcome.steps += plan.substeps as u64;
        outcome.escaped = stats.escaped;
        outcome.max_speed = outcome.max_speed.max(stats.max_speed as f64);
        outcome.max_density_ratio = outcome
            .max_density_ratio
            .max(stats.max_density_ratio as f64);
        outcome.acoustic_number = outcome.acoustic_number.max(plan.dt * c / l0);
        let fastest = plan.speed.max(stats.max_speed as f64);
        outcome.flow_number = outcome.flow_number.max(plan.dt * fastest / l0);
        outcome.acoustic_limited += (plan.acoustic_substeps > plan.flow_substeps) as u32;
        outcome.flow_limited += (plan.flow_substeps > plan.acoustic_substeps) as u32;
        Ok(each(&Frame {
            index: frame.index,
            time: frame.time,
            stats,
            substeps: plan.substeps,
            dt: plan.dt,
        }))
    };
    let ending = stepper.run(
        gpu,
        frames,
        &mut EachFrame(|_: &Gpu, _: &_, frame: &crate::sim::Frame| record(frame)),
    )?;
    if let Ending::Failed { index, trouble } = ending {
        outcome.trouble = Some((index, trouble));
    }
    outcome.seconds = started.elapsed().as_secs_f64();
    Ok(outcome)
}
