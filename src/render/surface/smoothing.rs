//! Pass 3: the fluid's depth smoothed on coarse targets: made coarse
//! (`shaders/surface_coarse.wgsl`), filtered (`separable.rs`), and its normals found
//! (`shaders/surface_normals.wgsl`), for the shading to take bilinearly.

use super::screen::{Screen, ScreenPass};
use super::separable::{Filter, Separable};
use super::targets::{SurfaceTargets, FLUID_DEPTH_FORMAT, SURFACE_FORMAT};
use crate::render::passes::{self, Cover};

pub struct Smoothing {
    coarse: ScreenPass,
    filter: Separable,
    normals: ScreenPass,
}

impl Smoothing {
    /// Over `cover`, the image mapped to `viewport` pixels of the coarse targets (`Screen`).
    pub fn new(
        device: &wgpu::Device,
        uniforms: &wgpu::Buffer,
        t: &SurfaceTargets,
        (cover, viewport): (Cover, [f32; 2]),
    ) -> Smoothing {
        let pass = |label, source, format, input, output| {
            let module = passes::shader(device, label, source);
            let screen = Screen {
                label,
                module: &module,
                entry: "fs_main",
                format,
                inputs: &[wgpu::BindingResource::TextureView(input)],
                output,
                viewport: Some(viewport),
            };
            ScreenPass::new(device, uniforms, screen, cover.clone())
        };
        Smoothing {
            coarse: pass(
                "coarse depth",
                include_str!("../../../shaders/surface_coarse.wgsl"),
                FLUID_DEPTH_FORMAT,
                &t.depth,
                &t.coarse_depth,
            ),
            filter: Separable::new(
                device,
                uniforms,
                Filter::NarrowRange,
                [&t.coarse_depth, &t.depth_across, &t.smoothed],
                (cover.clone(), Some(viewport)),
            ),
            normals: pass(
                "surface normals",
                include_str!("../../../shaders/surface_normals.wgsl"),
                SURFACE_FORMAT,
                &t.smoothed,
                &t.surface,
            ),
        }
    }

    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder) {
        self.coarse.encode(encoder, false);
        self.filter.encode(encoder);
        self.normals.encode(encoder, false);
    }
}
