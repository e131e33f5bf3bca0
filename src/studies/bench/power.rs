//! The power curve of a fed wheel (docs/WHEEL.md): the same scenario under a range of
//! constant load torques; per load the steady omega, shaft power and the inflow's hydraulic
//! power, averaged after the wheel has settled. Efficiency against the tip-speed ratio.

use crate::output::chart::{save_chart, Area};
use crate::gpu::Gpu;
use crate::output::csv::{number, text, CsvTable};
use crate::physics::hydraulic_power;
use crate::scenario::{self, InitialState};
use crate::studies::stability::run::run;
use crate::studies::table::{Column, Table};
use anyhow::{anyhow, bail, Context};
use glam::DVec3;
use plotters::prelude::*;
use std::ops::ControlFlow;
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

/// Run the sweep; writes `power.csv` and `power.png` under `out`.
pub fn power(options: &PowerOptions) -> anyhow::Result<Vec<PowerPoint>> {
    if options.settle >= options.frames {
        bail!(
            "--settle {} leaves no frame of the {} to average",
            options.settle,
            options.frames
        );
    }
    std::fs::create_dir_all(&options.out)
        .with_context(|| format!("cannot create {}", options.out.display()))?;
    let gpu = Gpu::new()?;
    let mut points = Vec::new();
    for &load in &options.loads {
        let mut overrides = options.overrides.clone();
        overrides.push(("wheel.load_torque".into(), load.to_string()));
        overrides.push(("wheel.load_coefficient".into(), "0".into()));
        let (scenario, _) = scenario::load(&options.scenario, &overrides)?;
        let initial = InitialState::build(&scenario);
        let (head, speed) = initial
            .inflow_head()
            .ok_or_else(|| anyhow!("{} has no wheel or no inflow to sweep", options.scenario))?;
        let g = DVec3::from(scenario.physics.gravity).length();
        let interval = scenario.time.frame_interval;
        let mass = scenario.physics.density * initial.spacing.powi(3);
        let (mut omega, mut shaft, mut inflow, mut counted) = (0.0, 0.0, 0.0, 0u32);
        let mut emitted = 0u32;
        let outcome = run(&gpu, &scenario, &initial, options.frames, |f| {
            let w = f.stats.wheel_omega as f64;
            let new = f.stats.emitted - emitted;
            emitted = f.stats.emitted;
            if f.index >= options.settle {
                omega += w;
                shaft += -(f.stats.wheel_load_impulse as f64 / interval) * w;
                inflow += hydraulic_power(new as f64 * mass / interval, head, speed, g);
                counted += 1;
            }
            ControlFlow::Continue(())
        })?;
        let n = counted.max(1) as f64;
        let point = PowerPoint {
            load_torque: load,
            omega: omega / n,
            shaft_power: shaft / n,
            inflow_power: inflow / n,
            tip_speed_ratio: tip_speed_ratio(&initial, g, omega / n),
            efficiency: if inflow > 0.0 { shaft / inflow } else { 0.0 },
            health: outcome.trouble.as_ref().map_or("-", |(_, t)| t.check),
        };
        eprintln!(
            "load {load} N m: omega {:.3} rad/s, shaft {:.3} W of {:.3} W ({})",
            point.omega, point.shaft_power, point.inflow_power, point.health
        );
        points.push(point);
    }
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
