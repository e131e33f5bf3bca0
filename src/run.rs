//! `render`: a scenario in, PNG frames, logs and a video out. The frame loop records all of a
//! frame's sub-steps into one command buffer, then the frame statistics and the drawing, and
//! reads back only those; PNGs are encoded on worker threads while the GPU computes on.

use crate::gpu::Gpu;
use crate::health::Bounds;
use crate::output::csv::{CsvLog, StatsRow, WheelRow};
use crate::output::video::{self, VideoError};
use crate::output::vtk::{self, PvdSeries};
use crate::output::{OutputFolder, PngWriter};
use crate::particle::Kind;
use crate::physics::{frame_substeps, hydraulic_power};
use crate::render::{FrameRenderer, ParticleBuffers, View};
use crate::scenario::{self, InitialState, Scenario};
use crate::sim::{Checkpoint, FrameStats, Simulation, Snapshot};
use anyhow::{bail, Context};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::OnceLock;
use std::time::Instant;

#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    pub scenario: String,
    pub frames: Option<u32>,
    pub out: Option<PathBuf>,
    pub overrides: Vec<(String, String)>,
    pub no_video: bool,
    pub force: bool,
    pub export_every: Option<u32>,
    /// Continue the interrupted run in the output folder from its last checkpoint.
    pub resume: bool,
    /// Frames between checkpoints; `CHECKPOINT_EVERY` when not given.
    pub checkpoint_every: Option<u32>,
    /// Print nothing but errors (tests).
    pub quiet: bool,
}

#[derive(Debug, Clone)]
pub struct Summary {
    pub out: PathBuf,
    pub frames: u32,
    pub steps: u64,
    pub fluid: usize,
    /// Inactive particles held for the inflow.
    pub pool: usize,
    pub walls: usize,
    pub wheel: usize,
    pub wall_seconds: f64,
    pub simulated_seconds: f64,
    /// Fluid particles times steps, per second of the frame loop.
    pub fluid_steps_per_second: f64,
    /// All particles (fluid, wheel, walls) times steps, per second.
    pub particle_steps_per_second: f64,
    pub video: Option<PathBuf>,
    /// Why there is no video, with the command to make it later.
    pub video_note: Option<String>,
}

impl std::fmt::Display for Summary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "particles: {} fluid", self.fluid)?;
        if self.pool > 0 {
            write!(f, " (and {} held for the inflow)", self.pool)?;
        }
        writeln!(f, ", {} wall, {} wheel", self.walls, self.wheel)?;
        writeln!(
            f,
            "{} frames, {} steps, {:.3} s simulated in {:.1} s ({:.3} simulated s per s)",
            self.frames,
            self.steps,
            self.simulated_seconds,
            self.wall_seconds,
            self.simulated_seconds / self.wall_seconds
        )?;
        writeln!(
            f,
            "throughput: {:.3e} fluid-particle-steps/s, {:.3e} all-particle-steps/s",
            self.fluid_steps_per_second, self.particle_steps_per_second
        )?;
        write!(
            f,
            "frames, wheel.csv, stats.csv, scenario.toml: {}",
            self.out.display()
        )?;
        match (&self.video, &self.video_note) {
            (Some(v), _) => write!(f, "\nvideo: {}", v.display()),
            (None, Some(note)) => write!(f, "\n{note}"),
            (None, None) => Ok(()),
        }
    }
}

/// The scenario's name: the file's stem.
fn scenario_name(path: &std::path::Path) -> String {
    path.file_stem()
        .map_or("scenario".into(), |s| s.to_string_lossy().into_owned())
}

fn progress(frames: u32, quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::new(frames as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:30} frame {pos}/{len} {msg} [{elapsed_precise}, ETA {eta}]",
        )
        .expect("a valid progress template"),
    );
    bar
}

fn vtk_snapshot<'a>(
    snapshot: &'a Snapshot,
    time: f64,
    ratio: &'a [f32],
    kind: &'a [u32],
) -> vtk::Snapshot<'a> {
    vtk::Snapshot {
        time,
        position: &snapshot.position,
        velocity: &snapshot.velocity,
        pressure: &snapshot.pressure,
        density_ratio: ratio,
        kind,
    }
}

