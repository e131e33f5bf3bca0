//! `render`: a scenario in, PNG frames, logs and a video out. The stepper (`sim::Stepper`)
//! records all of a frame's sub-steps and the frame statistics into one command buffer, the
//! drawing (`recorder.rs`) into the next, and reads back only the statistics and the image;
//! the image of a frame is read while the device steps the next one, and PNGs are encoded
//! on worker threads while the GPU computes on.

mod recorder;

use crate::gpu::Gpu;
use crate::output::names::{CHECKPOINT_FILE, FAILURE_FILE};
use crate::output::video::{self, VideoError};
use crate::output::vtk;
use crate::output::OutputFolder;
use crate::particle::Kind;
use crate::scenario::{self, InitialState, Scenario};
use crate::sim::{Checkpoint, Ending, Stepper, Trouble};
use anyhow::{bail, Context};
use recorder::{export, Recorder, Settings};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::OnceLock;
use std::time::Instant;

#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    pub scenario: String,
    pub frames: Option<u32>,
    /// Draw only the frame at this simulated time (s), and make no video.
    pub still: Option<f64>,
    pub out: Option<PathBuf>,
    pub overrides: Vec<(String, String)>,
    pub no_video: bool,
    /// Draw no frames (no PNGs, so no video): the logs and checkpoints only.
    pub no_frames: bool,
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
    /// Bytes of device memory the simulation holds, and the most particles the device's
    /// largest buffer can hold.
    pub device_bytes: u64,
    pub most_particles: u64,
    /// The device, as `Gpu::describe` names it.
    pub device: String,
}

