//! `sweep.png`: the summaries against the first axis (run index where its values are not
//! numbers), one line for each combination of the other axes' values; three panels: mean
//! omega, shaft power and efficiency.

use super::table::SweepRow;
use crate::output::chart::{save_chart, Area};
use plotters::prelude::*;
use std::path::Path;

/// One line of a panel: its label and its (x, row) points.
type Line<'a> = (String, Vec<(f64, &'a SweepRow)>);

/// A panel's title and value.
type Panel = (&'static str, fn(&SweepRow) -> Option<f64>);

const PANELS: [Panel; 3] = [
    ("mean omega (rad/s)", |r| r.summary.means.map(|m| m.omega)),
    ("shaft power (W)", |r| {
        r.summary.means.map(|m| m.shaft_power)
    }),
    ("efficiency (%)", |r| {
        r.summary.means.map(|m| 100.0 * m.efficiency)
    }),
];

/// The rows as lines: x from the first axis, a line per combination of the others.
fn lines<'a>(axes: &[String], rows: &'a [SweepRow]) -> (String, Vec<Line<'a>>) {
    let first = axes.first().map(String::as_str);
    let x = |r: &SweepRow| first.and_then(|k| r.value(k)).and_then(|v| v.parse().ok());
    let numeric = first.is_some() && rows.iter().all(|r| x(r).is_some());
    let name = match first {
        Some(key) if numeric => key.to_string(),
        _ => "run".to_string(),
    };
    let mut lines: Vec<Line> = Vec::new();
    for row in rows {
        let label = row.spec.varied[numeric as usize..]
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
            .join(" ");
        let point = if numeric {
            x(row).unwrap_or(0.0)
        } else {
            row.spec.index as f64
        };
        match lines.iter_mut().find(|l| l.0 == label) {
            Some(line) => line.1.push((point, row)),
            None => lines.push((label, vec![(point, row)])),
        }
    }
    for line in &mut lines {
        line.1.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    (name, lines)
}

/// Draw the chart at `path`.
pub fn draw(path: &Path, axes: &[String], rows: &[SweepRow]) -> anyhow::Result<()> {
    let (name, lines) = lines(axes, rows);
    save_chart(path, (1500, 500), |root| draw_panels(root, &name, &lines))
}

fn draw_panels(
    root: &Area,
    x_name: &str,
    lines: &[Line],
) -> Result<(), Box<dyn std::error::Error>> {
    let xs = || lines.iter().flat_map(|l| l.1.iter().map(|p| p.0));
    let (left, right) = (xs().fold(f64::MAX, f64::min), xs().fold(f64::MIN, f64::max));
    let pad = 0.05 * (right - left).max(1e-3);
    for (area, (title, value)) in root.split_evenly((1, 3)).iter().zip(PANELS) {
        let ys = || {
            lines
                .iter()
                .flat_map(|l| l.1.iter().filter_map(|p| value(p.1)))
        };
        let low = ys().fold(0.0, f64::min);
        let high = ys().fold(0.0, f64::max);
        let margin = 0.08 * (high - low).max(1e-6);
        let mut chart = ChartBuilder::on(area)
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(60)
            .build_cartesian_2d((left - pad)..(right + pad), (low - margin)..(high + margin))?;
        chart
            .configure_mesh()
            .x_desc(x_name)
            .label_style(("sans-serif", 13))
            .draw()?;
        for (k, (label, points)) in lines.iter().enumerate() {
            let colour = Palette99::pick(k).to_rgba();
            let line: Vec<(f64, f64)> = points
                .iter()
                .filter_map(|(x, row)| Some((*x, value(row)?)))
                .collect();
            chart.draw_series(line.iter().map(|p| Circle::new(*p, 4, colour.filled())))?;
            chart
                .draw_series(LineSeries::new(line, colour.stroke_width(2)))?
                .label(label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
        }
        if lines.len() > 1 {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 13))
                .draw()?;
        }
    }
    Ok(())
}
