//! The surface style's textures, all single-sampled.

use crate::render::targets::{COLOUR_FORMAT, DEPTH_FORMAT};

/// Eye-frame depth (m); 0 where there is no fluid.
pub const FLUID_DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;
/// The smoothed surface: its unit normal (eye frame) and its depth (m; 0: no fluid).
pub const SURFACE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
/// Thickness (m) and its white-water part, additive.
pub const THICKNESS_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// The thickness is drawn at 1 / this of the image's width and height (it is blurred).
pub const THICKNESS_SCALE: u32 = 4;

pub struct SurfaceTargets {
    /// The solids over the background (copied into the image where there is no water),
    /// and their depth (which the thickness reads, and the fluid's depth is then drawn into).
    pub scene: wgpu::TextureView,
    pub scene_depth: wgpu::TextureView,
    /// The fluid's depth.
    pub depth: wgpu::TextureView,
    /// At 1 / the smoothing's scale of the resolution: the fluid's depth, after the
    /// horizontal filter, smoothed, and the smoothed surface's normals and depth.
    pub coarse_depth: wgpu::TextureView,
    pub depth_across: wgpu::TextureView,
    pub smoothed: wgpu::TextureView,
    pub surface: wgpu::TextureView,
    /// At 1 / THICKNESS_SCALE of the resolution: the thickness (blurred in place) and its
    /// horizontal blur.
    pub thickness: wgpu::TextureView,
    pub thickness_across: wgpu::TextureView,
    /// The finished frame, to read back.
    pub image: wgpu::Texture,
    pub image_view: wgpu::TextureView,
}

impl SurfaceTargets {
    /// Targets for an image of `width` x `height`, smoothed on pixels of `scale` x `scale`.
    pub fn new(device: &wgpu::Device, width: u32, height: u32, scale: u32) -> SurfaceTargets {
        let texture = |label, (width, height), format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width,
                    height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let full = (width, height);
        let smoothing = (width.div_ceil(scale), height.div_ceil(scale));
        let coarse = (
            width.div_ceil(THICKNESS_SCALE),
            height.div_ceil(THICKNESS_SCALE),
        );
        let drawn = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let read = drawn | wgpu::TextureUsages::TEXTURE_BINDING;
        let view = |t: wgpu::Texture| t.create_view(&Default::default());
        let image = texture(
            "surface image",
            full,
            COLOUR_FORMAT,
            drawn | wgpu::TextureUsages::COPY_SRC | wgpu::TextureUsages::COPY_DST,
        );
        SurfaceTargets {
            scene: view(texture(
                "surface scene",
                full,
                COLOUR_FORMAT,
                read | wgpu::TextureUsages::COPY_SRC,
            )),
            scene_depth: view(texture("surface scene depth", full, DEPTH_FORMAT, read)),
            depth: view(texture("fluid depth", full, FLUID_DEPTH_FORMAT, read)),
            coarse_depth: view(texture(
                "fluid depth coarse",
                smoothing,
                FLUID_DEPTH_FORMAT,
                read,
            )),
            depth_across: view(texture(
                "fluid depth across",
                smoothing,
                FLUID_DEPTH_FORMAT,
                read,
            )),
            smoothed: view(texture(
                "fluid depth smoothed",
                smoothing,
                FLUID_DEPTH_FORMAT,
                read,
            )),
            surface: view(texture("fluid surface", smoothing, SURFACE_FORMAT, read)),
            thickness: view(texture("thickness", coarse, THICKNESS_FORMAT, read)),
            thickness_across: view(texture("thickness across", coarse, THICKNESS_FORMAT, read)),
            image_view: image.create_view(&Default::default()),
            image,
        }
    }
}