/// Write the particle state as a `.vtu` file (at a failure, or for `--export-every`).
fn export(
    sim: &Simulation,
    gpu: &Gpu,
    time: f64,
    write: impl FnOnce(&vtk::Snapshot) -> anyhow::Result<PathBuf>,
) -> anyhow::Result<PathBuf> {
    let snapshot = sim.snapshot(gpu);
    let n0 = sim.constants.n0_density as f32;
    let ratio: Vec<f32> = snapshot.number_density.iter().map(|n| n / n0).collect();
    let kind: Vec<u32> = snapshot.kind.iter().map(|&k| k as u32).collect();
    write(&vtk_snapshot(&snapshot, time, &ratio, &kind))
}

/// Frames between checkpoints (`checkpoint.bin`, for `--resume`).
pub const CHECKPOINT_EVERY: u32 = 50;

const CHECKPOINT_FILE: &str = "checkpoint.bin";

/// Set by Ctrl-C: the frame loop stops cleanly after the current frame.
fn interrupted() -> &'static AtomicBool {
    static FLAG: OnceLock<&'static AtomicBool> = OnceLock::new();
    FLAG.get_or_init(|| {
        let flag: &'static AtomicBool = Box::leak(Box::new(AtomicBool::new(false)));
        // A second handler cannot be set (another run in this process set it): keep going.
        let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
        flag
    })
}

/// The scenario, its output folder and where the frame loop starts.
struct Start {
    scenario: Scenario,
    source: PathBuf,
    folder: OutputFolder,
    checkpoint: Option<Checkpoint>,
}

fn start(options: &RunOptions) -> anyhow::Result<Start> {
    let name = scenario_name(&scenario::resolve_path(&options.scenario));
    let out = options
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&name));
    if options.resume {
        // The run continues with the scenario it started with (overrides on top).
        let saved = out.join("scenario.toml");
        let (mut scenario, _) =
            scenario::load(saved.to_str().unwrap_or_default(), &options.overrides)
                .context("--resume needs the scenario.toml of the interrupted run")?;
        if let Some(frames) = options.frames {
            scenario.time.frames = frames;
        }
        let folder = OutputFolder::reopen(&out)?;
        let checkpoint = Checkpoint::read(&out.join(CHECKPOINT_FILE)).with_context(|| {
            format!(
                "nothing to resume in {}: start the run again without --resume",
                out.display()
            )
        })?;
        return Ok(Start {
            scenario,
            source: saved,
            folder,
            checkpoint: Some(checkpoint),
        });
    }
    let (mut scenario, source) = scenario::load(&options.scenario, &options.overrides)?;
    if let Some(frames) = options.frames {
        scenario.time.frames = frames;
    }
    let folder = OutputFolder::prepare(&out, options.force)?;
    std::fs::remove_file(out.join(CHECKPOINT_FILE)).ok();
    folder.write_scenario(&scenario)?;
    Ok(Start {
        scenario,
        source: source.path,
        folder,
        checkpoint: None,
    })
}

