//! Line charts: stacked panels over a shared time axis, each titled with what it shows,
//! light gridlines at round values with their numbers, in the bundled font
//! (`output::chart`).

use crate::output::chart::{save_chart, Area};
use plotters::prelude::*;
use std::path::Path;

/// An axis range with gridlines every `step`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scale {
    pub min: f64,
    pub max: f64,
    pub step: f64,
}

impl Scale {
    /// The smallest range of whole 1, 2 or 5 x 10^k steps (about four of them) that covers
    /// [lo, hi]; at least `min_span` wide.
    pub fn covering(lo: f64, hi: f64, min_span: f64) -> Scale {
        let span = (hi - lo).max(min_span);
        let rough = span / 4.0;
        let decade = 10f64.powf(rough.log10().floor());
        let step = [1.0, 2.0, 5.0, 10.0]
            .into_iter()
            .map(|m| m * decade)
            .find(|&s| s >= rough)
            .unwrap_or(10.0 * decade);
        let min = (lo / step).floor() * step;
        let max = ((lo + span) / step).ceil() * step;
        Scale { min, max, step }
    }

    /// From `min` up to `max`, `step` apart, as a time axis: [0, duration] with gridlines
    /// at round values, the last one at or below `max`.
    pub fn time(duration: f64) -> Scale {
        Scale {
            max: duration,
            ..Scale::covering(0.0, duration, 1e-3)
        }
    }

    fn lines(&self) -> impl Iterator<Item = f64> + '_ {
        let count = ((self.max - self.min) / self.step + 1e-9).floor() as i64;
        (0..=count).map(move |i| self.min + i as f64 * self.step)
    }

    fn clamp(&self, y: f64) -> f64 {
        y.clamp(self.min, self.max)
    }
}

/// One panel: points (time, value) on a scale; values outside it are drawn at its edge.
/// `title` says what the value is, with its unit.
pub struct Panel {
    pub title: &'static str,
    pub points: Vec<(f64, f64)>,
    pub scale: Scale,
}

const COLOURS: [RGBColor; 4] = [
    RGBColor(200, 60, 30),
    RGBColor(30, 90, 200),
    RGBColor(120, 40, 160),
    RGBColor(20, 140, 60),
];

const WIDTH: u32 = 900;
const PANEL_HEIGHT: u32 = 200;

/// Draw the panels top to bottom, each `PANEL_HEIGHT` pixels, the time axis's numbers (s)
/// under the last, and save a PNG.
pub fn draw(path: &Path, time: Scale, panels: &[Panel]) -> anyhow::Result<()> {
    let height = PANEL_HEIGHT * panels.len() as u32;
    save_chart(path, (WIDTH, height), |root| {
        let areas = root.split_evenly((panels.len(), 1));
        for (k, (area, panel)) in areas.iter().zip(panels).enumerate() {
            let last = k + 1 == panels.len();
            draw_panel(area, time, panel, COLOURS[k % COLOURS.len()], last)?;
        }
        Ok(())
    })
}

/// One panel on `area`: its title, the value's numbers at the gridlines, and with `last`
/// the time's.
fn draw_panel(
    area: &Area,
    time: Scale,
    panel: &Panel,
    colour: RGBColor,
    last: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    let s = panel.scale;
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .caption(panel.title, ("sans-serif", 15))
        .y_label_area_size(70)
        .x_label_area_size(if last { 40 } else { 0 })
        .build_cartesian_2d(time.min..time.max, s.min..s.max)?;
    let mut mesh = chart.configure_mesh();
    mesh.disable_mesh()
        .y_labels(s.lines().count())
        .x_labels(time.lines().count())
        .label_style(("sans-serif", 13));
    if last {
        mesh.x_desc("simulated time (s)");
    }
    mesh.draw()?;
    let grey = RGBColor(215, 215, 215);
    let across = s.lines().map(|y| vec![(time.min, y), (time.max, y)]);
    let down = time.lines().map(|t| vec![(t, s.min), (t, s.max)]);
    chart.draw_series(across.chain(down).map(|line| PathElement::new(line, grey)))?;
    let points = panel
        .points
        .iter()
        .filter(|(_, y)| y.is_finite())
        .map(|&(t, y)| (t, s.clamp(y)));
    chart.draw_series(LineSeries::new(points, colour.stroke_width(2)))?;
    let frame = [(time.min, s.min), (time.max, s.max)];
    chart.draw_series(std::iter::once(Rectangle::new(frame, BLACK)))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::Scale;

    #[test]
    fn scales_cover_the_data_in_round_steps() {
        let s = Scale::covering(0.0, 3.7, 1e-9);
        assert_eq!((s.min, s.max, s.step), (0.0, 4.0, 1.0));
        let s = Scale::covering(0.98, 1.013, 0.02);
        assert!(
            (s.step - 0.01).abs() < 1e-12 && s.min <= 0.98 && s.max >= 1.013,
            "{s:?}"
        );
        let s = Scale::covering(0.0, 0.0, 1.0);
        assert!(s.max >= 1.0 && s.step > 0.0, "{s:?}");
        let t = Scale::time(5.0);
        assert_eq!((t.max, t.lines().last()), (5.0, Some(4.0)));
    }
}
