//! Passes 3 and 5: a separable filter run horizontally into one texture and vertically into
//! the next: the narrow-range filter of the fluid depth (`shaders/surface_smoothing.wgsl`)
//! and the thickness's blur (`shaders/surface_blur.wgsl`).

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

/// One direction: its pipeline, groups and target.
struct Direction {
    pipeline: wgpu::RenderPipeline,
    uniforms: wgpu::BindGroup,
    input: wgpu::BindGroup,
    output: wgpu::TextureView,
}

pub struct Separable {
    label: &'static str,
    directions: [Direction; 2],
    cover: Cover,
}

impl Separable {
    /// `textures`: the input, the horizontal pass's result, the output; the filter is
    /// drawn over `cover` and leaves zero elsewhere.
    pub fn new(
        device: &wgpu::Device,
        uniforms: &wgpu::Buffer,
        filter: Filter,
        textures: [&wgpu::TextureView; 3],
        cover: Cover,
    ) -> Separable {
        let label = filter.label();
        let module = passes::shader(device, label, filter.source());
        let direction = |entry, input: &wgpu::TextureView, output: &wgpu::TextureView| {
            let pipeline =
                passes::full_screen(device, label, &module, entry, filter.format(), &cover);
            Direction {
                uniforms: passes::screen_group(device, &pipeline, uniforms, &cover),
                input: passes::bind_group(
                    device,
                    &pipeline,
                    1,
                    &[wgpu::BindingResource::TextureView(input)],
                ),
                output: output.clone(),
                pipeline,
            }
        };
        Separable {
            label,
            directions: [
                direction("fs_horizontal", textures[0], textures[1]),
                direction("fs_vertical", textures[1], textures[2]),
            ],
            cover,
        }
    }

    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder) {
        for d in &self.directions {
            passes::run_full_screen(
                encoder,
                self.label,
                (&d.output, wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT)),
                &d.pipeline,
                [&d.uniforms, &d.input],
                &self.cover,
            );
        }
    }
}