pub fn run(options: &RunOptions) -> anyhow::Result<Summary> {
    if options.frames == Some(0) {
        bail!("--frames 0: there is nothing to render. Fix: ask for one frame or more");
    }
    let Start {
        scenario,
        source,
        folder,
        checkpoint,
    } = start(options)?;
    let out = folder.root().to_path_buf();
    let resume_hint = format!("render --resume --out {}", out.display());

    let gpu = Gpu::new()?;
    let (moving, walls) = scenario::estimate_counts(&scenario);
    crate::sim::check_capacity(&gpu, moving, walls, 0).with_context(|| {
        format!(
            "{}: too many particles for the device's memory",
            source.display()
        )
    })?;
    let initial = InitialState::build(&scenario);
    let mut sim = Simulation::new(&gpu, &initial, &scenario.physics)
        .with_context(|| format!("{}: the scene does not fit the device", source.display()))?;
    let first_frame = match &checkpoint {
        Some(c) => {
            sim.restore(&gpu, c)?;
            c.next_frame
        }
        None => 0,
    };
    let bounds = Bounds::for_scene(&scenario, &initial, &sim.constants);
    let view = View::new(&scenario.render, initial.spacing, initial.tank_size);
    let renderer = FrameRenderer::new(&gpu.device, &view);
    let workers = std::thread::available_parallelism()
        .map_or(2, |n| n.get())
        .max(2);
    let mut pngs = PngWriter::new(workers);
    let rows = first_frame as usize;
    let (mut wheel_log, mut stats_log) = if checkpoint.is_some() {
        (
            CsvLog::<WheelRow>::resume(&out, rows)?,
            CsvLog::<StatsRow>::resume(&out, rows)?,
        )
    } else {
        (
            CsvLog::<WheelRow>::create(&out)?,
            CsvLog::<StatsRow>::create(&out)?,
        )
    };
    let interval = scenario.time.frame_interval;
    let mut series = match options.export_every {
        Some(0) => bail!("--export-every 0: give a number of frames, 1 or more"),
        Some(every) if checkpoint.is_some() => Some(PvdSeries::resume(
            &out,
            (0..first_frame)
                .step_by(every as usize)
                .map(|f| (f, f as f64 * interval)),
        )?),
        Some(_) => Some(PvdSeries::create(&out)?),
        None => None,
    };

    let fluid = initial.count(Kind::Fluid);
    let walls = initial.count(Kind::Wall);
    let wheel = initial.count(Kind::Wheel);
    let frames = scenario.time.frames;
    if first_frame >= frames {
        bail!(
            "the run in {} already has {first_frame} of {frames} frames: ask for more with --frames",
            out.display()
        );
    }
    let bar = progress(frames, options.quiet);
    bar.set_position(first_frame as u64);
    let report_every = (frames / 20).max(1);
    let started = Instant::now();
    let steps_at_start = sim.steps;
    let time_at_start = sim.time;
    let mut fluid_steps = 0.0;
    let mut particle_steps = 0.0;
    let mut last: Option<FrameStats> = checkpoint.as_ref().map(|c| c.stats);
    let inflow_head = initial.inflow_head();
    let stop = interrupted();
    let checkpoint_every = options.checkpoint_every.unwrap_or(CHECKPOINT_EVERY).max(1);

    for frame in first_frame..frames {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        let (substeps, dt) = match &last {
            Some(stats) => {
                frame_substeps(&scenario.time, &sim.constants, sim.planning_speed(stats))
            }
            None => (0, 0.0),
        };
        if substeps > 0 {
            sim.set_dt(&gpu.queue, dt);
            for _ in 0..substeps {
                sim.encode_step(&gpu.queue, &mut encoder);
            }
        }
        sim.encode_frame_stats(&mut encoder);
        let dynamic = ParticleBuffers {
            position: &sim.buffers.position,
            velocity: &sim.buffers.velocity,
            count: sim.buffers.dynamic_count,
        };
        let drawn_walls = view.show_walls.then_some(ParticleBuffers {
            position: &sim.buffers.wall_position,
            velocity: &sim.buffers.wall_velocity,
            count: sim.buffers.wall_count,
        });
        renderer.encode(&gpu.device, &mut encoder, dynamic, drawn_walls);
        gpu.queue.submit([encoder.finish()]);
        let stats = sim.read_frame_stats(&gpu.device);
        let time = frame as f64 * interval;
        if let Err(trouble) = bounds.check(&stats) {
            let failure = out.join("failure.vtu");
            let written = export(&sim, &gpu, time, |s| {
                vtk::write_vtu(&failure, s)?;
                Ok(failure.clone())
            });
            let kept = pngs.finish().map_or(String::new(), |_| {
                format!(
                    "all {frame} frames before it are in {}",
                    folder.frames_dir().display()
                )
            });
            bar.abandon();
            bail!(
                "the simulation failed its {} check at frame {frame} (step {}, t = {time:.4} s): {}. \
                 Fix: {}, then continue from the last checkpoint with `{resume_hint} --set KEY=VALUE` \
                 or start again. {kept}; the particle state at the failure is {}",
                trouble.check,
                sim.steps,
                trouble.detail,
                trouble.advice,
                match written {
                    Ok(path) => format!("in {}", path.display()),
                    Err(e) => format!("not written ({e:#})"),
                }
            );
        }
        pngs.submit(folder.frame_path(frame), renderer.read_image(&gpu.device));
        let angle = stats.wheel_total_angle();
        if scenario.wheel.is_some() {
            // Frame 0 is drawn before any step: no torque acted yet.
            let torque = |impulse: f32| {
                if substeps == 0 {
                    0.0
                } else {
                    impulse as f64 / interval
                }
            };
            let omega = stats.wheel_omega as f64;
            let load = torque(stats.wheel_load_impulse);
            let parts = [
                torque(stats.wheel_impact_impulse),
                torque(stats.wheel_pressure_impulse),
                torque(stats.wheel_friction_impulse),
                load,
            ];
            wheel_log.append(&WheelRow {
                time_s: time,
                angle_rad: angle,
                omega_rad_s: omega,
                torque_n_m: parts.iter().sum(),
                torque_impact_n_m: parts[0],
                torque_pressure_n_m: parts[1],
                torque_friction_n_m: parts[2],
                torque_load_n_m: load,
                shaft_power_w: -load * omega,
                inflow_power_w: inflow_head.map_or(0.0, |(head, speed)| {
                    let emitted = stats.emitted - last.map_or(stats.emitted, |l| l.emitted);
                    let mass_flow = emitted as f64 * sim.constants.fluid_mass / interval;
                    hydraulic_power(mass_flow, head, speed, sim.constants.gravity.length())
                }),
            })?;
        }
        stats_log.append(&StatsRow {
            frame,
            time_s: time,
            steps: sim.steps as u32,
            dt_s: dt,
            max_speed_m_s: stats.max_speed as f64,
            fluid_particles: stats.fluid,
            mean_density_ratio: stats.mean_density_ratio(),
            escaped_particles: stats.escaped,
            max_density_ratio: stats.max_density_ratio as f64,
            wheel_angle_rad: angle,
            emitted_particles: stats.emitted,
            drained_particles: stats.drained,
        })?;
        if let (Some(series), Some(every)) = (series.as_mut(), options.export_every) {
            if frame % every == 0 {
                export(&sim, &gpu, time, |s| Ok(series.write(frame, s)?))?;
            }
        }
        fluid_steps += substeps as f64 * stats.fluid as f64;
        particle_steps += substeps as f64 * (stats.fluid as usize + wheel + walls) as f64;
        let rate = particle_steps / started.elapsed().as_secs_f64();
        bar.set_message(format!("t={time:.3}s {rate:.2e} particle-steps/s"));
        bar.inc(1);
        if !options.quiet && !std::io::stderr().is_terminal() && (frame + 1) % report_every == 0 {
            eprintln!(
                "frame {}/{frames}  t = {time:.3} s  {rate:.3e} particle-steps/s  {:.0} s elapsed",
                frame + 1,
                started.elapsed().as_secs_f64()
            );
        }
        last = Some(stats);
        let stopping = stop.load(Ordering::SeqCst);
        if (frame + 1) % checkpoint_every == 0 || stopping {
            // Every frame before the checkpoint is on disk before the checkpoint is.
            pngs.finish()?;
            pngs = PngWriter::new(workers);
            let checkpoint = sim.checkpoint(&gpu, frame + 1, stats);
            crate::output::write_atomic(&out.join(CHECKPOINT_FILE), &checkpoint.to_bytes())?;
        }
        if stopping {
            bar.abandon();
            bail!(
                "interrupted after frame {frame} of {frames}: the frames so far are in {}. \
                 Continue with `{resume_hint}`",
                folder.frames_dir().display()
            );
        }
    }
    pngs.finish()?;
    bar.finish_and_clear();
    let wall_seconds = started.elapsed().as_secs_f64();
    let (video, video_note) = if options.no_video {
        (None, None)
    } else {
        let path = folder.video_path();
        match video::assemble(
            &folder.frames_dir(),
            scenario.video.fps,
            scenario.video.crf,
            &path,
        ) {
            Ok(()) => (Some(path), None),
            Err(missing @ VideoError::Missing { .. }) => (None, Some(missing.to_string())),
            Err(e) => return Err(e).context("assembling the video (the frames are kept)"),
        }
    };
    Ok(Summary {
        out,
        frames: frames - first_frame,
        steps: sim.steps - steps_at_start,
        fluid,
        pool: initial.pool(),
        walls,
        wheel,
        wall_seconds,
        simulated_seconds: sim.time - time_at_start,
        fluid_steps_per_second: fluid_steps / wall_seconds,
        particle_steps_per_second: particle_steps / wall_seconds,
        video,
        video_note,
    })
}
