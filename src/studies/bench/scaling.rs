//! `render bench scaling`: the cost of a fluid-particle-step as the dam break grows from
//! about 10 thousand to 300 thousand fluid particles (finer spacings), as `scaling.csv`, a
//! chart `scaling.png` and a Markdown table (docs/PERFORMANCE.md).

use super::speed::{measure, SpeedOptions, SpeedRecord};
use crate::gpu::Gpu;
use crate::output::chart::{save_chart, Area};
use crate::output::csv::{number, write_table};
use crate::studies::table::{Column, Table};
use anyhow::Context;
use plotters::prelude::*;
use std::path::Path;

/// Spacings of the dam break (8000 fluid particles at 7.3 mm, as l0^-3): about 10k, 30k,
/// 100k and 300k fluid particles.
pub const SPACINGS: [f64; 4] = [0.0068, 0.0047, 0.0031, 0.00218];

/// One size: its speed record and the wall time per fluid-particle-step (ns).
#[derive(Debug, Clone)]
pub struct Size {
    pub spacing: f64,
    pub record: SpeedRecord,
    pub nanoseconds: f64,
}

/// The dam break at each spacing, timed as `render bench speed` times a case.
pub fn scaling(spacings: &[f64], options: &SpeedOptions) -> anyhow::Result<Vec<Size>> {
    let gpu = Gpu::new()?;
    let mut sizes = Vec::new();
    for &spacing in spacings {
        let case = format!("dam-break@particles.spacing={spacing}");
        let record = measure(&gpu, &case, options)?;
        let nanoseconds = 1e9 / record.fluid_steps_per_second;
        eprintln!(
            "{spacing} m: {} fluid, {nanoseconds:.0} ns per step",
            record.fluid
        );
        sizes.push(Size {
            spacing,
            record,
            nanoseconds,
        });
    }
    std::fs::create_dir_all(&options.out)
        .with_context(|| format!("creating {}", options.out.display()))?;
    let rows = sizes.iter().map(|s| {
        vec![
            number(s.spacing),
            s.record.fluid.to_string(),
            s.record.steps.to_string(),
            number(s.record.seconds),
            number(s.record.fluid_steps_per_second),
            number(s.nanoseconds),
        ]
    });
    let header = "spacing_m,fluid,steps,seconds,fluid_steps_per_s,ns_per_fluid_step";
    write_table(&options.out.join("scaling.csv"), header, rows)?;
    draw(&sizes, &options.out.join("scaling.png"))?;
    Ok(sizes)
}

/// The sizes as a Markdown table, with each cost against the median.
pub fn to_markdown(sizes: &[Size]) -> String {
    let mut costs: Vec<f64> = sizes.iter().map(|s| s.nanoseconds).collect();
    costs.sort_by(f64::total_cmp);
    let median = costs.get(costs.len() / 2).copied().unwrap_or(1.0);
    let columns: [Column<Size>; 5] = [
        ("l0 (m)", |s| s.spacing.to_string()),
        ("fluid", |s| s.record.fluid.to_string()),
        ("fluid-particle-steps/s", |s| {
            format!("{:.3e}", s.record.fluid_steps_per_second)
        }),
        ("ns per fluid-particle-step", |s| {
            format!("{:.0}", s.nanoseconds)
        }),
        ("steps", |s| s.record.steps.to_string()),
    ];
    let mut text = Table::of(&columns, sizes.iter()).to_string();
    for s in sizes {
        text.push_str(&format!(
            "\n{} fluid: {:+.0} % of the median cost",
            s.record.fluid,
            100.0 * (s.nanoseconds / median - 1.0)
        ));
    }
    text
}

fn draw(sizes: &[Size], path: &Path) -> anyhow::Result<()> {
    save_chart(path, (900, 600), |root| draw_panel(sizes, root))
}

fn draw_panel(sizes: &[Size], root: &Area) -> Result<(), Box<dyn std::error::Error>> {
    let points: Vec<(f64, f64)> = sizes
        .iter()
        .map(|s| (s.record.fluid as f64, s.nanoseconds))
        .collect();
    let top = points.iter().map(|p| p.1).fold(0.0, f64::max) * 1.3;
    let (left, right) = points
        .iter()
        .fold((f64::MAX, 0.0f64), |(l, r), p| (l.min(p.0), r.max(p.0)));
    let mut chart = ChartBuilder::on(root)
        .caption(
            "dam break: wall time per fluid-particle-step",
            ("sans-serif", 22),
        )
        .margin(16)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d((left * 0.7..right * 1.4).log_scale(), 0.0..top.max(1.0))?;
    chart
        .configure_mesh()
        .x_desc("fluid particles")
        .y_desc("ns per fluid-particle-step")
        .label_style(("sans-serif", 14))
        .draw()?;
    chart.draw_series(LineSeries::new(points.clone(), BLUE.stroke_width(2)))?;
    chart.draw_series(points.iter().map(|&p| Circle::new(p, 5, BLUE.filled())))?;
    Ok(())
}