impl std::fmt::Display for Summary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "particles at the start: {} fluid", self.fluid)?;
        if self.pool > 0 {
            write!(f, " (and {} held for the inflow)", self.pool)?;
        }
        writeln!(f, ", {} wall, {} wheel", self.walls, self.wheel)?;
        let mean_fluid = self.fluid_steps_per_second * self.wall_seconds / self.steps.max(1) as f64;
        writeln!(
            f,
            "fluid particles per step over the run: {mean_fluid:.0} on average"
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
        let held = self.fluid + self.pool + self.walls + self.wheel;
        writeln!(f, "device: {}", self.device)?;
        writeln!(
            f,
            "device memory: {:.1} MB, {:.0} bytes per particle held; the device's largest \
             buffer takes up to {:.3e} particles",
            self.device_bytes as f64 / 1e6,
            self.device_bytes as f64 / held.max(1) as f64,
            self.most_particles as f64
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

/// Frames between checkpoints (`checkpoint.bin`, for `--resume`).
pub const CHECKPOINT_EVERY: u32 = 50;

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

/// Whether Ctrl-C asked the runs of this process to stop (a sweep then starts no more).
pub fn stop_requested() -> bool {
    interrupted().load(Ordering::SeqCst)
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
    if let Some(note) = scenario::wheel_scale::note(&source, &scenario) {
        eprintln!("{note}");
    }
    if let Some(frames) = options.frames {
        scenario.time.frames = frames;
    }
    if let Some(time) = options.still {
        scenario.time.frames = still_frame(time, scenario.time.frame_interval)? + 1;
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

/// The index of the frame at simulated time `time` (the nearest).
fn still_frame(time: f64, interval: f64) -> anyhow::Result<u32> {
    let index = (time / interval).round();
    if !(0.0..=f64::from(u32::MAX - 1)).contains(&index) {
        bail!("--still {time}: give a simulated time of 0 s or more");
    }
    Ok(index as u32)
}

/// The device, the scene on it and where its frames start.
struct Scene {
    gpu: Gpu,
    initial: InitialState,
    stepper: Stepper,
}

fn build(
    scenario: &Scenario,
    source: &std::path::Path,
    checkpoint: Option<&Checkpoint>,
) -> anyhow::Result<Scene> {
    let gpu = Gpu::new()?;
    let (moving, walls) = scenario::estimate_counts(scenario);
    crate::sim::check_capacity(&gpu, moving, walls, 0).with_context(|| {
        format!(
            "{}: too many particles for the device's memory",
            source.display()
        )
    })?;
    let initial = InitialState::build(scenario);
    let mut stepper = Stepper::new(&gpu, scenario, &initial)
        .with_context(|| format!("{}: the scene does not fit the device", source.display()))?;
    if let Some(c) = checkpoint {
        stepper.resume(&gpu, c)?;
    }
    Ok(Scene {
        gpu,
        initial,
        stepper,
    })
}

/// The message of a run that broke a health bound at frame `index`, after writing the
/// particle state to `failure.vtu`.
fn failure(
    scene: &Scene,
    folder: &OutputFolder,
    index: u32,
    trouble: &Trouble,
    kept: String,
) -> anyhow::Error {
    let out = folder.root();
    let path = out.join(FAILURE_FILE);
    let sim = &scene.stepper.sim;
    let time = index as f64 * scene.stepper.frame_interval();
    let written = export(sim, &scene.gpu, time, |s| {
        vtk::write_vtu(&path, s)?;
        Ok(path.clone())
    });
    anyhow::anyhow!(
        "the simulation failed its {} check at frame {index} (step {}, t = {time:.4} s): {}. \
         Fix: {}, then continue from the last checkpoint with `render --resume --out {} --set KEY=VALUE` \
         or start again. {kept}; the particle state at the failure is {}",
        trouble.check,
        sim.steps,
        trouble.detail,
        trouble.advice,
        out.display(),
        match written {
            Ok(path) => format!("in {}", path.display()),
            Err(e) => format!("not written ({e:#})"),
        }
    )
}

/// The video unless asked not to: its path, or a note saying why there is none. It was
/// encoded as the frames came (`streamed`), or is assembled from the PNGs now, also when
/// that encoding failed.
fn finish_video(
    folder: &OutputFolder,
    scenario: &Scenario,
    no_video: bool,
    streamed: Option<Result<(), VideoError>>,
) -> anyhow::Result<(Option<PathBuf>, Option<String>)> {
    if no_video {
        return Ok((None, None));
    }
    let path = folder.video_path();
    match streamed {
        Some(Ok(())) => return Ok((Some(path), None)),
        Some(Err(e)) => eprintln!("{e}; assembling the video from the frames instead"),
        None => {}
    }
    match video::assemble(
        &folder.frames_dir(),
        scenario.video.fps,
        scenario.video.crf,
        &path,
    ) {
        Ok(()) => Ok((Some(path), None)),
        Err(missing @ VideoError::Missing { .. }) => Ok((None, Some(missing.to_string()))),
        Err(e) => Err(e).context("assembling the video (the frames are kept)"),
    }
}

/// Frame 0 (the initial state, unless resuming), then every frame to `frames`, all on disk
/// at the end; a failure or an interruption is an error that says what is on disk and how
/// to go on. With the work done, the outcome of the video encoded as the frames came.
fn make_frames(
    scene: &mut Scene,
    mut recorder: Recorder,
    folder: &OutputFolder,
    frames: u32,
) -> anyhow::Result<(recorder::Work, Option<Result<(), VideoError>>)> {
    let stepper = &mut scene.stepper;
    let mut ending = if stepper.next_frame() == 0 {
        stepper.show(&scene.gpu, &mut recorder)?
    } else {
        None
    };
    if ending.is_none() {
        ending = Some(stepper.run(&scene.gpu, frames, &mut recorder)?);
    }
    match ending.expect("the run ended") {
        Ending::Done => {
            let work = recorder.work;
            Ok((work, recorder.finish()?))
        }
        Ending::Failed { index, trouble } => {
            let kept = recorder.abandon().map_or(String::new(), |_| {
                format!(
                    "all {index} frames before it are in {}",
                    folder.frames_dir().display()
                )
            });
            Err(failure(scene, folder, index, &trouble, kept))
        }
        Ending::Stopped { index } => {
            recorder.abandon()?;
            bail!(
                "interrupted after frame {index} of {frames}: the frames so far are in {}. \
                 Continue with `render --resume --out {}`",
                folder.frames_dir().display(),
                folder.root().display()
            );
        }
    }
}

pub fn run(options: &RunOptions) -> anyhow::Result<Summary> {
    if options.frames == Some(0) {
        bail!("--frames 0: there is nothing to render. Fix: ask for one frame or more");
    }
    if options.export_every == Some(0) {
        bail!("--export-every 0: give a number of frames, 1 or more");
    }
    let Start {
        scenario,
        source,
        folder,
        checkpoint,
    } = start(options)?;
    let mut scene = build(&scenario, &source, checkpoint.as_ref())?;
    let first_frame = scene.stepper.next_frame();
    let frames = scenario.time.frames;
    if first_frame >= frames {
        bail!(
            "the run in {} already has {first_frame} of {frames} frames: ask for more with --frames",
            folder.root().display()
        );
    }
    let no_video = options.no_video || options.no_frames || options.still.is_some();
    let settings = Settings {
        folder: &folder,
        export_every: options.export_every,
        checkpoint_every: options.checkpoint_every.unwrap_or(CHECKPOINT_EVERY).max(1),
        draw: !options.no_frames,
        quiet: options.quiet,
        stop: interrupted(),
        drawn_from: options.still.map_or(0, |_| frames - 1),
        video: (!no_video).then_some(&scenario.video),
    };
    let recorder = Recorder::new(
        &scene.gpu,
        &scene.stepper.sim,
        &scenario,
        &scene.initial,
        first_frame,
        settings,
    )?;
    let started = Instant::now();
    let (steps_at_start, time_at_start) = (scene.stepper.sim.steps, scene.stepper.sim.time);
    let (work, streamed) = make_frames(&mut scene, recorder, &folder, frames)?;
    let wall_seconds = started.elapsed().as_secs_f64();
    let (video, video_note) = finish_video(&folder, &scenario, no_video, streamed)?;
    let initial = &scene.initial;
    let sim = &scene.stepper.sim;
    Ok(Summary {
        out: folder.root().to_path_buf(),
        frames: frames - first_frame,
        steps: sim.steps - steps_at_start,
        fluid: initial.count(Kind::Fluid),
        pool: initial.pool(),
        walls: initial.count(Kind::Wall),
        wheel: initial.count(Kind::Wheel),
        wall_seconds,
        simulated_seconds: sim.time - time_at_start,
        fluid_steps_per_second: work.fluid_steps / wall_seconds,
        particle_steps_per_second: work.particle_steps / wall_seconds,
        video,
        video_note,
        device_bytes: sim.buffers.bytes(),
        most_particles: crate::sim::most_particles(&scene.gpu),
        device: scene.gpu.describe(),
    })
}
