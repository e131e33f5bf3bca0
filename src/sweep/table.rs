//! `sweep.csv`: one row per finished run, in run order: its index, its value of each
//! `--vary` axis, its health (and why a failed run failed), its frames and wall time, and
//! its summary (`summary.rs`).

use super::record::{Outcome, RunSpec};
use super::summary::RunSummary;
use crate::output::csv::{number, text, write_table};
use std::path::Path;

/// A finished run as `sweep.csv` lists it.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow {
    pub spec: RunSpec,
    pub outcome: Outcome,
    pub summary: RunSummary,
}

impl SweepRow {
    /// The run's value of the axis `key`.
    pub fn value(&self, key: &str) -> Option<&str> {
        self.spec
            .varied
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    fn fields(&self) -> Vec<String> {
        let mut fields = vec![self.spec.index.to_string()];
        fields.extend(self.spec.varied.iter().map(|(_, v)| text(v)));
        fields.push(self.outcome.health().into());
        fields.push(self.summary.frames.to_string());
        fields.push(number(self.outcome.wall_s));
        let means = self.summary.means;
        fields.extend(
            [
                means.map(|m| m.omega),
                means.map(|m| m.shaft_power),
                means.map(|m| m.inflow_power),
                means.map(|m| m.efficiency),
            ]
            .map(|v| v.map_or(String::new(), number)),
        );
        fields.push(text(self.outcome.failure.as_deref().unwrap_or("")));
        fields
    }
}

/// The columns after the run index and the axes.
const SUMMARY_COLUMNS: &str =
    "health,frames,wall_s,omega_rad_s,shaft_power_w,inflow_power_w,efficiency,failure";

/// Write `sweep.csv` at `path`: the header names the axes by their keys.
pub fn write(path: &Path, axes: &[String], rows: &[SweepRow]) -> anyhow::Result<()> {
    let mut header = vec!["run".to_string()];
    header.extend(axes.iter().map(|k| text(k)));
    header.push(SUMMARY_COLUMNS.into());
    write_table(path, &header.join(","), rows.iter().map(SweepRow::fields))?;
    Ok(())
}
