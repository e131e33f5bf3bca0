//! A run's summary for `sweep.csv`, from its own logs: the frames it made (`stats.csv`) and,
//! over its frames from `settle` on, the mean omega, shaft and inflow power (`wheel.csv`),
//! and the efficiency: the shaft power over the inflow's hydraulic power.

use crate::output::csv::CsvTable;
use crate::output::names::{STATS_LOG, WHEEL_LOG};
use std::path::Path;

/// Means over a run's settled frames; none for a run without a wheel or without frames
/// past `settle`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Means {
    pub omega: f64,
    pub shaft_power: f64,
    pub inflow_power: f64,
    /// Mean shaft power over mean inflow power (0 without inflow).
    pub efficiency: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSummary {
    /// Frames in the run's logs (frame 0 is the initial state).
    pub frames: usize,
    pub means: Option<Means>,
}

/// The summary of the run in `dir`, whatever state it is in (a failed run's frames too).
pub fn summarize(dir: &Path, settle: u32) -> anyhow::Result<RunSummary> {
    let stats = dir.join(STATS_LOG);
    let frames = if stats.is_file() {
        CsvTable::read(&stats)?.rows.len()
    } else {
        0
    };
    let wheel = dir.join(WHEEL_LOG);
    let means = if wheel.is_file() {
        means(&CsvTable::read(&wheel)?, settle as usize)?
    } else {
        None
    };
    Ok(RunSummary { frames, means })
}

fn means(wheel: &CsvTable, settle: usize) -> anyhow::Result<Option<Means>> {
    let column = |name: &str| -> anyhow::Result<Vec<f64>> {
        Ok(wheel.numbers(name)?.into_iter().skip(settle).collect())
    };
    let (omega, shaft, inflow) = (
        column("omega_rad_s")?,
        column("shaft_power_w")?,
        column("inflow_power_w")?,
    );
    if omega.is_empty() {
        return Ok(None);
    }
    let n = omega.len() as f64;
    // (+ 0.0: a stalled wheel's power is 0, not -0.)
    let mean = |values: &[f64]| values.iter().sum::<f64>() / n + 0.0;
    let (shaft_power, inflow_power) = (mean(&shaft), mean(&inflow));
    Ok(Some(Means {
        omega: mean(&omega),
        shaft_power,
        inflow_power,
        efficiency: if inflow_power > 0.0 {
            shaft_power / inflow_power
        } else {
            0.0
        },
    }))
}
