//! One headless run of a shipped scenario: frames advanced by the stepper, each frame's
//! statistics checked against the health bounds, wall time of the frames counted.

use crate::gpu::Gpu;
use crate::particle::Kind;
use crate::scenario::{load, InitialState, Scenario};
use crate::sim::{Ending, FrameStats, NoSink, Simulation, Snapshot, Stepper};
use anyhow::{anyhow, Context};
use std::time::{Duration, Instant};

/// What a run cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cost {
    pub fluid_particles: usize,
    /// Every particle: fluid, wheel and wall.
    pub particles: usize,
    pub steps: u64,
    pub simulated_seconds: f64,
    /// Wall time of the frames' submissions and statistics readbacks, without set-up,
    /// snapshots and analysis.
    pub wall_seconds: f64,
}

impl Cost {
    /// Fluid particles times steps per wall second.
    pub fn particle_steps_per_second(&self) -> f64 {
        self.fluid_particles as f64 * self.steps as f64 / self.wall_seconds
    }

    /// Simulated seconds per wall second.
    pub fn speed(&self) -> f64 {
        self.simulated_seconds / self.wall_seconds
    }
}

pub struct Run {
    pub scenario: Scenario,
    pub initial: InitialState,
    stepper: Stepper,
    /// Statistics of the last frame (of the initial state before the first).
    pub stats: FrameStats,
    wall: Duration,
}

impl Run {
    /// Load `scenarios/NAME.toml` with the overrides and put it on the device.
    pub fn start(gpu: &Gpu, name: &str, overrides: &[(String, String)]) -> anyhow::Result<Run> {
        let (scenario, _) = load(name, overrides).map_err(|e| anyhow!("{e}"))?;
        let initial = InitialState::build(&scenario);
        let stepper = Stepper::new(gpu, &scenario, &initial)?;
        let stats = *stepper.stats();
        Ok(Run {
            scenario,
            initial,
            stepper,
            stats,
            wall: Duration::ZERO,
        })
    }

    pub fn simulation(&self) -> &Simulation {
        &self.stepper.sim
    }

    /// Advance one frame of `time.frame_interval`; a run that breaks a health bound stops
    /// here with the bound's message.
    pub fn frame(&mut self, gpu: &Gpu) -> anyhow::Result<FrameStats> {
        let start = Instant::now();
        let next = self.stepper.next_frame() + 1;
        let ending = self.stepper.run(gpu, next, &mut NoSink)?;
        self.wall += start.elapsed();
        self.stats = *self.stepper.stats();
        if let Ending::Failed { trouble: t, .. } = ending {
            return Err(anyhow!("{}: {} ({})", t.check, t.detail, t.advice))
                .with_context(|| format!("at t = {:.4} s", self.stepper.sim.time));
        }
        Ok(self.stats)
    }

    /// Advance frames until the simulated time reaches `until` (s).
    pub fn run_until(&mut self, gpu: &Gpu, until: f64) -> anyhow::Result<()> {
        let half_frame = 0.5 * self.scenario.time.frame_interval;
        while self.stepper.sim.time < until - half_frame {
            self.frame(gpu)?;
        }
        Ok(())
    }

    pub fn snapshot(&self, gpu: &Gpu) -> Snapshot {
        self.stepper.sim.snapshot(gpu)
    }

    pub fn spacing(&self) -> f64 {
        self.initial.spacing
    }

    pub fn cost(&self) -> Cost {
        Cost {
            fluid_particles: self.initial.count(Kind::Fluid),
            particles: self.initial.position.len(),
            steps: self.stepper.sim.steps,
            simulated_seconds: self.stepper.sim.time,
            wall_seconds: self.wall.as_secs_f64(),
        }
    }
}
