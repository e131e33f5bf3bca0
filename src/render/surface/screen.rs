//! One screen pass of the surface style: a fragment shader over `Cover` into one target,
//! with the frame's uniforms as group 0 and its inputs as group 1. The smoothing's passes
//! (`separable.rs`, `coarse.rs`), the normals and the shading are each one of these.

use crate::render::passes::{self, Cover};

pub struct ScreenPass {
    label: &'static str,
    pipeline: wgpu::RenderPipeline,
    uniforms: wgpu::BindGroup,
    inputs: wgpu::BindGroup,
    output: wgpu::TextureView,
    cover: Cover,
    /// The viewport (pixels of the output) that the image maps to.
    viewport: [f32; 2],
}

/// What a `ScreenPass` draws: `entry` of `module` into `output` of `format` from `inputs`.
pub struct Screen<'a> {
    pub label: &'static str,
    pub module: &'a wgpu::ShaderModule,
    pub entry: &'a str,
    pub format: wgpu::TextureFormat,
    pub inputs: &'a [wgpu::BindingResource<'a>],
    pub output: &'a wgpu::TextureView,
    /// Where the image maps to in the output: all of it (`None`), or in the coarse passes
    /// the image's size over the smoothing's scale, so that their pixels are whole blocks of
    /// the image's even where its size is not a multiple of the scale.
    pub viewport: Option<[f32; 2]>,
}

impl ScreenPass {
    pub fn new(
        device: &wgpu::Device,
        uniforms: &wgpu::Buffer,
        s: Screen,
        cover: Cover,
    ) -> ScreenPass {
        let pipeline = passes::full_screen(device, s.label, s.module, s.entry, s.format, &cover);
        let size = s.output.texture().size();
        let viewport = s
            .viewport
            .unwrap_or([size.width as f32, size.height as f32]);
        ScreenPass {
            label: s.label,
            uniforms: passes::screen_group(device, &pipeline, uniforms, &cover),
            inputs: passes::bind_group(device, &pipeline, 1, s.inputs),
            output: s.output.clone(),
            pipeline,
            cover,
            viewport,
        }
    }

    pub fn covers_tiles(&self) -> bool {
        matches!(self.cover, Cover::FluidTiles { .. })
    }

    /// Draw, the output first cleared or, with `load`, kept outside the cover.
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, load: bool) {
        let load = if load {
            wgpu::LoadOp::Load
        } else {
            wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT)
        };
        let mut pass = passes::begin(
            encoder,
            self.label,
            passes::attachment(&self.output, load),
            None,
        );
        pass.set_pipeline(&self.pipeline);
        pass.set_viewport(0.0, 0.0, self.viewport[0], self.viewport[1], 0.0, 1.0);
        pass.set_bind_group(0, &self.uniforms, &[]);
        pass.set_bind_group(1, &self.inputs, &[]);
        self.cover.draw(&mut pass);
    }
}
