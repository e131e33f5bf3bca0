//! What `render` does with each frame the stepper makes: draw it on the device in the
//! frame's command buffer, encode the PNG on worker threads, append the logs, export VTK
//! snapshots when asked, checkpoint, and report progress.

use crate::gpu::Gpu;
use crate::output::csv::{CsvLog, StatsRow, WheelRow};
use crate::output::names::CHECKPOINT_FILE;
use crate::output::video::{VideoError, VideoStream};
use crate::output::vtk::{self, PvdSeries};
use crate::output::{write_atomic, OutputFolder, PngWriter};
use crate::particle::Kind;
use crate::physics::hydraulic_power;
use crate::render::{FrameRenderer, ParticleBuffers, View};
use crate::scenario::{InitialState, Scenario, Video};
use crate::sim::{Frame, FrameSink, FrameStats, Simulation, Snapshot};
use image::RgbaImage;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::ops::ControlFlow;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Where the frames go, and how often the state is saved.
pub struct Settings<'a> {
    pub folder: &'a OutputFolder,
    pub export_every: Option<u32>,
    pub checkpoint_every: u32,
    /// Draw and write the frames (PNG); without, only the logs and checkpoints.
    pub draw: bool,
    pub quiet: bool,
    /// Set by Ctrl-C: stop after the current frame, checkpointed.
    pub stop: &'static AtomicBool,
    /// The first frame drawn and written (a still draws only the last).
    pub drawn_from: u32,
    /// The video to encode as the frames are drawn, when the run makes one.
    pub video: Option<&'a Video>,
}

/// Fluid and all particles times steps so far, for the throughput.
#[derive(Debug, Clone, Copy, Default)]
pub struct Work {
    pub fluid_steps: f64,
    pub particle_steps: f64,
}

/// The video encoded as the frames come: wanted until the first frame gives its size. A run
/// that resumes, or whose encoder could not start, has the video assembled from the PNGs at
/// the end instead.
enum Encoding {
    Wanted(Video),
    On(VideoStream),
    Off,
}

impl Encoding {
    /// Queues `image`, starting the encoder at the first frame.
    fn push(&mut self, folder: &OutputFolder, image: &Arc<RgbaImage>) {
        if let Encoding::Wanted(video) = self {
            let (fps, crf) = (video.fps, video.crf);
            let dir = folder.frames_dir();
            let size = image.dimensions();
            *self = VideoStream::start(&dir, size, fps, crf, &folder.video_path())
                .map_or(Encoding::Off, Encoding::On);
        }
        if let Encoding::On(stream) = self {
            stream.push(Arc::clone(image));
        }
    }

    /// The finished video's outcome, if it was encoded as the frames came.
    fn finish(self) -> Option<Result<(), VideoError>> {
        match self {
            Encoding::On(stream) => Some(stream.finish()),
            Encoding::Wanted(_) | Encoding::Off => None,
        }
    }

    fn abandon(self) {
        if let Encoding::On(stream) = self {
            stream.abandon();
        }
    }
}

/// The tank's wall sites as particles to draw, where the walls are fields (`show_walls`).
struct DrawnWalls {
    position: wgpu::Buffer,
    velocity: wgpu::Buffer,
    count: u32,
}

impl DrawnWalls {
    fn new(device: &wgpu::Device, initial: &InitialState) -> DrawnWalls {
        use wgpu::util::DeviceExt;
        let l0 = initial.spacing as f32;
        let wall = Kind::Wall as u32 as f32;
        let sites = initial.tank.sites();
        let position: Vec<[f32; 4]> = sites
            .iter()
            .map(|s| {
                let c = s.as_vec3() * l0;
                [c.x, c.y, c.z, wall]
            })
            .collect();
        let buffer = |label, contents: &[u8]| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage: wgpu::BufferUsages::VERTEX,
            })
        };
        DrawnWalls {
            position: buffer("drawn walls", bytemuck::cast_slice(&position)),
            velocity: buffer("drawn walls at rest", &vec![0; 16 * position.len()]),
            count: position.len() as u32,
        }
    }
}

