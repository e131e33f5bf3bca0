//! Passes 2 and 4: the fluid's spheres as eye-frame depth, nearest first and hidden behind
//! the solids (`shaders/surface_depth.wgsl`), and as added thickness up to the solids at a
//! quarter of the resolution (`shaders/surface_thickness.wgsl`), drawn first, while the
//! scene's depth holds the solids only.

use super::targets::{SurfaceTargets, FLUID_DEPTH_FORMAT, THICKNESS_FORMAT};
use crate::render::passes::{self, Drawing};
use crate::render::sprites::{draw_quads, per_particle};
use crate::render::ParticleBuffers;

pub struct Fluid {
    depth: wgpu::RenderPipeline,
    depth_uniforms: wgpu::BindGroup,
    thickness: wgpu::RenderPipeline,
    thickness_uniforms: wgpu::BindGroup,
    /// The scene's depth, which the thickness reads.
    solids: wgpu::BindGroup,
}

/// An impostor pipeline of the fluid's spheres.
fn impostors(
    device: &wgpu::Device,
    label: &str,
    source: &str,
    target: wgpu::ColorTargetState,
    depth: Option<wgpu::DepthStencilState>,
) -> wgpu::RenderPipeline {
    let module = passes::shader(device, label, source);
    let position = wgpu::vertex_attr_array![0 => Float32x4];
    let velocity = wgpu::vertex_attr_array![1 => Float32x4];
    passes::pipeline(
        device,
        Drawing {
            label,
            module: &module,
            vertex: "vs_impostor",
            fragment: "fs_main",
            buffers: &[Some(per_particle(&position)), Some(per_particle(&velocity))],
            topology: wgpu::PrimitiveTopology::TriangleStrip,
            target,
            depth,
        },
    )
}

impl Fluid {
    pub fn new(device: &wgpu::Device, uniforms: &wgpu::Buffer, t: &SurfaceTargets) -> Fluid {
        let depth = impostors(
            device,
            "fluid depth",
            include_str!("../../../shaders/surface_depth.wgsl"),
            FLUID_DEPTH_FORMAT.into(),
            Some(passes::depth_test(wgpu::CompareFunction::Less)),
        );
        let add = wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::One,
            dst_factor: wgpu::BlendFactor::One,
            operation: wgpu::BlendOperation::Add,
        };
        let thickness = impostors(
            device,
            "fluid thickness",
            include_str!("../../../shaders/surface_thickness.wgsl"),
            wgpu::ColorTargetState {
                format: THICKNESS_FORMAT,
                blend: Some(wgpu::BlendState {
                    color: add,
                    alpha: add,
                }),
                write_mask: wgpu::ColorWrites::ALL,
            },
            None,
        );
        let scene_depth = wgpu::BindingResource::TextureView(&t.scene_depth);
        Fluid {
            depth_uniforms: passes::uniforms_group(device, &depth, uniforms),
            depth,
            thickness_uniforms: passes::uniforms_group(device, &thickness, uniforms),
            solids: passes::bind_group(device, &thickness, 1, &[scene_depth]),
            thickness,
        }
    }

    /// Into the fluid depth, tested against (and written into) the scene's depth.
    pub fn encode_depth(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &SurfaceTargets,
        fluid: ParticleBuffers,
    ) {
        let depth = wgpu::RenderPassDepthStencilAttachment {
            view: &targets.scene_depth,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Load,
                store: wgpu::StoreOp::Discard,
            }),
            stencil_ops: None,
        };
        let colour = passes::cleared(&targets.depth, wgpu::Color::TRANSPARENT);
        let mut pass = passes::begin(encoder, "fluid depth", colour, Some(depth));
        pass.set_pipeline(&self.depth);
        pass.set_bind_group(0, &self.depth_uniforms, &[]);
        draw_quads(&mut pass, fluid);
    }

    pub fn encode_thickness(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &SurfaceTargets,
        fluid: ParticleBuffers,
    ) {
        let colour = passes::cleared(&targets.thickness, wgpu::Color::TRANSPARENT);
        let mut pass = passes::begin(encoder, "fluid thickness", colour, None);
        pass.set_pipeline(&self.thickness);
        pass.set_bind_group(0, &self.thickness_uniforms, &[]);
        pass.set_bind_group(1, &self.solids, &[]);
        draw_quads(&mut pass, fluid);
    }
}
