//! `render sweep`: a grid of ordinary runs. Each run is a `render` run (`crate::run`) into
//! its own resumable folder `OUT/run_NNNN/`; `--shard K/N` takes the runs with index K mod
//! N, so a scheduler's job array spreads a sweep over machines, and `merge` indexes the
//! finished runs in `sweep.csv` (with `sweep.png`). A shard writes only inside its own run
//! folders; `sweep.csv` is written by `merge`, which an unsharded sweep calls at its end.

mod chart;
pub mod grid;
mod merge;
pub mod record;
pub mod summary;
pub mod table;

pub use grid::{parse_shard, parse_vary, Grid, Shard, Vary};
pub use merge::{merge, Merged};
pub use record::{Outcome, RunSpec};
pub use table::SweepRow;

use crate::gpu::Gpu;
use crate::output::names::{sweep_run_dir, CHECKPOINT_FILE, SCENARIO_FILE, STATS_LOG, WHEEL_LOG};
use crate::output::{write_atomic, OutputFolder};
use crate::run::{run, stop_requested, RunOptions, Summary};
use crate::scenario;
use crate::sim::Checkpoint;
use anyhow::{bail, Context};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug, Clone, PartialEq)]
pub struct SweepOptions {
    /// `--scenario`: a shipped name or a path.
    pub scenario: String,
    /// `--set` overrides of every run.
    pub sets: Vec<(String, String)>,
    pub grid: Grid,
    pub frames: u32,
    /// Frames left out of each run's summary at its start.
    pub settle: u32,
    pub out: PathBuf,
    pub shard: Shard,
    /// Draw and write each run's frames (PNG); without, the logs and checkpoints only.
    pub draw_frames: bool,
    /// Run again the runs that failed (else a failed run is finished, as a complete one).
    pub retry_failed: bool,
    /// Frames between checkpoints (`run::CHECKPOINT_EVERY` when not given).
    pub checkpoint_every: Option<u32>,
    /// Start every run from this run folder's checkpoint (its scenario with the run's
    /// overrides on top, e.g. a running wheel under another load), not from the scenario's
    /// initial state; `frames` and `settle` count from there.
    pub start_from: Option<PathBuf>,
    /// Print nothing but errors.
    pub quiet: bool,
}

/// What a sweep did with one of its runs.
#[derive(Debug, Clone, PartialEq)]
pub enum Done {
    /// Run from its first frame.
    Ran(Outcome),
    /// Continued from its checkpoint.
    Resumed(Outcome),
    /// Finished before this invocation.
    Skipped(Outcome),
}

impl Done {
    pub fn outcome(&self) -> &Outcome {
        match self {
            Done::Ran(o) | Done::Resumed(o) | Done::Skipped(o) => o,
        }
    }
}

/// How a sweep went: what was done with each of the shard's runs, and for an unsharded
/// sweep its merged table.
#[derive(Debug, Clone, PartialEq)]
pub struct Swept {
    pub runs: Vec<(u32, Done)>,
    pub merged: Option<Merged>,
}

/// Where a run of the shard starts.
enum Start {
    Fresh,
    Resume,
    Finished(Outcome),
}

impl SweepOptions {
    /// Run `index` of the grid, its first frame `first_frame` (`start_frame`).
    fn spec(&self, index: u32, first_frame: u32) -> RunSpec {
        let start_from = self.start_from.as_ref().map(|d| d.display().to_string());
        RunSpec {
            index,
            runs: self.grid.len(),
            scenario: match &self.start_from {
                Some(dir) => dir.join(SCENARIO_FILE).display().to_string(),
                None => self.scenario.clone(),
            },
            sets: self.sets.clone(),
            varied: self.grid.overrides(index),
            frames: self.frames,
            settle: self.settle,
            start_from,
            first_frame,
        }
    }