pub struct Recorder<'a> {
    settings: Settings<'a>,
    view: View,
    renderer: FrameRenderer,
    /// The camera's and the overlay's values are written for each frame.
    queue: wgpu::Queue,
    /// Where the walls are fields and are to be shown: their sites.
    drawn_walls: Option<DrawnWalls>,
    workers: usize,
    pngs: PngWriter,
    video: Encoding,
    wheel_log: Option<CsvLog<WheelRow>>,
    stats_log: CsvLog<StatsRow>,
    series: Option<PvdSeries>,
    interval: f64,
    /// (head, speed) of the inflow for its hydraulic power.
    inflow_head: Option<(f64, f64)>,
    /// Particles that never change kind: wheel and walls.
    fixed_particles: usize,
    bar: ProgressBar,
    frames: u32,
    /// The frame that `can_wait` let wait, until its `frame`.
    waiting: Option<u32>,
    started: Instant,
    pub work: Work,
}

/// The frame's drawing: the scene, with the wheel drawn solid and the overlay where the
/// scenario has them.
fn renderer(
    gpu: &Gpu,
    sim: &Simulation,
    scenario: &Scenario,
    initial: &InitialState,
    view: &View,
) -> FrameRenderer {
    let mut renderer = FrameRenderer::new(&gpu.device, view);
    if let Some(wheel) = &scenario.wheel {
        let state = &sim.buffers.wheel_state;
        renderer.add_wheel(&gpu.device, wheel, initial.spacing, state);
    }
    if scenario.render.overlay {
        let wheel = scenario.wheel.is_some();
        let stats = &sim.buffers.stats;
        let interval = scenario.time.frame_interval;
        renderer.add_overlay(&gpu.device, &gpu.queue, stats, wheel, interval);
    }
    renderer
}

fn progress(frames: u32, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(frames as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:30} frame {pos}/{len} {msg} [{elapsed_precise}, ETA {eta}]",
        )
        .expect("a valid progress template"),
    );
    bar
}

/// The particles' state as VTK point data, written by `write`.
pub fn export(
    sim: &Simulation,
    gpu: &Gpu,
    time: f64,
    write: impl FnOnce(&vtk::Snapshot) -> anyhow::Result<PathBuf>,
) -> anyhow::Result<PathBuf> {
    let snapshot: Snapshot = sim.snapshot(gpu);
    let n0 = sim.constants.n0_density as f32;
    let ratio: Vec<f32> = snapshot.number_density.iter().map(|n| n / n0).collect();
    let kind: Vec<u32> = snapshot.kind.iter().map(|&k| k as u32).collect();
    write(&vtk::Snapshot {
        time,
        position: &snapshot.position,
        velocity: &snapshot.velocity,
        pressure: &snapshot.pressure,
        density_ratio: &ratio,
        kind: &kind,
    })
}

