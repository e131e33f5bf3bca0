//! The record of one accuracy run, and `accuracy.csv`: one row per run.

use crate::scenario::{DensityWeight, Scenario};
use crate::studies::bench::grid::Point;
use crate::studies::validation::Cost;
use anyhow::Context;
use std::fmt::Write as _;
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

/// Write `accuracy.csv` at `path`.
pub fn write_csv(records: &[Record], path: &Path, device: &str) -> anyhow::Result<()> {
    std::fs::write(path, to_csv(records, device))
        .with_context(|| format!("writing {}", path.display()))
}

fn to_csv(records: &[Record], device: &str) -> String {
    let mut csv = String::from(
        "case,variant,repeat,spacing,re_gradient,re_density,density_weight,courant_flow,\
         courant_acoustic,sound_speed,fluid_particles,particles,steps,wall_s,\
         median_wall_s,particle_steps_per_s,sim_s_per_wall_s,error,pareto,status,detail,device\n",
    );
    for r in records {
        let p = &r.scenario.physics;
        let t = &r.scenario.time;
        let number = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6}"));
        let _ = writeln!(
            csv,
            "{},{},{},{:.6},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},\"{}\",\"{}\",\"{}\"",
            r.point.case.name(),
            r.point.variant.name,
            r.point.repeat,
            r.point.spacing,
            p.re_gradient,
            p.re_density,
            match p.density_weight {
                DensityWeight::Smooth => "smooth",
                DensityWeight::Standard => "standard",
            },
            t.courant_flow,
            t.courant_acoustic,
            p.sound_speed,
            r.cost
                .map_or(String::new(), |c| c.fluid_particles.to_string()),
            r.cost.map_or(String::new(), |c| c.particles.to_string()),
            r.cost.map_or(String::new(), |c| c.steps.to_string()),
            number(r.cost.map(|c| c.wall_seconds)),
            number(r.median_wall_seconds),
            number(r.cost.map(|c| c.particle_steps_per_second())),
            number(r.cost.map(|c| c.speed())),
            number(r.error),
            r.pareto,
            r.status.replace('"', "'"),
            r.detail,
            device,
        );
    }
    csv
}
