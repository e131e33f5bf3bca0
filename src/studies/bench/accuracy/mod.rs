//! `render bench accuracy`: the validation cases over a grid of settings that trade run time
//! for error (`grid.rs`). Writes `accuracy.csv` (one row per run, `record.rs`) and
//! `accuracy.png` (error against wall time per case, Pareto front marked, `chart.rs`) into the
//! output folder.

mod chart;
mod record;

pub use record::Record;

use super::grid::{grid, Case, Point};
use crate::gpu::Gpu;
use crate::scenario::{load, Scenario};
use crate::studies::validation::{dam_break, hydrostatic, wheel, Cost, Overrides};
use anyhow::{anyhow, Context};
use std::path::PathBuf;

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AccuracyOptions {
    /// The full grid (finer resolutions: for a real GPU); otherwise the reduced one, minutes
    /// on a CPU-only machine.
    pub full: bool,
    /// Folder for accuracy.csv and accuracy.png (created if missing).
    pub out: PathBuf,
    /// Only these cases' runs (every case when empty).
    pub cases: Vec<Case>,
}

/// Run the grid, write the CSV and the chart, and return the records.
pub fn accuracy(options: &AccuracyOptions) -> anyhow::Result<Vec<Record>> {
    let gpu = Gpu::new()?;
    std::fs::create_dir_all(&options.out)
        .with_context(|| format!("creating {}", options.out.display()))?;
    let points = grid(options.full, &options.cases);
    let csv = options.out.join("accuracy.csv");
    let device = gpu.describe();
    let mut records = Vec::with_capacity(points.len());
    let mut wheel_runs: Vec<(Point, anyhow::Result<wheel::WheelRun>)> = Vec::new();
    for (k, point) in points.iter().enumerate() {
        eprintln!(
            "[{}/{}] {} l0 = {:.5} m, {}{}",
            k + 1,
            points.len(),
            point.case.name(),
            point.spacing,
            point.variant.name,
            if point.repeat > 0 { " (repeat)" } else { "" }
        );
        let overrides = point.variant.overrides();
        match point.case {
            Case::DamBreak => records.push(record(*point, dam_break(&gpu, point, &overrides))?),
            Case::Hydrostatic => {
                records.push(record(*point, hydrostatic(&gpu, point, &overrides))?)
            }
            Case::Wheel => wheel_runs.push((
                *point,
                wheel::run(&gpu, point.spacing, wheel::DURATION, &overrides),
            )),
        }
        // Rewritten after every run, so that an interrupted benchmark keeps what it measured.
        record::write_csv(&records, &csv, &device)?;
    }
    records.extend(score_wheel(wheel_runs)?);
    mark_medians(&mut records);
    mark_pareto(&mut records);
    record::write_csv(&records, &csv, &device)?;
    let png = options.out.join("accuracy.png");
    chart::draw(&records, &png)?;
    eprintln!("wrote {} and {}", csv.display(), png.display());
    Ok(records)
}

/// Cost, error and the front at each of the experiment's times.
fn dam_break(
    gpu: &Gpu,
    point: &Point,
    overrides: &Overrides,
) -> anyhow::Result<(Cost, f64, String)> {
    let d = dam_break::run(gpu, columns(point), overrides)?;
    let fronts = d
        .comparison
        .iter()
        .map(|(t, sim, exp)| format!("Z({t})={sim:.3}/{exp:.3}"))
        .collect::<Vec<_>>()
        .join(" ");
    let detail = format!("gate_corrected={:.4} {fronts}", d.gate_corrected_error);
    Ok((d.cost, d.rms_relative_error, detail))
}

/// Cost, profile error and the other hydrostatic measurements.
fn hydrostatic(
    gpu: &Gpu,
    point: &Point,
    overrides: &Overrides,
) -> anyhow::Result<(Cost, f64, String)> {
    let h = hydrostatic::run(gpu, point.spacing, Default::default(), overrides)?;
    let detail = format!(
        "slope/rho_g={:.4} bottom_error={:.4} fit_residual_Pa={:.1} roughness_l0={:.3} \
         mean_speed={:.4} max_speed={:.4}",
        h.slope / h.weight_gradient,
        h.bottom_pressure_error,
        h.fit_residual,
        h.surface_roughness / h.spacing,
        h.mean_speed,
        h.max_speed
    );
    Ok((h.cost, h.profile_error, detail))
}