impl<'a> Recorder<'a> {
    /// Open the logs (continued after `first_frame` rows when resuming) and the drawing.
    /// A recorder of `sim`'s frames from `first_frame` on.
    pub fn new(
        gpu: &Gpu,
        sim: &Simulation,
        scenario: &Scenario,
        initial: &InitialState,
        first_frame: u32,
        settings: Settings<'a>,
    ) -> anyhow::Result<Recorder<'a>> {
        let out = settings.folder.root();
        let rows = first_frame as usize;
        let resuming = first_frame > 0;
        let open = |create: bool| -> anyhow::Result<Option<CsvLog<WheelRow>>> {
            Ok(match (create, resuming) {
                (false, _) => None,
                (true, true) => Some(CsvLog::resume(out, rows)?),
                (true, false) => Some(CsvLog::create(out)?),
            })
        };
        let wheel_log = open(scenario.wheel.is_some())?;
        let stats_log = if resuming {
            CsvLog::resume(out, rows)?
        } else {
            CsvLog::create(out)?
        };
        let interval = scenario.time.frame_interval;
        let series = match settings.export_every {
            Some(every) if resuming => Some(PvdSeries::resume(
                out,
                (0..first_frame)
                    .step_by(every as usize)
                    .map(|f| (f, f as f64 * interval)),
            )?),
            Some(_) => Some(PvdSeries::create(out)?),
            None => None,
        };
        let view = View::of_scene(scenario, initial.spacing, initial.tank_size);
        let workers = std::thread::available_parallelism()
            .map_or(2, |n| n.get())
            .max(2);
        let frames = scenario.time.frames;
        let bar = progress(frames, settings.quiet);
        bar.set_position(first_frame as u64);
        let fields = initial.wall_field.is_some();
        let renderer = renderer(gpu, sim, scenario, initial, &view);
        Ok(Recorder {
            drawn_walls: (view.show_walls && fields).then(|| DrawnWalls::new(&gpu.device, initial)),
            renderer,
            queue: gpu.queue.clone(),
            view,
            workers,
            pngs: PngWriter::new(workers),
            video: match settings.video {
                Some(video) if !resuming && settings.drawn_from == 0 => {
                    Encoding::Wanted(video.clone())
                }
                _ => Encoding::Off,
            },
            wheel_log,
            stats_log,
            series,
            interval,
            inflow_head: initial.inflow_head(),
            fixed_particles: initial.count(Kind::Wheel) + initial.count(Kind::Wall),
            bar,
            frames,
            waiting: None,
            started: Instant::now(),
            work: Work::default(),
            settings,
        })
    }

    /// The wheel's row: the frame's angular impulses as mean torques, by cause.
    fn wheel_row(&self, sim: &Simulation, frame: &Frame, time: f64) -> WheelRow {
        let stats = &frame.stats;
        let interval = self.interval;
        // A frame without steps (the initial state) had no torque acting.
        let torque = |impulse: f32| {
            if frame.plan.substeps == 0 {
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
        let constants = &sim.constants;
        WheelRow {
            time_s: time,
            angle_rad: stats.wheel_total_angle(),
            omega_rad_s: omega,
            torque_n_m: parts.iter().sum(),
            torque_impact_n_m: parts[0],
            torque_pressure_n_m: parts[1],
            torque_friction_n_m: parts[2],
            torque_load_n_m: load,
            shaft_power_w: -load * omega,
            inflow_power_w: self.inflow_head.map_or(0.0, |(head, speed)| {
                let emitted = stats.emitted - frame.previous.emitted;
                let mass_flow = emitted as f64 * constants.fluid_mass / interval;
                hydraulic_power(mass_flow, head, speed, constants.gravity.length())
            }),
        }
    }

    fn stats_row(frame: &Frame, time: f64, steps: u64) -> StatsRow {
        let stats: &FrameStats = &frame.stats;
        StatsRow {
            frame: frame.index,
            time_s: time,
            steps: steps as u32,
            dt_s: frame.plan.dt,
            max_speed_m_s: stats.max_speed as f64,
            fluid_particles: stats.fluid,
            mean_density_ratio: stats.mean_density_ratio(),
            escaped_particles: stats.escaped,
            max_density_ratio: stats.max_density_ratio as f64,
            wheel_angle_rad: stats.wheel_total_angle(),
            emitted_particles: stats.emitted,
            drained_particles: stats.drained,
        }
    }

    fn report(&mut self, frame: &Frame, time: f64) {
        let steps = frame.plan.substeps as f64;
        self.work.fluid_steps += steps * frame.stats.fluid as f64;
        self.work.particle_steps +=
            steps * (frame.stats.fluid as usize + self.fixed_particles) as f64;
        let elapsed = self.started.elapsed().as_secs_f64();
        let rate = self.work.particle_steps / elapsed;
        self.bar
            .set_message(format!("t={time:.3}s {rate:.2e} particle-steps/s"));
        self.bar.inc(1);
        let report_every = (self.frames / 20).max(1);
        let plain = !self.settings.quiet && !std::io::stderr().is_terminal();
        if plain && (frame.index + 1).is_multiple_of(report_every) {
            eprintln!(
                "frame {}/{}  t = {time:.3} s  {rate:.3e} particle-steps/s  {elapsed:.0} s elapsed",
                frame.index + 1,
                self.frames,
            );
        }
    }

    /// Every frame before the checkpoint is on disk before the checkpoint is.
    fn checkpoint(&mut self, gpu: &Gpu, sim: &Simulation, frame: &Frame) -> anyhow::Result<()> {
        let pngs = std::mem::replace(&mut self.pngs, PngWriter::new(self.workers));
        pngs.finish()?;
        let checkpoint = sim.checkpoint(gpu, frame);
        let path = self.settings.folder.root().join(CHECKPOINT_FILE);
        write_atomic(&path, &checkpoint.to_bytes())?;
        Ok(())
    }

    /// Wait for the frames still being encoded, or the first failure: the video's outcome,
    /// if it was encoded as the frames came.
    pub fn finish(self) -> anyhow::Result<Option<Result<(), VideoError>>> {
        self.bar.finish_and_clear();
        self.pngs.finish()?;
        Ok(self.video.finish())
    }

    /// The frames still being encoded written, the video dropped, the progress bar left
    /// where it is (a failed or interrupted run): how many frames were written since the
    /// last checkpoint, or the first failure.
    pub fn abandon(self) -> anyhow::Result<usize> {
        self.bar.abandon();
        self.video.abandon();
        Ok(self.pngs.finish()?)
    }
}

impl Recorder<'_> {
    /// Whether frame `index` is drawn and written (not with `--no-frames`, and only the
    /// last with `--still`).
    fn draws(&self, index: u32) -> bool {
        self.settings.draw && index >= self.settings.drawn_from
    }

    /// Whether a checkpoint is written after frame `index`.
    fn checkpoints(&self, index: u32) -> bool {
        (index + 1).is_multiple_of(self.settings.checkpoint_every)
    }

    /// Whether frame `index`'s particles are exported (`--export-every`).
    fn exports(&self, index: u32) -> bool {
        self.series.is_some()
            && self
                .settings
                .export_every
                .is_some_and(|every| index.is_multiple_of(every))
    }
}

