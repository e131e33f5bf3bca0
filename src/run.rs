//! `render`: a scenario in, PNG frames, logs and a video out. The frame loop records all of a
//! frame's sub-steps into one command buffer, then the frame statistics and the drawing, and
//! reads back only those; PNGs are encoded on worker threads while the GPU computes on.

use crate::gpu::Gpu;
use crate::health::Bounds;
use crate::output::csv::{CsvLog, StatsRow, WheelRow};
use crate::output::vtk::{self, PvdSeries};
use crate::output::OutputFolder;
use crate::particle::Kind;
use crate::physics::frame_substeps;
use crate::render::{FrameRenderer, ParticleBuffers, PngWriter, View};
use crate::scenario::{self, InitialState};
use crate::sim::{FrameStats, Simulation, Snapshot};
use crate::video::{self, VideoError};
use anyhow::{bail, Context};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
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
    /// Print nothing but errors (tests).
    pub quiet: bool,
}

#[derive(Debug, Clone)]
pub struct Summary {
    pub out: PathBuf,
    pub frames: u32,
    pub steps: u64,
    pub fluid: usize,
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
        writeln!(
            f,
            "particles: {} fluid, {} wall, {} wheel",
            self.fluid, self.walls, self.wheel
        )?;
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

pub fn run(options: &RunOptions) -> anyhow::Result<Summary> {
    let (mut scenario, source) = scenario::load(&options.scenario, &options.overrides)?;
    if let Some(frames) = options.frames {
        if frames == 0 {
            bail!("--frames 0: there is nothing to render. Fix: ask for one frame or more");
        }
        scenario.time.frames = frames;
    }
    let name = scenario_name(&source.path);
    let out = options
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&name));
    let folder = OutputFolder::prepare(&out, options.force)?;
    folder.write_scenario(&scenario)?;

    let initial = InitialState::build(&scenario);
    let gpu = Gpu::new()?;
    let mut sim = Simulation::new(&gpu, &initial, &scenario.physics).with_context(|| {
        format!(
            "{}: the scene does not fit the device",
            source.path.display()
        )
    })?;
    let bounds = Bounds::for_scene(&scenario, &initial, &sim.constants);
    let view = View::new(&scenario.render, initial.spacing, initial.tank_size);
    let renderer = FrameRenderer::new(&gpu.device, &view);
    let workers = std::thread::available_parallelism()
        .map_or(2, |n| n.get())
        .max(2);
    let pngs = PngWriter::new(workers);
    let mut wheel_log = CsvLog::<WheelRow>::create(folder.root())?;
    let mut stats_log = CsvLog::<StatsRow>::create(folder.root())?;
    let mut series = match options.export_every {
        Some(0) => bail!("--export-every 0: give a number of frames, 1 or more"),
        Some(_) => Some(PvdSeries::create(folder.root())?),
        None => None,
    };

    let fluid = initial.count(Kind::Fluid);
    let walls = initial.count(Kind::Wall);
    let wheel = initial.count(Kind::Wheel);
    let frames = scenario.time.frames;
    let interval = scenario.time.frame_interval;
    let bar = progress(frames, options.quiet);
    let report_every = (frames / 20).max(1);
    let started = Instant::now();
    let mut fluid_steps = 0.0;
    let mut particle_steps = 0.0;
    let mut last: Option<FrameStats> = None;

    for frame in 0..frames {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        let (substeps, dt) = match &last {
            Some(stats) => frame_substeps(&scenario.time, &sim.constants, stats.max_speed as f64),
            None => (0, 0.0),
        };
        if substeps > 0 {
            sim.set_dt(&gpu.queue, dt);
            for _ in 0..substeps {
                sim.encode_step(&mut encoder);
            }
        }
        sim.encode_frame_stats(&mut encoder);
        let dynamic = ParticleBuffers {
            position: &sim.buffers.position,
            velocity: &sim.buffers.velocity,
            count: sim.buffers.dynamic_count,
        };
        let drawn_walls = view.show_walls.then(|| ParticleBuffers {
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
            let kept = pngs.finish().unwrap_or(frame as usize);
            bar.abandon();
            bail!(
                "the simulation failed its {} check at frame {frame} (step {}, t = {time:.4} s): {}. \
                 Fix: {}. The {kept} frames before it are kept in {}; the particle state at \
                 the failure is {}",
                trouble.check,
                sim.steps,
                trouble.detail,
                trouble.advice,
                folder.frames_dir().display(),
                match written {
                    Ok(path) => format!("in {}", path.display()),
                    Err(e) => format!("not written ({e:#})"),
                }
            );
        }
        pngs.submit(folder.frame_path(frame), renderer.read_image(&gpu.device));
        let angle = stats.wheel_total_angle();
        if scenario.wheel.is_some() {
            wheel_log.append(&WheelRow {
                time_s: time,
                angle_rad: angle,
                omega_rad_s: stats.wheel_omega as f64,
                torque_n_m: if frame == 0 {
                    0.0
                } else {
                    stats.wheel_impulse as f64 / interval
                },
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
            escaped_particles: stats.inactive,
            max_density_ratio: stats.max_density_ratio as f64,
            wheel_angle_rad: angle,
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
        frames,
        steps: sim.steps,
        fluid,
        walls,
        wheel,
        wall_seconds,
        simulated_seconds: sim.time,
        fluid_steps_per_second: fluid_steps / wall_seconds,
        particle_steps_per_second: particle_steps / wall_seconds,
        video,
        video_note,
    })
}
