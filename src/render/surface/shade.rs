//! Pass 6: the water shaded over the solids into the image (`shaders/surface_shade.wgsl`).

use super::targets::SurfaceTargets;
use crate::render::passes;
use crate::render::targets::COLOUR_FORMAT;

pub struct Shade {
    pipeline: wgpu::RenderPipeline,
    uniforms: wgpu::BindGroup,
    inputs: wgpu::BindGroup,
}

impl Shade {
    pub fn new(device: &wgpu::Device, uniforms: &wgpu::Buffer, t: &SurfaceTargets) -> Shade {
        let label = "surface shading";
        let module = passes::shader(
            device,
            label,
            include_str!("../../../shaders/surface_shade.wgsl"),
        );
        let pipeline = passes::full_screen(device, label, &module, "fs_main", COLOUR_FORMAT);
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
            uniforms: passes::uniforms_group(device, &pipeline, uniforms),
            inputs,
            pipeline,
        }
    }

    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, t: &SurfaceTargets) {
        passes::run_full_screen(
            encoder,
            "surface shading",
            &t.image_view,
            &self.pipeline,
            [&self.uniforms, &self.inputs],
        );
    }
}
