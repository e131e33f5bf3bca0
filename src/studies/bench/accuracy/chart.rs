//! The accuracy chart: one panel per case, error against wall time on log axes, one colour
//! per variant, larger markers for finer resolutions, the Pareto front as a black line through
//! ringed points.

use super::record::Record;
use crate::output::chart::{save_chart, Area};
use crate::studies::bench::grid::{Case, VARIANTS};
use plotters::prelude::*;
use std::path::Path;

const WIDTH: u32 = 1800;
const HEIGHT: u32 = 640;
const LEGEND_WIDTH: u32 = 300;

/// Draw the records' chart into a PNG at `path`.
pub fn draw(records: &[Record], path: &Path) -> anyhow::Result<()> {
    save_chart(path, (WIDTH, HEIGHT), |root| draw_panels(records, root))
}

/// (median wall s, error, marker radius, variant index, on the Pareto front) of a case's
/// scored settings.
fn points(records: &[Record], case: Case) -> Vec<(f64, f64, u32, usize, bool)> {
    let mut spacings: Vec<f64> = records
        .iter()
        .filter(|r| r.point.case == case)
        .map(|r| r.point.spacing)
        .collect();
    spacings.sort_by(|a, b| b.total_cmp(a));
    spacings.dedup();
    records
        .iter()
        .filter(|r| r.point.case == case && r.point.repeat == 0)
        .filter_map(|r| {
            let time = r.median_wall_seconds?;
            let error = r.error.filter(|e| e.is_finite() && *e > 0.0)?;
            let rank = spacings.iter().position(|&s| s == r.point.spacing)? as u32;
            let variant = VARIANTS.iter().position(|v| *v == r.point.variant)?;
            Some((time, error, 3 + 2 * rank, variant, r.pareto))
        })
        .collect()
}

/// The y axis's description.
fn error_axis(case: Case) -> &'static str {
    match case {
        Case::DamBreak => "RMS relative error of the front Z(T)",
        Case::Hydrostatic => "RMS of P - rho g (h - y), / rho g h",
        Case::Wheel => "RMS of omega - omega(finest), / RMS omega",
    }
}

/// Ticks at 1, 2 and 5 times the powers of ten inside the range.
fn ticks(range: std::ops::Range<f64>) -> Vec<f64> {
    let first = range.start.log10().floor() as i32;
    let last = range.end.log10().ceil() as i32;
    (first..=last)
        .flat_map(|e| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(e)))
        .filter(|t| range.contains(t))
        .collect()
}

/// A tick label with two or three significant digits.
fn tick(v: &f64) -> String {
    match v.abs() {
        a if a >= 10.0 => format!("{v:.0}"),
        a if a >= 1.0 => format!("{v:.1}"),
        a if a >= 0.01 => format!("{v:.3}"),
        _ => format!("{v:.0e}"),
    }
}

fn draw_panels(records: &[Record], root: &Area) -> Result<(), Box<dyn std::error::Error>> {
    let (plots, legend) = root.split_horizontally(WIDTH - LEGEND_WIDTH);
    for (panel, case) in plots.split_evenly((1, 3)).iter().zip(Case::ALL) {
        let points = points(records, case);
        let span = |f: fn(&(f64, f64, u32, usize, bool)) -> f64| {
            let low = points.iter().map(f).fold(f64::INFINITY, f64::min);
            let high = points.iter().map(f).fold(0.0, f64::max);
            if low.is_finite() {
                (low / 1.5)..(high * 1.5)
            } else {
                1.0..10.0
            }
        };
        let (time, error) = (span(|p| p.0), span(|p| p.1));
        let mut chart = ChartBuilder::on(panel)
            .caption(case.name(), ("sans-serif", 24))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(
                time.clone().log_scale().with_key_points(ticks(time)),
                error.clone().log_scale().with_key_points(ticks(error)),
            )?;
        chart
            .configure_mesh()
            .x_desc("wall time of the run (s, median of repeats)")
            .y_desc(error_axis(case))
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .light_line_style(WHITE)
            .label_style(("sans-serif", 14))
            .draw()?;
        let mut front: Vec<(f64, f64)> =
            points.iter().filter(|p| p.4).map(|p| (p.0, p.1)).collect();
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart.draw_series(LineSeries::new(front, BLACK.stroke_width(2)))?;
        for index in 0..VARIANTS.len() {
            let colour = Palette99::pick(index).to_rgba();
            chart.draw_series(
                points
                    .iter()
                    .filter(|p| p.3 == index)
                    .map(|p| Circle::new((p.0, p.1), p.2, colour.filled())),
            )?;
        }
        chart.draw_series(
            points
                .iter()
                .filter(|p| p.4)
                .map(|p| Circle::new((p.0, p.1), p.2 + 3, BLACK.stroke_width(2))),
        )?;
    }
    let text = ("sans-serif", 15);
    let mut y = 60;
    for (index, variant) in VARIANTS.iter().enumerate() {
        legend.draw(&Circle::new((16, y), 6, Palette99::pick(index).filled()))?;
        legend.draw(&Text::new(variant.name, (30, y - 8), text))?;
        y += 26;
    }
    y += 20;
    legend.draw(&Circle::new((16, y), 8, BLACK.stroke_width(2)))?;
    legend.draw(&Text::new("Pareto front", (30, y - 8), text))?;
    for line in ["larger marker:", "finer spacing l0"] {
        y += 30;
        legend.draw(&Text::new(line, (10, y - 8), text))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::studies::bench::grid::Point;
    use crate::studies::validation::Cost;

    #[test]
    fn a_chart_of_every_case_is_written_with_the_bundled_font() {
        let (scenario, _) = crate::scenario::load("hydrostatic", &[]).unwrap();
        let records: Vec<Record> = Case::ALL
            .iter()
            .flat_map(|&case| {
                let scenario = scenario.clone();
                (0..4).map(move |k| Record {
                    point: Point {
                        case,
                        spacing: 0.04 / (k + 1) as f64,
                        variant: VARIANTS[k % VARIANTS.len()],
                        repeat: 0,
                    },
                    scenario: scenario.clone(),
                    cost: Some(Cost {
                        fluid_particles: 100,
                        particles: 200,
                        steps: 10,
                        simulated_seconds: 0.1,
                        wall_seconds: 2f64.powi(k as i32),
                    }),
                    error: Some(0.1 / (k + 1) as f64),
                    detail: String::new(),
                    status: "ok".into(),
                    median_wall_seconds: Some(2f64.powi(k as i32)),
                    pareto: k != 2,
                })
            })
            .collect();
        let path = std::env::temp_dir().join(format!("accuracy-chart-{}.png", std::process::id()));
        draw(&records, &path).unwrap();
        let image = image::open(&path).unwrap().to_rgb8();
        std::fs::remove_file(&path).unwrap();
        assert_eq!(image.dimensions(), (WIDTH, HEIGHT));
        let dark = image
            .pixels()
            .filter(|p| p.0.iter().all(|&c| c < 80))
            .count();
        assert!(
            dark > 1000,
            "only {dark} dark pixels: no axes, text or front drawn"
        );
    }
}