/// The scenario exactly as the point's run loads it.
fn resolved_scenario(point: &Point) -> anyhow::Result<Scenario> {
    let mut overrides = match point.case {
        Case::DamBreak => dam_break::case_overrides(columns(point)),
        Case::Hydrostatic => hydrostatic::case_overrides(point.spacing),
        Case::Wheel => wheel::study_scene(point.spacing),
    };
    overrides.extend(point.variant.overrides());
    load(point.case.scenario(), &overrides)
        .map(|(s, _)| s)
        .map_err(|e| anyhow!("{e}"))
}

/// Particles across the dam-break column.
fn columns(point: &Point) -> u32 {
    (dam_break::COLUMN_WIDTH / point.spacing).round() as u32
}

fn record(point: Point, outcome: anyhow::Result<(Cost, f64, String)>) -> anyhow::Result<Record> {
    let scenario = resolved_scenario(&point)?;
    Ok(match outcome {
        Ok((cost, error, detail)) => Record {
            point,
            scenario,
            cost: Some(cost),
            error: Some(error),
            detail,
            status: "ok".into(),
            median_wall_seconds: None,
            pareto: false,
        },
        Err(e) => Record {
            point,
            scenario,
            cost: None,
            error: None,
            detail: String::new(),
            status: format!("{e:#}"),
            median_wall_seconds: None,
            pareto: false,
        },
    })
}

/// The wheel's error: omega(t) against the finest run with the default settings.
fn score_wheel(runs: Vec<(Point, anyhow::Result<wheel::WheelRun>)>) -> anyhow::Result<Vec<Record>> {
    let finest = runs
        .iter()
        .filter(|(p, r)| p.is_default() && r.is_ok())
        .min_by(|a, b| a.0.spacing.total_cmp(&b.0.spacing))
        .map(|(p, r)| (p.spacing, r.as_ref().expect("filtered").clone()));
    let mut records = Vec::new();
    for (point, outcome) in runs {
        let mut record = record(
            point,
            outcome.as_ref().map_err(|e| anyhow!("{e:#}")).map(|w| {
                let scale = finest.as_ref().map_or(f64::NAN, |f| wheel::rms_omega(&f.1));
                let error = finest
                    .as_ref()
                    .map_or(f64::NAN, |f| wheel::rms_difference(w, &f.1) / scale);
                let last = w.omega.last().map_or(0.0, |o| o.1);
                (
                    w.cost,
                    error,
                    format!("final_omega={last:.4} rms_omega_finest={scale:.4}"),
                )
            }),
        )?;
        let is_reference = finest
            .as_ref()
            .is_some_and(|f| f.0 == point.spacing && point.is_default() && point.repeat == 0);
        if is_reference {
            record.error = None;
            record.status = "reference".into();
        }
        records.push(record);
    }
    Ok(records)
}

/// Set each run's median wall time over the repeats of its settings.
fn mark_medians(records: &mut [Record]) {
    let same =
        |a: &Point, b: &Point| a.case == b.case && a.spacing == b.spacing && a.variant == b.variant;
    let points: Vec<(Point, Option<f64>)> = records
        .iter()
        .map(|r| (r.point, r.cost.map(|c| c.wall_seconds)))
        .collect();
    for record in records.iter_mut() {
        let mut times: Vec<f64> = points
            .iter()
            .filter(|(p, _)| same(p, &record.point))
            .filter_map(|&(_, t)| t)
            .collect();
        times.sort_by(f64::total_cmp);
        record.median_wall_seconds = (!times.is_empty()).then(|| times[times.len() / 2]);
    }
}

/// Mark the settings of each case that no other settings beat in both median wall time and
/// error (first runs only: repeats differ in time alone).
fn mark_pareto(records: &mut [Record]) {
    let scored: Vec<(Case, f64, f64)> = records
        .iter()
        .map(|r| match (r.point.repeat, r.median_wall_seconds, r.error) {
            (0, Some(time), Some(error)) => (r.point.case, time, error),
            _ => (r.point.case, f64::NAN, f64::NAN),
        })
        .collect();
    for (i, record) in records.iter_mut().enumerate() {
        let (case, time, error) = scored[i];
        if !(time.is_finite() && error.is_finite()) {
            continue;
        }
        record.pareto = !scored.iter().enumerate().any(|(j, &(c, t, e))| {
            j != i && c == case && t <= time && e <= error && (t < time || e < error)
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_point_of_both_grids_loads_its_scenario() {
        for full in [false, true] {
            for point in grid(full, &[]) {
                let scenario =
                    resolved_scenario(&point).unwrap_or_else(|e| panic!("{point:?}: {e}"));
                assert!((scenario.particles.spacing - point.spacing).abs() < 1e-12);
            }
        }
    }
}
