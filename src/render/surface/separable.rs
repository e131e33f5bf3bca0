//! Passes 3 and 5: a separable filter run horizontally into one texture and vertically into
//! the next: the narrow-range filter of the fluid depth (`shaders/surface_smoothing.wgsl`)
//! and the thickness's blur (`shaders/surface_blur.wgsl`).

use super::screen::{Screen, ScreenPass};
use super::targets::{FLUID_DEPTH_FORMAT, THICKNESS_FORMAT};
use crate::render::passes::{self, Cover};

#[derive(Debug, Clone, Copy)]
pub enum Filter {
    NarrowRange,
    Thickness,
}

impl Filter {
    fn label(self) -> &'static str {
        match self {
            Filter::NarrowRange => "depth smoothing",
            Filter::Thickness => "thickness blur",
        }
    }

    fn source(self) -> &'static str {
        match self {
            Filter::NarrowRange => include_str!("../../../shaders/surface_smoothing.wgsl"),
            Filter::Thickness => include_str!("../../../shaders/surface_blur.wgsl"),
        }
    }

    fn format(self) -> wgpu::TextureFormat {
        match self {
            Filter::NarrowRange => FLUID_DEPTH_FORMAT,
            Filter::Thickness => THICKNESS_FORMAT,
        }
    }
}

/// The horizontal pass, then the vertical.
pub struct Separable([ScreenPass; 2]);

impl Separable {
    /// `textures`: the input, the horizontal pass's result, the output, the image mapped to
    /// `viewport` of them (`Screen`); the filter is drawn over `cover` and leaves zero
    /// elsewhere.
    pub fn new(
        device: &wgpu::Device,
        uniforms: &wgpu::Buffer,
        filter: Filter,
        textures: [&wgpu::TextureView; 3],
        (cover, viewport): (Cover, Option<[f32; 2]>),
    ) -> Separable {
        let label = filter.label();
        let module = passes::shader(device, label, filter.source());
        let direction = |entry, input, output| {
            let screen = Screen {
                label,
                module: &module,
                entry,
                format: filter.format(),
                inputs: &[wgpu::BindingResource::TextureView(input)],
                output,
                viewport,
            };
            ScreenPass::new(device, uniforms, screen, cover.clone())
        };
        Separable([
            direction("fs_horizontal", textures[0], textures[1]),
            direction("fs_vertical", textures[1], textures[2]),
        ])
    }

    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder) {
        for pass in &self.0 {
            pass.encode(encoder, false);
        }
    }
}
