//! The seed's impulse model against the pressure coupling on the four wheel patterns:
//! omega(t) of each under both, side by side (docs/WHEEL.md).

use crate::gpu::Gpu;
use crate::output::chart::{save_chart, Area};
use crate::output::csv::{number, text, write_table};
use crate::studies::stability::run::run;
use crate::studies::stability::{scene, WHEEL_PATTERNS};
use crate::studies::table::{Column, Table};
use anyhow::Context;
use plotters::prelude::*;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, PartialEq)]
pub struct CouplingOptions {
    pub frames: u32,
    /// Spacing as a multiple of each scenario's own.
    pub coarsening: f64,
    pub out: PathBuf,
}

pub const COUPLINGS: [&str; 2] = ["impulse", "impulse+pressure"];

/// omega(t) of one pattern under one coupling.
#[derive(Debug, Clone, PartialEq)]
pub struct OmegaSeries {
    pub scenario: &'static str,
    pub coupling: &'static str,
    /// (t in s, omega in rad/s) at the end of every frame.
    pub omega: Vec<(f64, f64)>,
    /// The run's health ("-" when healthy).
    pub health: &'static str,
}

impl OmegaSeries {
    /// Mean |omega| over the second half of the run (rad/s).
    pub fn late_speed(&self) -> f64 {
        let late = &self.omega[self.omega.len() / 2..];
        late.iter().map(|w| w.1.abs()).sum::<f64>() / late.len().max(1) as f64
    }
}

/// Run every pattern under both couplings; writes `coupling.csv` and `coupling.png`.
pub fn coupling(options: &CouplingOptions) -> anyhow::Result<Vec<OmegaSeries>> {
    std::fs::create_dir_all(&options.out)
        .with_context(|| format!("cannot create {}", options.out.display()))?;
    let gpu = Gpu::new()?;
    let mut all = Vec::new();
    for name in WHEEL_PATTERNS {
        for coupling in COUPLINGS {
            let overrides = [("wheel.coupling".to_string(), format!("\"{coupling}\""))];
            let scenario = scene::load(name, options.coarsening, &overrides)?;
            let initial = crate::scenario::InitialState::build(&scenario);
            let mut omega = Vec::new();
            let outcome = run(&gpu, &scenario, &initial, options.frames, |f| {
                omega.push((f.time, f.stats.wheel_omega as f64));
                ControlFlow::Continue(())
            })?;
            let series = OmegaSeries {
                scenario: name,
                coupling,
                omega,
                health: outcome.trouble.as_ref().map_or("-", |(_, t)| t.check),
            };
            eprintln!(
                "{name}, {coupling}: late mean |omega| {:.3} rad/s ({})",
                series.late_speed(),
                series.health
            );
            all.push(series);
        }
    }
    let rows = all.iter().flat_map(|s| {
        s.omega
            .iter()
            .map(|&(t, w)| vec![text(s.scenario), text(s.coupling), number(t), number(w)])
    });
    write_table(
        &options.out.join("coupling.csv"),
        "scenario,coupling,time_s,omega_rad_s",
        rows,
    )?;
    draw(&all, &options.out.join("coupling.png"))?;
    Ok(all)
}

/// A Markdown table: late mean |omega| per pattern and coupling.
pub fn to_markdown(all: &[OmegaSeries]) -> String {
    let columns: [Column<[OmegaSeries]>; 4] = [
        ("pattern", |pair| pair[0].scenario.into()),
        ("impulse: late mean abs(omega) (rad/s)", |pair| {
            format!("{:.3}", pair[0].late_speed())
        }),
        ("impulse+pressure", |pair| {
            format!("{:.3}", pair[1].late_speed())
        }),
        ("health", |pair| {
            format!("{}, {}", pair[0].health, pair[1].health)
        }),
    ];
    Table::of(&columns, all.chunks(2)).to_string()
}

const WIDTH: u32 = 1400;
const HEIGHT: u32 = 900;

fn draw(all: &[OmegaSeries], path: &Path) -> anyhow::Result<()> {
    save_chart(path, (WIDTH, HEIGHT), |root| draw_panels(all, root))
}

fn draw_panels(all: &[OmegaSeries], root: &Area) -> Result<(), Box<dyn std::error::Error>> {
    let colours = [RED, BLUE];
    for (area, pair) in root.split_evenly((2, 2)).iter().zip(all.chunks(2)) {
        let points = || pair.iter().flat_map(|s| s.omega.iter());
        let end = points().map(|p| p.0).fold(0.0, f64::max).max(1e-3);
        let low = points().map(|p| p.1).fold(0.0, f64::min);
        let high = points().map(|p| p.1).fold(0.0, f64::max);
        let pad = 0.05 * (high - low).max(1e-3);
        let mut chart = ChartBuilder::on(area)
            .caption(pair[0].scenario, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(0.0..end, (low - pad)..(high + pad))?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc("omega (rad/s)")
            .label_style(("sans-serif", 14))
            .draw()?;
        for (series, colour) in pair.iter().zip(colours) {
            chart
                .draw_series(LineSeries::new(
                    series.omega.clone(),
                    colour.stroke_width(2),
                ))?
                .label(series.coupling)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()?;
    }
    Ok(())
}
