//! The one frame loop. A `Stepper` plans each frame's time step (`FramePlan`, the only place
//! that computes dt), records the frame's sub-steps and its statistics into one command
//! buffer and whatever its sink draws into a second, reads back only the statistics, checks
//! the run's health, and hands the frame to the sink: at once, or, when the sink lets it
//! wait, after the next frame is submitted, so that the device draws it while the CPU plans
//! the next. Rendering, files, checkpoints and every study's measurements are sinks; none of
//! them steps the simulation itself.

use super::buffers::FrameStats;
use super::checkpoint::{Checkpoint, CheckpointError};
use super::health::{Bounds, Trouble};
use super::{Pass, SimError, Simulation};
use crate::gpu::Gpu;
use crate::physics::Constants;
use crate::scenario::{InitialState, Scenario, Time};
use std::ops::ControlFlow;

/// One frame's time step: the largest dt within both Courant limits that divides the frame
/// interval into a whole number of equal sub-steps (docs/METHOD.md, "the time step").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FramePlan {
    pub substeps: u32,
    pub dt: f64,
    /// The fastest speed at the frame's start that the plan respects (m/s).
    pub speed: f64,
    /// The sub-steps each limit alone would ask for; `substeps` is the larger.
    pub flow_substeps: u32,
    pub acoustic_substeps: u32,
}

impl FramePlan {
    /// The plan for a frame that starts with `speed` as its fastest speed (|u|max, or a
    /// blade tip or the inflow if faster). Speeds may grow by |g| T within the frame, so
    /// that is added.
    pub fn new(time: &Time, constants: &Constants, speed: f64) -> FramePlan {
        let l0 = constants.spacing;
        let interval = time.frame_interval;
        let fastest = speed + constants.gravity.length() * interval;
        let dt_flow = if fastest > 0.0 {
            time.courant_flow * l0 / fastest
        } else {
            f64::INFINITY
        };
        let dt_acoustic = time.courant_acoustic * l0 / constants.sound_speed;
        let count = |dt: f64| (interval / dt).ceil().max(1.0) as u32;
        let substeps = count(dt_flow.min(dt_acoustic));
        FramePlan {
            substeps,
            dt: interval / substeps as f64,
            speed,
            flow_substeps: count(dt_flow),
            acoustic_substeps: count(dt_acoustic),
        }
    }

    /// A frame without steps: the state as it is (a render's frame 0).
    pub const STILL: FramePlan = FramePlan {
        substeps: 0,
        dt: 0.0,
        speed: 0.0,
        flow_substeps: 0,
        acoustic_substeps: 0,
    };
}

/// A frame as the stepper produced it.
#[derive(Debug, Clone)]
pub struct Frame {
    /// 0 for the first frame of the run (a resumed run continues the count).
    pub index: u32,
    /// Simulated time at the frame's end (s): the sum of the steps' dt.
    pub time: f64,
    pub plan: FramePlan,
    pub stats: FrameStats,
    /// The statistics of the frame before (of the initial state before the first).
    pub previous: FrameStats,
    /// The first health bound the state broke; the stepper stops after such a frame.
    pub trouble: Option<Trouble>,
    /// Steps since the start at the frame's end (a resumed run continues the count).
    pub steps: u64,
    /// The submission holding what the sink recorded for the frame (its drawing), which
    /// the sink waits for before it reads the frame's image back.
    pub drawn: wgpu::SubmissionIndex,
}

/// What a caller does with the frames: draws them, writes files, measures.
pub trait FrameSink {
    /// Record the sink's commands for frame `index` (drawing, and the copy of the image for
    /// readback), submitted after the frame's steps and statistics.
    fn record(&mut self, _sim: &Simulation, _index: u32, _encoder: &mut wgpu::CommandEncoder) {}

    /// Whether frame `index` (healthy, its statistics read) may wait for `frame` until the
    /// next frame's commands are on the device, so that the device draws this one while
    /// the CPU records the next. `frame` then reads nothing of the simulation but the
    /// frame's own image and does not break the run. Default: no.
    fn can_wait(&mut self, _index: u32) -> bool {
        false
    }

    /// The frame's statistics are read back (its drawing may still be running: wait for
    /// `Frame::drawn` before reading it back). Break to stop the run after this frame.
    fn frame(
        &mut self,
        gpu: &Gpu,
        sim: &Simulation,
        frame: &Frame,
    ) -> anyhow::Result<ControlFlow<()>>;
}

/// A sink that only lets the frames pass (a run whose caller looks at the end state).
pub struct NoSink;

