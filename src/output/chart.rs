//! Charts with text: a white canvas and the bundled DejaVu Sans Mono (`font/`) as plotters'
//! "sans-serif", no system fonts; the sweep chart and the studies' charts draw on it.

use anyhow::anyhow;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};
use std::path::Path;

/// DejaVu Sans Mono (`font/LICENSE`): the charts' text and the frames' overlay.
pub const FONT: &[u8] = include_bytes!("font/DejaVuSansMono.ttf");

/// A chart's canvas.
pub type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

/// Let `panels` draw on a white canvas of `size` pixels, with the bundled font as plotters'
/// "sans-serif", and save it as a PNG at `path`.
pub fn save_chart(
    path: &Path,
    size: (u32, u32),
    panels: impl FnOnce(&Area) -> Result<(), Box<dyn std::error::Error>>,
) -> anyhow::Result<()> {
    register_font("sans-serif", FontStyle::Normal, FONT)
        .map_err(|_| anyhow!("the bundled chart font does not parse"))?;
    let mut pixels = vec![0u8; (size.0 * size.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, size).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| anyhow!("drawing the chart: {e}"))?;
        panels(&root).map_err(|e| anyhow!("drawing the chart: {e}"))?;
        root.present()
            .map_err(|e| anyhow!("drawing the chart: {e}"))?;
    }
    image::RgbImage::from_raw(size.0, size.1, pixels)
        .expect("the buffer has width x height RGB pixels")
        .save(path)
        .map_err(|e| anyhow!("writing {}: {e}", path.display()))
}
