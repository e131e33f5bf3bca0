//! A long run of a scene at its default settings, recording per frame the fluid's largest
//! speed, its mean number-density ratio, the escaped particles and the wheel's kinetic energy
//! 0.5 I omega^2; written as a CSV and a chart.

use super::chart::{self, Panel, Scale};
use super::run::{run, Outcome};
use super::scene;
use crate::gpu::Gpu;
use crate::output::csv::{number, write_table, CsvTable};
use crate::output::names::{SCENARIO_FILE, STATS_LOG, WHEEL_LOG};
use crate::scenario::InitialState;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

/// One frame of the record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub frame: u32,
    pub time: f64,
    pub substeps: u32,
    /// s.
    pub dt: f64,
    pub max_speed: f64,
    pub mean_density_ratio: f64,
    pub max_density_ratio: f64,
    pub escaped: u32,
    pub wheel_omega: f64,
    pub wheel_energy: f64,
}

const HEADER: &str = "frame,time_s,substeps,dt_s,max_speed_m_s,mean_density_ratio,\
    max_density_ratio,escaped_particles,wheel_omega_rad_s,wheel_kinetic_energy_j";

impl Sample {
    /// The CSV fields, in `HEADER`'s order.
    fn fields(&self) -> Vec<String> {
        vec![
            self.frame.to_string(),
            number(self.time),
            self.substeps.to_string(),
            number(self.dt),
            number(self.max_speed),
            number(self.mean_density_ratio),
            number(self.max_density_ratio),
            self.escaped.to_string(),
            number(self.wheel_omega),
            number(self.wheel_energy),
        ]
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct LongRun {
    pub scenario: String,
    pub spacing: f64,
    pub frames_asked: u32,
    pub outcome: Outcome,
    pub samples: Vec<Sample>,
    pub csv: PathBuf,
    pub chart: PathBuf,
    /// The chart's time axis and its panels' scales, top to bottom: max speed (m/s), mean
    /// density ratio, escaped particles, wheel kinetic energy (J).
    pub time_scale: Scale,
    pub scales: [Scale; 4],
}

impl LongRun {
    pub fn peak_wheel_energy(&self) -> f64 {
        self.samples
            .iter()
            .map(|s| s.wheel_energy)
            .fold(0.0, f64::max)
    }

    /// Mean density ratio of the first and last frame.
    pub fn density_drift(&self) -> (f64, f64) {
        let ratio = |s: Option<&Sample>| s.map_or(f64::NAN, |s| s.mean_density_ratio);
        (ratio(self.samples.first()), ratio(self.samples.last()))
    }
}

/// Run `frames` frames of `name` (spacing times `coarsening`) and write
/// `long-run-NAME.csv` and `long-run-NAME.png` under `out`.
pub fn long_run(
    gpu: &Gpu,
    name: &str,
    coarsening: f64,
    frames: u32,
    out: &Path,
) -> anyhow::Result<LongRun> {
    let scenario = scene::load(name, coarsening, &[])?;
    let initial = InitialState::build(&scenario);
    let inertia = initial.wheel.as_ref().map_or(0.0, |w| w.inertia);
    let mut samples = Vec::with_capacity(frames as usize);
    let outcome = run(gpu, &scenario, &initial, frames, |f| {
        let omega = f.stats.wheel_omega as f64;
        samples.push(Sample {
            frame: f.index,
            time: f.time,
            substeps: f.substeps,
            dt: f.dt,
            max_speed: f.stats.max_speed as f64,
            mean_density_ratio: f.stats.mean_density_ratio(),
            max_density_ratio: f.stats.max_density_ratio as f64,
            escaped: f.stats.escaped,
            wheel_omega: omega,
            wheel_energy: 0.5 * inertia * omega * omega,
        });
        if f.index % 100 == 0 {
            eprintln!("{name}: frame {} of {frames}", f.index);
        }
        ControlFlow::Continue(())
    })?;
    let duration = frames as f64 * scenario.time.frame_interval;
    let record = write_record(name, &samples, duration, out)?;
    Ok(LongRun {
        scenario: name.to_string(),
        spacing: initial.spacing,
        frames_asked: frames,
        outcome,
        samples,
        csv: record.csv,
        chart: record.chart,
        time_scale: record.time_scale,
        scales: record.scales,
    })
}

/// The files of a record and the chart's scales.
pub struct Record {
    pub csv: PathBuf,
    pub chart: PathBuf,
    pub time_scale: Scale,
    pub scales: [Scale; 4],
}

/// The chart's panels, top to bottom.
const TITLES: [&str; 4] = [
    "largest speed (m/s)",
    "mean n / n0 of the fluid",
    "escaped particles",
    "wheel's kinetic energy (J)",
];

/// Write `long-run-NAME.csv` and `long-run-NAME.png` under `out`.
fn write_record(
    name: &str,
    samples: &[Sample],
    duration: f64,
    out: &Path,
) -> anyhow::Result<Record> {
    let csv = out.join(format!("long-run-{name}.csv"));
    write_table(&csv, HEADER, samples.iter().map(Sample::fields))?;
    draw_record(name, samples, duration, csv, out)
}

/// Draw `long-run-NAME.png` under `out` for the record `csv` holds.
fn draw_record(
    name: &str,
    samples: &[Sample],
    duration: f64,
    csv: PathBuf,
    out: &Path,
) -> anyhow::Result<Record> {
    let series = |value: fn(&Sample) -> f64| -> Vec<(f64, f64)> {
        samples.iter().map(|s| (s.time, value(s))).collect()
    };
    let largest = |points: &[(f64, f64)]| points.iter().map(|p| p.1).fold(0.0, f64::max);
    let speed = series(|s| s.max_speed);
    let density = series(|s| s.mean_density_ratio);
    let escaped = series(|s| s.escaped as f64);
    let energy = series(|s| s.wheel_energy);
    let (low, high) = density
        .iter()
        .fold((1.0f64, 1.0f64), |(l, h), p| (l.min(p.1), h.max(p.1)));
    let scales = [
        Scale::covering(0.0, largest(&speed), 1.0),
        Scale::covering(low, high, 0.02),
        Scale::covering(0.0, largest(&escaped), 10.0),
        Scale::covering(0.0, largest(&energy), 1e-6),
    ];
    let time_scale = Scale::time(duration);
    let panels: Vec<Panel> = [speed, density, escaped, energy]
        .into_iter()
        .zip(scales)
        .zip(TITLES)
        .map(|((points, scale), title)| Panel {
            title,
            points,
            scale,
        })
        .collect();
    let chart_path = out.join(format!("long-run-{name}.png"));
    chart::draw(&chart_path, time_scale, &panels)?;
    Ok(Record {
        csv,
        chart: chart_path,
        time_scale,
        scales,
    })
}

/// The chart again from an earlier record, `long-run-NAME.csv` (its columns by name), drawn
/// under `out`; the record itself is left as it is.
pub fn from_record(csv: &Path, name: &str, out: &Path) -> anyhow::Result<(Vec<Sample>, Record)> {
    let table = CsvTable::read(csv)?;
    let column = |name: &str| table.numbers(name);
    let columns = HEADER
        .split(',')
        .map(column)
        .collect::<Result<Vec<_>, _>>()?;
    let samples: Vec<Sample> = (0..table.rows.len())
        .map(|k| {
            let value = |c: usize| columns[c][k];
            Sample {
                frame: value(0) as u32,
                time: value(1),
                substeps: value(2) as u32,
                dt: value(3),
                max_speed: value(4),
                mean_density_ratio: value(5),
                max_density_ratio: value(6),
                escaped: value(7) as u32,
                wheel_omega: value(8),
                wheel_energy: value(9),
            }
        })
        .collect();
    let duration = samples.last().map_or(0.0, |s| s.time);
    let record = draw_record(name, &samples, duration, csv.to_path_buf(), out)?;
    Ok((samples, record))
}

/// The same record from a render's output folder (`scenario.toml`, `stats.csv`,
/// `wheel.csv`, their columns by name), for a run made with `render`; frame 0, the initial
/// state, is left out.
pub fn from_output(folder: &Path, name: &str, out: &Path) -> anyhow::Result<(Vec<Sample>, Record)> {
    let (scenario, _) = crate::scenario::load(&folder.join(SCENARIO_FILE).to_string_lossy(), &[])?;
    let inertia = InitialState::build(&scenario)
        .wheel
        .map_or(0.0, |w| w.inertia);
    let stats = CsvTable::read(&folder.join(STATS_LOG))?;
    let omega = if scenario.wheel.is_some() {
        CsvTable::read(&folder.join(WHEEL_LOG))?.numbers("omega_rad_s")?
    } else {
        Vec::new()
    };
    let frame = stats.numbers("frame")?;
    let time = stats.numbers("time_s")?;
    let steps = stats.numbers("steps")?;
    let dt = stats.numbers("dt_s")?;
    let max_speed = stats.numbers("max_speed_m_s")?;
    let mean_density_ratio = stats.numbers("mean_density_ratio")?;
    let max_density_ratio = stats.numbers("max_density_ratio")?;
    let escaped = stats.numbers("escaped_particles")?;
    let samples: Vec<Sample> = (1..stats.rows.len())
        .map(|k| {
            let omega = omega.get(k).copied().unwrap_or(0.0);
            Sample {
                frame: frame[k] as u32,
                time: time[k],
                // The log counts the steps since the start.
                substeps: (steps[k] - steps[k - 1]) as u32,
                dt: dt[k],
                max_speed: max_speed[k],
                mean_density_ratio: mean_density_ratio[k],
                max_density_ratio: max_density_ratio[k],
                escaped: escaped[k] as u32,
                wheel_omega: omega,
                wheel_energy: 0.5 * inertia * omega * omega,
            }
        })
        .collect();
    let duration = samples.last().map_or(0.0, |s| s.time);
    let record = write_record(name, &samples, duration, out)?;
    Ok((samples, record))
}