impl FrameSink for NoSink {
    fn frame(&mut self, _: &Gpu, _: &Simulation, _: &Frame) -> anyhow::Result<ControlFlow<()>> {
        Ok(ControlFlow::Continue(()))
    }
}

/// A closure as a sink that draws nothing.
pub struct EachFrame<F>(pub F);

impl<F> FrameSink for EachFrame<F>
where
    F: FnMut(&Gpu, &Simulation, &Frame) -> anyhow::Result<ControlFlow<()>>,
{
    fn frame(
        &mut self,
        gpu: &Gpu,
        sim: &Simulation,
        frame: &Frame,
    ) -> anyhow::Result<ControlFlow<()>> {
        (self.0)(gpu, sim, frame)
    }
}

/// How a run of frames ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Ending {
    /// Every frame asked for was made.
    Done,
    /// The sink stopped the run after frame `index`.
    Stopped { index: u32 },
    /// Frame `index` broke a health bound.
    Failed { index: u32, trouble: Trouble },
}

/// A scene on the device and its frame clock.
pub struct Stepper {
    pub sim: Simulation,
    time: Time,
    bounds: Bounds,
    /// The last frame's statistics: its speeds choose the next frame's dt.
    stats: FrameStats,
    /// The index of the next frame.
    next: u32,
}

impl Stepper {
    /// The scene of `initial` (built from `scenario`) on the device, at time zero.
    pub fn new(
        gpu: &Gpu,
        scenario: &Scenario,
        initial: &InitialState,
    ) -> Result<Stepper, SimError> {
        let sim = Simulation::new(gpu, initial, &scenario.physics)?;
        let bounds = Bounds::for_scene(scenario, initial, &sim.constants);
        let stats = sim.current_stats(gpu);
        Ok(Stepper {
            sim,
            time: scenario.time.clone(),
            bounds,
            stats,
            next: 0,
        })
    }

    /// Continue from a checkpoint of the same scene: the next frame is the checkpoint's.
    pub fn resume(&mut self, gpu: &Gpu, checkpoint: &Checkpoint) -> Result<(), CheckpointError> {
        self.sim.restore(gpu, checkpoint)?;
        self.stats = checkpoint.stats;
        self.next = checkpoint.next_frame;
        Ok(())
    }

    /// Simulated seconds per frame.
    pub fn frame_interval(&self) -> f64 {
        self.time.frame_interval
    }

    /// The plan of the next frame.
    pub fn plan(&self) -> FramePlan {
        let speed = self.sim.planning_speed(&self.stats);
        FramePlan::new(&self.time, &self.sim.constants, speed)
    }

    /// The last frame's statistics (the initial state's before any frame).
    pub fn stats(&self) -> &FrameStats {
        &self.stats
    }

    /// The index of the next frame.
    pub fn next_frame(&self) -> u32 {
        self.next
    }

    pub fn bounds(&self) -> &Bounds {
        &self.bounds
    }

    /// The next frame: `plan()`'s sub-steps and the statistics in one submission, the
    /// sink's commands in the next.
    pub fn advance(&mut self, gpu: &Gpu, sink: &mut impl FrameSink) -> anyhow::Result<Frame> {
        self.make(gpu, self.plan(), sink)
    }

    fn make(
        &mut self,
        gpu: &Gpu,
        plan: FramePlan,
        sink: &mut impl FrameSink,
    ) -> anyhow::Result<Frame> {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        if plan.substeps > 0 {
            let interval = self.time.frame_interval;
            let travel = (plan.speed + self.sim.constants.gravity.length() * interval) * interval;
            self.sim.fit_grid(&gpu.queue, &self.stats, travel);
            self.sim.bound_active(&self.stats);
            self.sim.set_dt(&gpu.queue, plan.dt);
            if self.sim.has(Pass::Viscosity) {
                // The viscosity of the first step searches the frame's grid.
                self.sim.encode_pass(&mut encoder, Pass::Grid);
            }
            for _ in 0..plan.substeps {
                self.sim.encode_step(&gpu.queue, &mut encoder);
            }
        }
        self.sim.encode_frame_stats(&mut encoder);
        let stepped = gpu.queue.submit([encoder.finish()]);
        // The drawing in a submission of its own, so that the statistics need not wait for it.
        let mut drawing = gpu.device.create_command_encoder(&Default::default());
        sink.record(&self.sim, self.next, &mut drawing);
        let drawn = gpu.queue.submit([drawing.finish()]);
        let stats = self.sim.read_frame_stats(&gpu.device, Some(stepped));
        debug_assert!(
            self.sim.buffers.dynamic_count - stats.inactive <= self.sim.active_bound,
            "the steps dispatched fewer threads than there are active particles"
        );
        let frame = Frame {
            index: self.next,
            time: self.sim.time,
            plan,
            stats,
            previous: std::mem::replace(&mut self.stats, stats),
            trouble: self.bounds.check(&stats).err(),
            steps: self.sim.steps,
            drawn,
        };
        self.next += 1;
        Ok(frame)
    }

