//! The overlay: simulated time, the wheel's omega and shaft power, and the frame number in
//! the image's top-left corner (`shaders/overlay.wgsl`). The glyphs of the bundled DejaVu
//! Sans Mono are rasterised once into an atlas; the shader writes the numbers itself, the
//! wheel's straight from the simulation's frame statistics, so nothing is read back for them.

use super::passes::{self, Drawing};
use super::targets::COLOUR_FORMAT;
use crate::output::chart::FONT;
use crate::sim::FrameStats;
use ab_glyph::{Font, FontRef, PxScale, ScaleFont};
use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

/// The atlas's glyphs, in order: printable ASCII, then omega (written as `OMEGA`).
const FIRST: u32 = b' ' as u32;
const OMEGA: char = '\u{7f}';
const ATLAS_COLUMNS: u32 = 16;

/// Text cells per line.
const COLUMNS: usize = 20;

/// A cell that shows a digit of a value: `SLOT | value << 8 | decimals << 4 | place`,
/// `place` counted from the field's right end (`value_of` and `glyph_of` in the shader).
const SLOT: u32 = 0x1_0000;

/// The values the shader knows, by their index in `value_of`.
#[derive(Clone, Copy)]
enum Value {
    Time = 0,
    Frame = 1,
    Omega = 2,
    ShaftPower = 3,
}

/// `Overlay` in the shader.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Uniforms {
    image: [f32; 2],
    cell: [f32; 2],
    origin: [f32; 2],
    columns: u32,
    lines: u32,
    atlas_columns: u32,
    first_glyph: u32,
    time: f32,
    frame: u32,
    interval: f32,
    has_steps: u32,
    omega_word: u32,
    load_word: u32,
    /// Linear light, premultiplied.
    panel: [f32; 4],
    ink: [f32; 4],
}

/// The lines: a label, a value right-aligned in its field, a unit.
fn template(wheel: bool) -> Vec<u32> {
    let omega = OMEGA.to_string();
    let mut lines = vec![("t", Value::Time, 2, "s")];
    if wheel {
        lines.push((omega.as_str(), Value::Omega, 2, "rad/s"));
        lines.push(("P", Value::ShaftPower, 2, "W"));
    }
    lines.push(("frame", Value::Frame, 0, ""));
    let field = 8;
    lines
        .into_iter()
        .flat_map(|(label, value, decimals, unit)| {
            let text = |s: &str| s.chars().map(|c| c as u32).collect::<Vec<_>>();
            let mut cells = text(&format!("{label:<6}"));
            cells.extend(
                (0..field)
                    .rev()
                    .map(|place| SLOT | (value as u32) << 8 | decimals << 4 | place),
            );
            cells.extend(text(&format!(" {unit}")));
            cells.resize(COLUMNS, b' ' as u32);
            cells
        })
        .collect()
}

/// The glyphs at `px` pixels, one cell each, `ATLAS_COLUMNS` to a row (R8 coverage), and
/// the cell's size.
fn rasterise(px: f32) -> (Vec<u8>, [u32; 2]) {
    let font = FontRef::try_from_slice(FONT).expect("the bundled font parses");
    let scaled = font.as_scaled(PxScale::from(px));
    let cell = [
        scaled.h_advance(font.glyph_id('0')).ceil() as u32,
        (scaled.ascent() - scaled.descent()).ceil() as u32,
    ];
    let chars: Vec<char> = (FIRST as u8..=b'~').map(char::from).chain(['ω']).collect();
    let rows = (chars.len() as u32).div_ceil(ATLAS_COLUMNS);
    let width = ATLAS_COLUMNS * cell[0];
    let mut atlas = vec![0u8; (width * rows * cell[1]) as usize];
    for (i, c) in chars.into_iter().enumerate() {
        let origin = [
            i as u32 % ATLAS_COLUMNS * cell[0],
            i as u32 / ATLAS_COLUMNS * cell[1],
        ];
        let glyph = scaled.scaled_glyph(c);
        let Some(outline) = font.outline_glyph(glyph.clone()) else {
            continue;
        };
        let bounds = outline.px_bounds();
        outline.draw(|x, y, coverage| {
            let gx = bounds.min.x as i32 + x as i32;
            let gy = (bounds.min.y + scaled.ascent()) as i32 + y as i32;
            if (0..cell[0] as i32).contains(&gx) && (0..cell[1] as i32).contains(&gy) {
                let at = (origin[1] + gy as u32) * width + origin[0] + gx as u32;
                atlas[at as usize] = (coverage.clamp(0.0, 1.0) * 255.0).round() as u8;
            }
        });
    }
    (atlas, cell)
}

/// The overlay of one image size, drawn over the finished frame.
pub struct Overlay {
    pipeline: wgpu::RenderPipeline,
    bind_group: wgpu::BindGroup,
    uniforms: wgpu::Buffer,
    constants: Uniforms,
    cells: u32,
}