    /// The frame the runs start at: `start_from`'s checkpoint's, or 0.
    fn start_frame(&self) -> anyhow::Result<u32> {
        let Some(dir) = &self.start_from else {
            return Ok(0);
        };
        let checkpoint = Checkpoint::read(&dir.join(CHECKPOINT_FILE)).with_context(|| {
            format!(
                "--start-from {}: no checkpoint to start from; name a run folder with a \
                 checkpoint.bin (a finished run or a sweep's run_NNNN)",
                dir.display()
            )
        })?;
        Ok(checkpoint.next_frame)
    }

    fn check(&self) -> anyhow::Result<()> {
        if self.grid.is_empty() {
            bail!("the grid has no runs: give each --vary one value or more");
        }
        if self.settle >= self.frames {
            bail!(
                "--settle {} leaves none of the {} frames to average: settle for fewer frames",
                self.settle,
                self.frames
            );
        }
        Ok(())
    }
}

/// Where run `spec` starts in `dir`: a folder of another sweep is an error.
fn start_of(dir: &Path, spec: &RunSpec, retry_failed: bool) -> anyhow::Result<Start> {
    let Some(saved) = RunSpec::read(dir)? else {
        return Ok(Start::Fresh);
    };
    if !saved.same_run(spec) {
        bail!(
            "{} holds a run of another sweep ({} with {:?}, {} frames): choose another --out, \
             or remove that folder",
            dir.display(),
            saved.scenario,
            saved.overrides(),
            saved.frames
        );
    }
    match Outcome::read(dir)? {
        Some(o) if !(retry_failed && o.failure.is_some()) => Ok(Start::Finished(o)),
        Some(_) => Ok(Start::Fresh),
        None => match Checkpoint::read(&dir.join(CHECKPOINT_FILE)) {
            // Its last frame made and checkpointed, but not marked finished.
            Ok(c) if c.next_frame >= spec.end_frame() => Ok(Start::Finished(Outcome {
                failure: None,
                wall_s: 0.0,
            })),
            Ok(_) => Ok(Start::Resume),
            Err(_) => Ok(Start::Fresh),
        },
    }
}

/// Run (or continue) one run into `dir`; its outcome, written there. An interruption
/// (Ctrl-C) is an error and leaves the run to be resumed.
fn run_one(
    options: &SweepOptions,
    spec: &RunSpec,
    dir: &Path,
    resume: bool,
) -> anyhow::Result<Outcome> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    spec.write(dir)?;
    // A failed run run again is unfinished until it ends again.
    Outcome::remove(dir)?;
    let started = Instant::now();
    let result = begin(options, spec, dir, resume);
    if result.is_err() && stop_requested() {
        bail!(
            "interrupted in {}: run the same sweep again to resume it",
            dir.display()
        );
    }
    let outcome = Outcome {
        failure: result.err().map(|e| format!("{e:#}").replace('\n', " ")),
        wall_s: started.elapsed().as_secs_f64(),
    };
    outcome.write(dir)?;
    Ok(outcome)
}

/// The run in `dir`: continued from its checkpoint, begun as a copy of the run it starts
/// from, or from the scenario's initial state.
fn begin(
    options: &SweepOptions,
    spec: &RunSpec,
    dir: &Path,
    resume: bool,
) -> anyhow::Result<Summary> {
    let seeded = match (&spec.start_from, resume) {
        (Some(from), false) => {
            seed(dir, spec, Path::new(from))?;
            true
        }
        _ => false,
    };
    run(&RunOptions {
        scenario: spec.scenario.clone(),
        frames: Some(spec.end_frame()),
        still: None,
        out: Some(dir.to_path_buf()),
        overrides: if resume || seeded {
            Vec::new()
        } else {
            spec.overrides()
        },
        no_video: true,
        no_frames: !options.draw_frames,
        force: true,
        resume: resume || seeded,
        checkpoint_every: options.checkpoint_every,
        export_every: None,
        quiet: true,
    })
}

