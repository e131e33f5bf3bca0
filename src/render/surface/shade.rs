//! Pass 6: the water shaded over the solids into the image (`shaders/surface_shade.wgsl`).

use super::screen::{Screen, ScreenPass};
use super::targets::SurfaceTargets;
use crate::render::passes::{self, Cover};
use crate::render::targets::COLOUR_FORMAT;

/// Over the tiles with water only, the rest of the image is the scene, copied.
pub struct Shade(ScreenPass);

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
        let bilinear = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("surface bilinear"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        use wgpu::BindingResource::{Sampler, TextureView};
        let screen = Screen {
            label,
            module: &module,
            entry: "fs_main",
            format: COLOUR_FORMAT,
            inputs: &[
                TextureView(&t.scene),
                TextureView(&t.depth),
                TextureView(&t.surface),
                TextureView(&t.thickness),
                Sampler(&bilinear),
            ],
            output: &t.image_view,
            viewport: None,
        };
        Shade(ScreenPass::new(device, uniforms, screen, cover))
    }

    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, t: &SurfaceTargets) {
        let keep = self.0.covers_tiles();
        if keep {
            encoder.copy_texture_to_texture(
                t.scene.texture().as_image_copy(),
                t.image.as_image_copy(),
                t.image.size(),
            );
        }
        self.0.encode(encoder, keep);
    }
}
