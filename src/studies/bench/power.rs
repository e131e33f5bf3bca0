//! The power curve of a fed wheel (docs/WHEEL.md): the same scenario under a range of
//! constant load torques, run as a sweep (`render sweep --vary wheel.load_torque=...`); per
//! load the steady omega, shaft power and the inflow's hydraulic power, averaged after the
//! wheel has settled. Efficiency against the tip-speed ratio.

use crate::output::chart::{save_chart, Area};
use crate::output::csv::{number, text, CsvTable};
use crate::scenario::{self, InitialState};
use crate::studies::table::{Column, Table};
use crate::sweep::{sweep, Grid, Shard, SweepOptions, Vary};
use anyhow::{bail, Context};
use glam::DVec3;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, PartialEq)]
pub struct PowerOptions {
    /// A scenario name or path; it must have a wheel and an inflow.
    pub scenario: String,
    pub overrides: Vec<(String, String)>,
    /// Constant load torques (N m).
    pub loads: Vec<f64>,
    /// Frames per load, and how many of them the average leaves out at the start.
    pub frames: u32,
    pub settle: u32,
    pub out: PathBuf,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerPoint {
    pub load_torque: f64,
    /// Means over the averaged frames.
    pub omega: f64,
    pub shaft_power: f64,
    pub inflow_power: f64,
    /// Tip speed over the speed the water reaches the wheel's top with.
    pub tip_speed_ratio: f64,
    pub efficiency: f64,
    /// The run's health ("-" when healthy).
    pub health: &'static str,
}

/// The columns of `power.csv` (`replot` reads them back by name).
const CSV: [Column<PowerPoint>; 7] = [
    ("load_torque_n_m", |p| number(p.load_torque)),
    ("omega_rad_s", |p| number(p.omega)),
    ("shaft_power_w", |p| number(p.shaft_power)),
    ("inflow_power_w", |p| number(p.inflow_power)),
    ("tip_speed_ratio", |p| number(p.tip_speed_ratio)),
    ("efficiency", |p| number(p.efficiency)),
    ("health", |p| text(p.health)),
];

/// Run the loads as a sweep (`crate::sweep`: one resumable run per load in
/// `out/run_NNNN/`, indexed in `out/sweep.csv`); writes `power.csv` and `power.png` under
/// `out`.
pub fn power(options: &PowerOptions) -> anyhow::Result<Vec<PowerPoint>> {
    let mut sets = options.overrides.clone();
    sets.push(("wheel.load_coefficient".into(), "0".into()));
    let (scenario, _) = scenario::load(&options.scenario, &sets)?;
    let initial = InitialState::build(&scenario);
    if initial.inflow_head().is_none() {
        bail!("{} has no wheel or no inflow to sweep", options.scenario);
    }
    let g = DVec3::from(scenario.physics.gravity).length();
    let loads = Vary {
        key: "wheel.load_torque".into(),
        values: options.loads.iter().map(f64::to_string).collect(),
    };
    let swept = sweep(&SweepOptions {
        scenario: options.scenario.clone(),
        sets,
        grid: Grid::new(vec![loads])?,
        frames: options.frames,
        settle: options.settle,
        out: options.out.clone(),
        shard: Shard::WHOLE,
        draw_frames: false,
        retry_failed: false,
        checkpoint_every: None,
        start_from: None,
        quiet: false,
    })?;
    let merged = swept.merged.expect("an unsharded sweep merges its runs");
    let points: Vec<PowerPoint> = merged
        .rows
        .iter()
        .map(|row| {
            let means = row.summary.means;
            let omega = means.map_or(0.0, |m| m.omega);
            PowerPoint {
                load_torque: options.loads[row.spec.index as usize],
                omega,
                shaft_power: means.map_or(0.0, |m| m.shaft_power),
                inflow_power: means.map_or(0.0, |m| m.inflow_power),
                tip_speed_ratio: tip_speed_ratio(&initial, g, omega),
                efficiency: means.map_or(0.0, |m| m.efficiency),
                health: match row.outcome.failure {
                    None => "-",
                    Some(_) => "failed",
                },
            }
        })
        .collect();
    write(&points, &options.out)?;
    Ok(points)
}

/// |omega| times the tip radius over the speed the water reaches the wheel's top with
/// (from the outlet speed and the drop to the top).
fn tip_speed_ratio(initial: &InitialState, g: f64, omega: f64) -> f64 {
    let (Some(wheel), Some(inflow)) = (initial.wheel.as_ref(), initial.inflow) else {
        return 0.0;
    };
    let radius = wheel.reach();
    let drop = (inflow.height - wheel.centre.y - radius).max(0.0);
    let arrival = (inflow.velocity.length_squared() + 2.0 * g * drop).sqrt();
    omega.abs() * radius / arrival
}

/// Recompute the derived columns (tip-speed ratio, efficiency) of an earlier sweep's
/// `power.csv` for `options.scenario`, and write the CSV and chart under `options.out`.
pub fn replot(options: &PowerOptions, csv: &Path) -> anyhow::Result<Vec<PowerPoint>> {
    let table = CsvTable::read(csv)?;
    let (scenario, _) = scenario::load(&options.scenario, &options.overrides)?;
    let initial = InitialState::build(&scenario);
    let g = DVec3::from(scenario.physics.gravity).length();
    let load = table.numbers("load_torque_n_m")?;
    let omega = table.numbers("omega_rad_s")?;
    let shaft = table.numbers("shaft_power_w")?;
    let inflow = table.numbers("inflow_power_w")?;
    let health = table.column("health")?;
    let points: Vec<PowerPoint> = table
        .rows
        .iter()
        .enumerate()
        .map(|(k, row)| PowerPoint {
            load_torque: load[k],
            omega: omega[k],
            shaft_power: shaft[k],
            inflow_power: inflow[k],
            tip_speed_ratio: tip_speed_ratio(&initial, g, omega[k]),
            efficiency: if inflow[k] > 0.0 {
                shaft[k] / inflow[k]
            } else {
                0.0
            },
            health: if row[health] == "-" { "-" } else { "failed" },
        })
        .collect();
    std::fs::create_dir_all(&options.out)
        .with_context(|| format!("cannot create {}", options.out.display()))?;
    write(&points, &options.out)?;
    Ok(points)
}

/// `power.csv` and `power.png` under `out`.
fn write(points: &[PowerPoint], out: &Path) -> anyhow::Result<()> {
    Table::of(&CSV, points).write_csv(&out.join("power.csv"))?;
    draw(points, &out.join("power.png"))
}

/// A Markdown table of the sweep.
pub fn to_markdown(points: &[PowerPoint]) -> String {
    let columns: [Column<PowerPoint>; 7] = [
        ("load torque (N m)", |p| p.load_torque.to_string()),
        ("omega (rad/s)", |p| format!("{:.3}", p.omega)),
        ("shaft power (W)", |p| format!("{:.3}", p.shaft_power)),
        ("inflow power (W)", |p| format!("{:.3}", p.inflow_power)),
        ("tip-speed ratio", |p| format!("{:.3}", p.tip_speed_ratio)),
        ("efficiency", |p| format!("{:.1} %", 100.0 * p.efficiency)),
        ("health", |p| p.health.into()),
    ];
    Table::of(&columns, points).to_string()
}

/// A panel's title and value.
type Panel = (&'static str, fn(&PowerPoint) -> f64);

const WIDTH: u32 = 1200;
const HEIGHT: u32 = 520;

/// Two panels against the tip-speed ratio: shaft power (W), and efficiency (%).
fn draw(points: &[PowerPoint], path: &Path) -> anyhow::Result<()> {
    save_chart(path, (WIDTH, HEIGHT), |root| draw_panels(points, root))
}

fn draw_panels(points: &[PowerPoint], root: &Area) -> Result<(), Box<dyn std::error::Error>> {
    let ratio = points.iter().map(|p| p.tip_speed_ratio).fold(0.0, f64::max) * 1.1 + 1e-3;
    let panels: [Panel; 2] = [
        ("shaft power (W)", |p| p.shaft_power),
        ("efficiency (%)", |p| 100.0 * p.efficiency),
    ];
    for (area, (name, value)) in root.split_evenly((1, 2)).iter().zip(panels) {
        let top = points.iter().map(value).fold(0.0, f64::max) * 1.15 + 1e-6;
        let mut chart = ChartBuilder::on(area)
            .caption(name, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..ratio, 0.0..top)?;
        chart
            .configure_mesh()
            .x_desc("tip speed / water speed at the wheel's top")
            .y_desc(name)
            .label_style(("sans-serif", 14))
            .draw()?;
        let mut line: Vec<(f64, f64)> = points
            .iter()
            .map(|p| (p.tip_speed_ratio, value(p)))
            .collect();
        line.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart.draw_series(LineSeries::new(line.clone(), BLUE.stroke_width(2)))?;
        chart.draw_series(line.into_iter().map(|p| Circle::new(p, 5, BLUE.filled())))?;
    }
    Ok(())
}