/// Make `dir` the run `from` was at its checkpoint, with the scenario `spec` gives (its
/// file with the run's overrides): the logs, then the checkpoint, which makes it resumable.
fn seed(dir: &Path, spec: &RunSpec, from: &Path) -> anyhow::Result<()> {
    let (scenario, _) = scenario::load(&spec.scenario, &spec.overrides())?;
    let folder = OutputFolder::prepare(dir, true)?;
    folder.write_scenario(&scenario)?;
    for file in [WHEEL_LOG, STATS_LOG, CHECKPOINT_FILE] {
        let source = from.join(file);
        if source.is_file() {
            let bytes = std::fs::read(&source)
                .with_context(|| format!("cannot read {}", source.display()))?;
            write_atomic(&dir.join(file), &bytes)?;
        }
    }
    Ok(())
}

/// Bad input is an error before any run starts: a grid none of whose runs loads its
/// scenario (a wrong name, path or key), whichever shard asks. A value that only some runs
/// cannot take makes those runs fail, each recorded.
fn check_input(options: &SweepOptions) -> anyhow::Result<()> {
    let mut first_error = None;
    for index in 0..options.grid.len() {
        let spec = options.spec(index, 0);
        match scenario::load(&spec.scenario, &spec.overrides()) {
            Ok(_) => return Ok(()),
            Err(e) => first_error = first_error.or(Some(e)),
        }
    }
    match first_error {
        Some(e) => Err(e).context(
            "no run of the sweep loads its scenario (each --vary value is applied as a --set)",
        ),
        None => Ok(()),
    }
}

/// Run the shard's runs of the sweep: finished ones are skipped, interrupted ones resumed
/// from their checkpoints; a failed run is recorded and the next one starts. An unsharded
/// sweep then merges its runs into `sweep.csv`.
pub fn sweep(options: &SweepOptions) -> anyhow::Result<Swept> {
    options.check()?;
    let first_frame = options.start_frame()?;
    let runs: Vec<u32> = options.shard.runs(options.grid.len()).collect();
    let starts = runs
        .iter()
        .map(|&index| {
            let dir = options.out.join(sweep_run_dir(index));
            start_of(
                &dir,
                &options.spec(index, first_frame),
                options.retry_failed,
            )
        })
        .collect::<anyhow::Result<Vec<Start>>>()?;
    // Bad input, or a machine without a usable device, fails the shard, not each run.
    if starts.iter().any(|s| !matches!(s, Start::Finished(_))) {
        check_input(options)?;
        drop(Gpu::new()?);
    }
    let mut done = Vec::new();
    for (&index, start) in runs.iter().zip(starts) {
        let spec = options.spec(index, first_frame);
        let dir = options.out.join(sweep_run_dir(index));
        let this = match start {
            Start::Finished(o) => Done::Skipped(o),
            Start::Resume => Done::Resumed(run_one(options, &spec, &dir, true)?),
            Start::Fresh => Done::Ran(run_one(options, &spec, &dir, false)?),
        };
        if !options.quiet {
            eprintln!("{}", describe(&spec, &this));
        }
        done.push((index, this));
        if stop_requested() {
            bail!("interrupted after run {index}: run the same sweep again to go on");
        }
    }
    let merged = if options.shard == Shard::WHOLE {
        Some(merge(&options.out, None)?)
    } else {
        None
    };
    Ok(Swept { runs: done, merged })
}

/// One line about a run: its folder, values, what was done and how it ended.
fn describe(spec: &RunSpec, done: &Done) -> String {
    let values: Vec<String> = spec
        .varied
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect();
    let what = match done {
        Done::Ran(_) => "ran",
        Done::Resumed(_) => "resumed",
        Done::Skipped(_) => "already finished",
    };
    let outcome = done.outcome();
    let how = match &outcome.failure {
        None => format!("complete ({:.1} s)", outcome.wall_s),
        Some(why) => format!("failed: {why}"),
    };
    format!(
        "{} [{}]: {what}, {how}",
        sweep_run_dir(spec.index),
        values.join(" ")
    )
}