impl Overlay {
    /// The overlay for `width` x `height` images of a scene with or without a wheel, whose
    /// frames are `interval` s apart; the wheel's values are read from `stats`.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        size: [u32; 2],
        stats: &wgpu::Buffer,
        wheel: bool,
        interval: f64,
    ) -> Overlay {
        // About 36 lines to the image's height, and never under 14 pixels.
        let (glyphs, cell) = rasterise((size[1] as f32 / 36.0).max(14.0).round());
        let text = template(wheel);
        let lines = (text.len() / COLUMNS) as u32;
        let glyphs = atlas(device, queue, &glyphs, cell);
        let word = |offset: usize| (offset / 4) as u32;
        let margin = cell[1] as f32 * 0.6;
        let constants = Uniforms {
            image: size.map(|s| s as f32),
            cell: cell.map(|c| c as f32),
            origin: [margin.round(); 2],
            columns: COLUMNS as u32,
            lines,
            atlas_columns: ATLAS_COLUMNS,
            first_glyph: FIRST,
            time: 0.0,
            frame: 0,
            interval: interval as f32,
            has_steps: 0,
            omega_word: word(std::mem::offset_of!(FrameStats, wheel_omega)),
            load_word: word(std::mem::offset_of!(FrameStats, wheel_load_impulse)),
            panel: [0.8, 0.8, 0.8, 0.8],
            ink: [0.015, 0.016, 0.02, 1.0],
        };
        let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("overlay uniforms"),
            contents: bytemuck::bytes_of(&constants),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let text = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("overlay text"),
            contents: bytemuck::cast_slice(&text),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let pipeline = pipeline(device);
        let bind_group = passes::bind_group(
            device,
            &pipeline,
            0,
            &[
                uniforms.as_entire_binding(),
                text.as_entire_binding(),
                stats.as_entire_binding(),
                wgpu::BindingResource::TextureView(&glyphs),
            ],
        );
        Overlay {
            pipeline,
            bind_group,
            uniforms,
            constants,
            cells: lines * COLUMNS as u32,
        }
    }

    /// Before the frame `index` at simulated `time` is encoded.
    pub fn set_frame(&self, queue: &wgpu::Queue, index: u32, time: f64) {
        let frame = Uniforms {
            time: time as f32,
            frame: index,
            // The initial state (frame 0) had no steps, and so no torque.
            has_steps: u32::from(index > 0),
            ..self.constants
        };
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&frame));
    }

    /// Draw over `image` (the frame as finished, single-sampled).
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, image: &wgpu::TextureView) {
        let colour = passes::attachment(image, wgpu::LoadOp::Load);
        let mut pass = passes::begin(encoder, "overlay", colour, None);
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        // Instance 0 is the panel, then one per cell.
        pass.draw(0..6, 0..1 + self.cells);
    }
}

/// The glyphs as a texture (R8 coverage, `ATLAS_COLUMNS` cells of `cell` pixels a row).
fn atlas(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    glyphs: &[u8],
    cell: [u32; 2],
) -> wgpu::TextureView {
    device
        .create_texture_with_data(
            queue,
            &wgpu::TextureDescriptor {
                label: Some("overlay glyphs"),
                size: wgpu::Extent3d {
                    width: ATLAS_COLUMNS * cell[0],
                    height: glyphs.len() as u32 / (ATLAS_COLUMNS * cell[0]),
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::R8Unorm,
                usage: wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            },
            wgpu::util::TextureDataOrder::LayerMajor,
            glyphs,
        )
        .create_view(&Default::default())
}

fn pipeline(device: &wgpu::Device) -> wgpu::RenderPipeline {
    let module = device.create_shader_module(wgpu::include_wgsl!("../../shaders/overlay.wgsl"));
    passes::pipeline(
        device,
        Drawing {
            label: "overlay",
            module: &module,
            vertex: "vs_main",
            fragment: "fs_main",
            buffers: &[],
            topology: wgpu::PrimitiveTopology::TriangleList,
            target: wgpu::ColorTargetState {
                format: COLOUR_FORMAT,
                blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            },
            depth: None,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_line_fills_its_cells_and_the_fields_count_down_to_the_right() {
        for wheel in [false, true] {
            let text = template(wheel);
            assert_eq!(text.len(), COLUMNS * if wheel { 4 } else { 2 });
            let line = &text[..COLUMNS];
            let places: Vec<u32> = line
                .iter()
                .filter(|&&c| c & SLOT != 0)
                .map(|c| c & 0xf)
                .collect();
            assert_eq!(places, [7, 6, 5, 4, 3, 2, 1, 0]);
            assert_eq!(line[0], 't' as u32);
        }
        assert_eq!(template(true)[COLUMNS], OMEGA as u32);
    }

    #[test]
    fn the_atlas_holds_a_visible_glyph_in_every_cell_but_the_space() {
        let (atlas, cell) = rasterise(20.0);
        let width = (ATLAS_COLUMNS * cell[0]) as usize;
        let ink = |i: u32| {
            let (x0, y0) = (
                (i % ATLAS_COLUMNS * cell[0]) as usize,
                (i / ATLAS_COLUMNS * cell[1]) as usize,
            );
            (y0..y0 + cell[1] as usize)
                .flat_map(|y| (x0..x0 + cell[0] as usize).map(move |x| (x, y)))
                .map(|(x, y)| atlas[y * width + x] as u32)
                .sum::<u32>()
        };
        assert_eq!(ink(0), 0);
        for i in 1..=(OMEGA as u32 - FIRST) {
            assert!(ink(i) > 255, "glyph {i} is empty");
        }
    }
}
