//! Pass 6: the water shaded over the solids into the image (`shaders/surface_shade.wgsl`).

use super::targets::SurfaceTargets;
use crate::render::passes::{self, Cover};
use crate::render::targets::COLOUR_FORMAT;

pub struct Shade {
    pipeline: wgpu::RenderPipeline,
    uniforms: wgpu::BindGroup,
    inputs: wgpu::BindGroup,
    /// Over the tiles with water only, the rest of the image is the scene, copied.
    cover: Cover,
}

impl Shade {
    /// Shading over `cover`: the tiles with water for the final image, the screen for
    /// a stage (which is drawn where there is no water too).
    pub fn new(
        device: &wgpu::Device,
        uniforms: &wgpu::Buffer,
        t: &SurfaceTargets,
        cover: Cover,
    ) -> Shade {
        let label = "surface shading";
        let module = passes::shader(
            device,
            label,
            include_str!("../../../shaders/surface_shade.wgsl"),
        );
        let pipeline =
            passes::full_screen(device, label, &module, "fs_main", COLOUR_FORMAT, &cover);
        let bilinear = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("surface bilinear"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        use wgpu::BindingResource::{Sampler, TextureView};
        let inputs = passes::bind_group(
            device,
            &pipeline,
            1,
            &[
                TextureView(&t.scene),
                TextureView(&t.depth),
                TextureView(&t.smoothed),
                TextureView(&t.thickness),
                Sampler(&bilinear),
            ],
        );
        Shade {
            uniforms: passes::screen_group(device, &pipeline, uniforms, &cover),
            inputs,
            pipeline,
            cover,
        }
    }

    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, t: &SurfaceTargets) {
        let load = if matches!(self.cover, Cover::FluidTiles { .. }) {
            encoder.copy_texture_to_texture(
                t.scene.texture().as_image_copy(),
                t.image.as_image_copy(),
                t.image.size(),
            );
            wgpu::LoadOp::Load
        } else {
            wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT)
        };
        passes::run_full_screen(
            encoder,
            "surface shading",
            (&t.image_view, load),
            &self.pipeline,
            [&self.uniforms, &self.inputs],
            &self.cover,
        );
    }
}
