//! The merge: the finished runs of a sweep's folder, whichever shards made them, indexed in
//! `sweep.csv` and drawn in `sweep.png`; the runs not finished are listed.

use super::record::{Outcome, RunSpec};
use super::table::{self, SweepRow};
use super::{chart, summary};
use crate::output::names::{sweep_run_dir, SWEEP_CHART, SWEEP_TABLE};
use anyhow::{bail, Context};
use std::path::{Path, PathBuf};

/// The finished runs of a sweep folder, and which of its runs are not finished.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    pub rows: Vec<SweepRow>,
    pub axes: Vec<String>,
    /// Runs in the sweep, and the indices of those not finished (absent or interrupted).
    pub runs: u32,
    pub unfinished: Vec<u32>,
    pub table: PathBuf,
    /// `sweep.png`, where a finished run has a summary to draw.
    pub chart: Option<PathBuf>,
}

impl std::fmt::Display for Merged {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let failed = self
            .rows
            .iter()
            .filter(|r| r.outcome.failure.is_some())
            .count();
        write!(
            f,
            "{}: {} of {} runs finished ({failed} failed)",
            self.table.display(),
            self.rows.len(),
            self.runs
        )?;
        if !self.unfinished.is_empty() {
            let names: Vec<String> = self.unfinished.iter().map(|&i| sweep_run_dir(i)).collect();
            write!(f, "; not finished: {}", names.join(", "))?;
        }
        if let Some(chart) = &self.chart {
            write!(f, "; chart: {}", chart.display())?;
        }
        Ok(())
    }
}

/// The run folders under `out` with their records, by index.
fn run_folders(out: &Path) -> anyhow::Result<Vec<(PathBuf, RunSpec)>> {
    let entries = std::fs::read_dir(out)
        .with_context(|| format!("cannot read the sweep folder {}", out.display()))?;
    let mut found = Vec::new();
    for entry in entries {
        let dir = entry
            .with_context(|| format!("cannot read {}", out.display()))?
            .path();
        let named = dir
            .file_name()
            .and_then(|n| n.to_str())
            .is_some_and(|n| n.starts_with("run_"));
        if !(named && dir.is_dir()) {
            continue;
        }
        if let Some(spec) = RunSpec::read(&dir)? {
            found.push((dir, spec));
        }
    }
    found.sort_by_key(|(_, s)| s.index);
    Ok(found)
}

/// Index the finished runs of the sweep in `out` in `sweep.csv`, and draw `sweep.png`;
/// each run's summary leaves out `settle` frames (default: the sweep's `--settle`).
pub fn merge(out: &Path, settle: Option<u32>) -> anyhow::Result<Merged> {
    let folders = run_folders(out)?;
    let Some((_, first)) = folders.first() else {
        bail!(
            "{} holds no run of a sweep (no run_NNNN/run.toml): check the folder",
            out.display()
        );
    };
    let axes: Vec<String> = first.varied.iter().map(|(k, _)| k.clone()).collect();
    let mut rows = Vec::new();
    for (dir, spec) in &folders {
        let keys: Vec<&String> = spec.varied.iter().map(|(k, _)| k).collect();
        if spec.runs != first.runs || keys != axes.iter().collect::<Vec<_>>() {
            bail!(
                "{} belongs to another sweep than {} (its axes or run count differ): \
                 merge one sweep's folder at a time",
                dir.display(),
                sweep_run_dir(first.index)
            );
        }
        if let Some(outcome) = Outcome::read(dir)? {
            let settle = spec.first_frame + settle.unwrap_or(spec.settle);
            let summary = summary::summarize(dir, settle)?;
            rows.push(SweepRow {
                spec: spec.clone(),
                outcome,
                summary,
            });
        }
    }
    let unfinished = (0..first.runs)
        .filter(|i| !rows.iter().any(|r| r.spec.index == *i))
        .collect();
    let table = out.join(SWEEP_TABLE);
    table::write(&table, &axes, &rows)?;
    let chart = rows
        .iter()
        .any(|r| r.summary.means.is_some())
        .then(|| out.join(SWEEP_CHART));
    if let Some(path) = &chart {
        chart::draw(path, &axes, &rows)?;
    }
    Ok(Merged {
        rows,
        axes,
        runs: first.runs,
        unfinished,
        table,
        chart,
    })
}
