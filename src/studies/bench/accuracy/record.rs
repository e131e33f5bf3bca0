//! The record of one accuracy run, and `accuracy.csv`: one row per run.

use crate::output::csv::{number, text};
use crate::output::OutputError;
use crate::scenario::{DensityWeight, Scenario};
use crate::studies::bench::grid::Point;
use crate::studies::table::{Column, Table};
use crate::studies::validation::Cost;
use std::path::Path;

/// One run: its settings, cost and error.
#[derive(Debug, Clone)]
pub struct Record {
    pub point: Point,
    /// The resolved scenario the run used (physics and time as run).
    pub scenario: Scenario,
    pub cost: Option<Cost>,
    /// The case's error measure (`Case::error_measure`); None when the run failed or is the
    /// wheel's reference run.
    pub error: Option<f64>,
    /// Further measurements, "name=value" separated by spaces.
    pub detail: String,
    /// "ok", "reference", or why the run stopped.
    pub status: String,
    /// Median wall time over the repeats of these settings (this run's own without repeats).
    pub median_wall_seconds: Option<f64>,
    /// No other settings of the case are both faster (median wall time) and more accurate;
    /// set on the first run of each settings only.
    pub pareto: bool,
}

/// A number, or an empty field.
fn optional(value: Option<f64>) -> String {
    value.map_or(String::new(), number)
}

/// Write `accuracy.csv` at `path`: one row per record, each with the device it ran on.
pub fn write_csv(records: &[Record], path: &Path, device: &str) -> Result<(), OutputError> {
    let columns: [Column<(&Record, &str)>; 22] = [
        ("case", |(r, _)| text(r.point.case.name())),
        ("variant", |(r, _)| text(r.point.variant.name)),
        ("repeat", |(r, _)| r.point.repeat.to_string()),
        ("spacing", |(r, _)| number(r.point.spacing)),
        ("re_gradient", |(r, _)| {
            number(r.scenario.physics.re_gradient)
        }),
        ("re_density", |(r, _)| number(r.scenario.physics.re_density)),
        ("density_weight", |(r, _)| {
            match r.scenario.physics.density_weight {
                DensityWeight::Smooth => "smooth",
                DensityWeight::Standard => "standard",
            }
            .into()
        }),
        ("courant_flow", |(r, _)| {
            number(r.scenario.time.courant_flow)
        }),
        ("courant_acoustic", |(r, _)| {
            number(r.scenario.time.courant_acoustic)
        }),
        ("sound_speed", |(r, _)| {
            number(r.scenario.physics.sound_speed)
        }),
        ("fluid_particles", |(r, _)| {
            r.cost
                .map_or(String::new(), |c| c.fluid_particles.to_string())
        }),
        ("particles", |(r, _)| {
            r.cost.map_or(String::new(), |c| c.particles.to_string())
        }),
        ("steps", |(r, _)| {
            r.cost.map_or(String::new(), |c| c.steps.to_string())
        }),
        ("wall_s", |(r, _)| optional(r.cost.map(|c| c.wall_seconds))),
        ("median_wall_s", |(r, _)| optional(r.median_wall_seconds)),
        ("particle_steps_per_s", |(r, _)| {
            optional(r.cost.map(|c| c.particle_steps_per_second()))
        }),
        ("sim_s_per_wall_s", |(r, _)| {
            optional(r.cost.map(|c| c.speed()))
        }),
        ("error", |(r, _)| optional(r.error)),
        ("pareto", |(r, _)| r.pareto.to_string()),
        ("status", |(r, _)| text(&r.status)),
        ("detail", |(r, _)| text(&r.detail)),
        ("device", |(_, device)| text(device)),
    ];
    let rows: Vec<(&Record, &str)> = records.iter().map(|r| (r, device)).collect();
    Table::of(&columns, &rows).write_csv(path)
}