    /// Frames until the run has `until` frames (index `until - 1` is the last), the sink
    /// breaks, or a frame breaks a health bound. The sink sees every frame, the failing one
    /// too.
    pub fn run(
        &mut self,
        gpu: &Gpu,
        until: u32,
        sink: &mut impl FrameSink,
    ) -> anyhow::Result<Ending> {
        self.run_while(gpu, sink, |stepper| stepper.next < until)
    }

    /// Frames until the simulated time reaches `until` (s), within half a frame.
    pub fn run_until(
        &mut self,
        gpu: &Gpu,
        until: f64,
        sink: &mut impl FrameSink,
    ) -> anyhow::Result<Ending> {
        let half_frame = 0.5 * self.time.frame_interval;
        self.run_while(gpu, sink, |stepper| stepper.sim.time < until - half_frame)
    }

    /// Frames while `more`. A frame the sink lets wait (`FrameSink::can_wait`) goes to it
    /// after the next frame is submitted, so that the device draws it while the CPU plans
    /// and records the next one.
    fn run_while(
        &mut self,
        gpu: &Gpu,
        sink: &mut impl FrameSink,
        more: impl Fn(&Stepper) -> bool,
    ) -> anyhow::Result<Ending> {
        let mut waiting: Option<Frame> = None;
        while more(self) {
            let frame = self.make(gpu, self.plan(), sink)?;
            if let Some(earlier) = waiting.take() {
                if let Some(ending) = hand(gpu, &self.sim, earlier, sink)? {
                    return Ok(ending);
                }
            }
            if frame.trouble.is_none() && sink.can_wait(frame.index) {
                waiting = Some(frame);
            } else if let Some(ending) = hand(gpu, &self.sim, frame, sink)? {
                return Ok(ending);
            }
        }
        if let Some(last) = waiting {
            if let Some(ending) = hand(gpu, &self.sim, last, sink)? {
                return Ok(ending);
            }
        }
        Ok(Ending::Done)
    }

    /// The state as it is, as the next frame (no steps: a render's frame 0), through the
    /// sink; how the run ended if it ends here.
    pub fn show(&mut self, gpu: &Gpu, sink: &mut impl FrameSink) -> anyhow::Result<Option<Ending>> {
        let frame = self.make(gpu, FramePlan::STILL, sink)?;
        hand(gpu, &self.sim, frame, sink)
    }
}

/// Give `frame` to the sink; how the run ended if it ends here.
fn hand(
    gpu: &Gpu,
    sim: &Simulation,
    frame: Frame,
    sink: &mut impl FrameSink,
) -> anyhow::Result<Option<Ending>> {
    let flow = sink.frame(gpu, sim, &frame)?;
    Ok(match frame.trouble {
        Some(trouble) => Some(Ending::Failed {
            index: frame.index,
            trouble,
        }),
        None if flow.is_break() => Some(Ending::Stopped { index: frame.index }),
        None => None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Physics;

    #[test]
    fn substeps_land_on_the_frame_and_respect_both_limits() {
        let c = Constants::new(&Physics::default(), 0.01);
        let time = Time::default();
        let plan = FramePlan::new(&time, &c, 1.5);
        assert!((plan.substeps as f64 * plan.dt - time.frame_interval).abs() < 1e-15);
        assert!(plan.dt * 12.0 / 0.01 <= time.courant_acoustic + 1e-12);
        assert!(plan.dt * (1.5 + 9.8 * time.frame_interval) / 0.01 <= time.courant_flow + 1e-12);
        assert_eq!(
            plan.substeps,
            plan.flow_substeps.max(plan.acoustic_substeps)
        );
        // At rest, sound sets the step: 1/60 s at dt <= 0.5 l0 / c.
        let still = FramePlan::new(&time, &c, 0.0);
        assert_eq!(still.acoustic_substeps, 40);
        assert_eq!(still.substeps, 40);
        assert!(still.flow_substeps < 40);
    }
}
