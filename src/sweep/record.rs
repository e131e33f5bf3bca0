//! What a sweep keeps in each run's folder beside the run's own files: `run.toml`, the
//! run's place in the sweep (written before it starts), and `outcome.toml`, how it ended
//! (written once it has; a run with it is finished and is not run again).

use crate::output::names::{SWEEP_OUTCOME_FILE, SWEEP_RUN_FILE};
use crate::output::write_atomic;
use anyhow::Context;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A run of a sweep: what makes it this run and not another.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    pub index: u32,
    /// Runs in the whole sweep.
    pub runs: u32,
    /// `--scenario` as given.
    pub scenario: String,
    /// The sweep's `--set` overrides, then this run's value of each `--vary` axis.
    pub sets: Vec<(String, String)>,
    pub varied: Vec<(String, String)>,
    /// Frames the run makes (after `first_frame`).
    pub frames: u32,
    /// Frames left out of the run's summary at its start (not part of what the run is).
    pub settle: u32,
    /// The run folder whose checkpoint the run starts from (`--start-from`), and that
    /// checkpoint's frame; none: the run starts from the scenario's initial state.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_from: Option<String>,
    #[serde(default)]
    pub first_frame: u32,
}

impl RunSpec {
    /// The overrides of the run: the sets, then the varied values.
    pub fn overrides(&self) -> Vec<(String, String)> {
        self.sets.iter().chain(&self.varied).cloned().collect()
    }

    /// The frame the run ends before: its logs' length when it is complete.
    pub fn end_frame(&self) -> u32 {
        self.first_frame + self.frames
    }

    /// Whether `other` is the same run (the settling is only how it is summarised).
    pub fn same_run(&self, other: &RunSpec) -> bool {
        RunSpec {
            settle: other.settle,
            ..self.clone()
        } == *other
    }

    pub fn read(dir: &Path) -> anyhow::Result<Option<RunSpec>> {
        read_toml(&dir.join(SWEEP_RUN_FILE))
    }

    pub fn write(&self, dir: &Path) -> anyhow::Result<()> {
        write_toml(&dir.join(SWEEP_RUN_FILE), self)
    }
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Outcome {
    /// The run's error on one line, or none for a run that made all its frames.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
    /// Wall-clock seconds of the invocation that finished it (a resumed run's last part).
    pub wall_s: f64,
}

impl Outcome {
    /// "complete", or "failed".
    pub fn health(&self) -> &'static str {
        if self.failure.is_some() {
            "failed"
        } else {
            "complete"
        }
    }

    pub fn read(dir: &Path) -> anyhow::Result<Option<Outcome>> {
        read_toml(&dir.join(SWEEP_OUTCOME_FILE))
    }

    pub fn write(&self, dir: &Path) -> anyhow::Result<()> {
        write_toml(&dir.join(SWEEP_OUTCOME_FILE), self)
    }

    /// Mark the run in `dir` unfinished.
    pub fn remove(dir: &Path) -> anyhow::Result<()> {
        let path = dir.join(SWEEP_OUTCOME_FILE);
        match std::fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                Err(e).with_context(|| format!("cannot remove {}", path.display()))
            }
            _ => Ok(()),
        }
    }
}

/// A TOML file, or none where there is no file.
fn read_toml<T: for<'de> Deserialize<'de>>(path: &Path) -> anyhow::Result<Option<T>> {
    let text = match std::fs::read_to_string(path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", path.display())),
    };
    toml::from_str(&text).map(Some).with_context(|| {
        format!(
            "{} is not a sweep's record: remove the run's folder to run it again",
            path.display()
        )
    })
}

fn write_toml<T: Serialize>(path: &Path, value: &T) -> anyhow::Result<()> {
    let text = toml::to_string(value).context("a sweep record as TOML")?;
    Ok(write_atomic(path, text.as_bytes())?)
}