impl FrameSink for Recorder<'_> {
    fn record(&mut self, sim: &Simulation, index: u32, encoder: &mut wgpu::CommandEncoder) {
        if !self.draws(index) {
            return;
        }
        let time = index as f64 * self.interval;
        self.renderer.set_frame(&self.queue, index, time);
        let b = &sim.buffers;
        let dynamic = ParticleBuffers::moving(sim);
        let walls = match &self.drawn_walls {
            Some(w) => Some(ParticleBuffers {
                position: &w.position,
                velocity: &w.velocity,
                count: w.count,
                drawn: None,
            }),
            None => self.view.show_walls.then_some(ParticleBuffers {
                position: &b.wall_position,
                velocity: &b.wall_velocity,
                count: b.wall_count,
                drawn: None,
            }),
        };
        self.renderer.encode(encoder, dynamic, walls);
    }

    /// A frame waits unless it is checkpointed or exported, or the run is being stopped:
    /// those read the simulation's state, which must still be the frame's.
    fn can_wait(&mut self, index: u32) -> bool {
        let stopping = self.settings.stop.load(Ordering::SeqCst);
        let waits = !(self.checkpoints(index) || self.exports(index) || stopping);
        self.waiting = waits.then_some(index);
        waits
    }

    fn frame(
        &mut self,
        gpu: &Gpu,
        sim: &Simulation,
        frame: &Frame,
    ) -> anyhow::Result<ControlFlow<()>> {
        if frame.trouble.is_some() {
            // The state is wrong: nothing of this frame is kept.
            return Ok(ControlFlow::Break(()));
        }
        // A frame that waited comes after the next one was submitted: the state is ahead.
        let waited = self.waiting.take() == Some(frame.index);
        let time = frame.index as f64 * self.interval;
        let folder = self.settings.folder;
        if self.draws(frame.index) {
            let image = Arc::new(
                self.renderer
                    .read_image(&gpu.device, Some(frame.drawn.clone())),
            );
            self.video.push(folder, &image);
            self.pngs.submit(folder.frame_path(frame.index), image);
        }
        let row = self
            .wheel_log
            .is_some()
            .then(|| self.wheel_row(sim, frame, time));
        if let (Some(log), Some(row)) = (&mut self.wheel_log, row) {
            log.append(&row)?;
        }
        self.stats_log
            .append(&Recorder::stats_row(frame, time, frame.steps))?;
        if self.exports(frame.index) {
            if let Some(series) = self.series.as_mut() {
                export(sim, gpu, time, |s| Ok(series.write(frame.index, s)?))?;
            }
        }
        self.report(frame, time);
        // Asked to stop during a frame that waited: the next frame stops (it does not wait).
        let stopping = self.settings.stop.load(Ordering::SeqCst) && !waited;
        if self.checkpoints(frame.index) || stopping {
            self.checkpoint(gpu, sim, frame)?;
        }
        Ok(if stopping {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        })
    }
}
