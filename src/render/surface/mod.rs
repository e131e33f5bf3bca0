//! The surface style: a screen-space fluid surface over the solids (`docs/RENDERING.md`).
//! Six passes, each with its shaders `shaders/surface_*.wgsl` (after `surface_common.wgsl`):
//! the solids, the fluid's thickness up to them and its blur, the fluid's depth, its
//! smoothing (on coarser targets, with the surface's normals), and the shading into the
//! image; the smoothing and the shading draw only over the tiles of the image that hold
//! water, found from its depth.

mod fluid;
mod fluid_tiles;
mod scene;
mod screen;
mod separable;
mod shade;
mod smoothing;
mod targets;
mod wheel;

use super::passes::Cover;
use super::{camera, linear, ParticleBuffers, View};
use crate::scenario::Stage;
use bytemuck::{Pod, Zeroable};
use glam::Vec3;
use wgpu::util::DeviceExt;

pub use targets::SurfaceTargets;
use targets::THICKNESS_SCALE;
pub use wheel::WheelLook;

/// `SurfaceFrame` in `surface_common.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Uniforms {
    view_proj: [[f32; 4]; 4],
    world_to_eye: [[f32; 4]; 4],
    eye: [f32; 3],
    radius: f32,
    light: [f32; 3],
    focal: f32,
    up: [f32; 3],
    smoothing_radius: f32,
    absorption: [f32; 3],
    depth_range: f32,
    water: [f32; 3],
    refraction: f32,
    background: [f32; 3],
    white_water_speed: f32,
    size: [f32; 2],
    tan_half: [f32; 2],
    floor_min: [f32; 2],
    floor_max: [f32; 2],
    stage: u32,
    thickness_radius: f32,
    tile: f32,
    depth_near: f32,
    depth_far: f32,
    coarse: f32,
    solid_depth: [f32; 2],
}

/// The surface style's passes, in the order a frame draws them (`FluidSurface::encode_until`
/// stops after one, for the drawing's profile in `bench speed`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum SurfacePass {
    Scene,
    Thickness,
    Blur,
    Depth,
    Tiles,
    Smoothing,
    Shading,
}

impl SurfacePass {
    pub const ALL: [SurfacePass; 7] = [
        SurfacePass::Scene,
        SurfacePass::Thickness,
        SurfacePass::Blur,
        SurfacePass::Depth,
        SurfacePass::Tiles,
        SurfacePass::Smoothing,
        SurfacePass::Shading,
    ];
}

/// The smoothing's kernel spans at least this many of its pixels at the tank's distance:
/// it runs on the coarsest pixels of 1, 2, 4 or 8 image pixels a side that keep it so
/// (`smoothing_scale`), with a tap on each (`surface_smoothing.wgsl`).
const SMOOTHING_PIXELS: f32 = 6.0;

/// Image pixels a side of the smoothing's pixels for `view`.
fn smoothing_scale(view: &View) -> u32 {
    let radius = view.surface.smoothing_radius * focal(view) / tank_distance(view);
    [8, 4, 2]
        .into_iter()
        .find(|&scale| radius / scale as f32 >= SMOOTHING_PIXELS)
        .unwrap_or(1)
}

/// Pixels per unit of tan(angle) (`SurfaceFrame::focal`).
fn focal(view: &View) -> f32 {
    view.height as f32 * 0.5 / (view.fov_y * 0.5).tan()
}

/// From the eye to the tank's centre (m).
fn tank_distance(view: &View) -> f32 {
    view.eye.distance((view.tank_min + view.tank_max) * 0.5)
}

/// `SurfaceFrame::solid_depth`: (a, b) of the projection's depth, ndc = -(a z + b) / z for
/// an eye-frame z, so that z = -b / (ndc + a).
fn solid_depth(view: &View) -> [f32; 2] {
    let projection = view.view_proj * view.world_to_eye.inverse();
    [projection.z_axis.z, projection.w_axis.z]
}

/// Floor tiles along the tank's shorter horizontal side.
const TILES_ACROSS: f32 = 4.0;

fn stage_code(stage: Stage) -> u32 {
    match stage {
        Stage::Final => 0,
        Stage::Depth => 1,
        Stage::SmoothedDepth => 2,
        Stage::Thickness => 3,
        Stage::Normals => 4,
    }
}

impl Uniforms {
    /// For `view`, smoothed on pixels of `coarse` image pixels a side.
    fn new(view: &View, coarse: u32) -> Uniforms {
        let tan_y = (view.fov_y * 0.5).tan();
        let aspect = view.width as f32 / view.height as f32;
        let focal = focal(view);
        let tank = camera::Bounds {
            min: view.tank_min,
            max: view.tank_max,
        };
        let depths = (0..8).map(|i| -view.world_to_eye.transform_point3(tank.corner(i)).z);
        let (near, far) = depths.fold((f32::MAX, f32::MIN), |(n, f), z| (n.min(z), f.max(z)));
        let distance = tank_distance(view);
        let look = &view.surface;
        let size = view.tank_max - view.tank_min;
        Uniforms {
            view_proj: view.view_proj.to_cols_array_2d(),
            world_to_eye: view.world_to_eye.to_cols_array_2d(),
            eye: view.eye.to_array(),
            radius: look.particle_radius,
            light: camera::key_light(view.view_proj, view.eye).to_array(),
            focal,
            up: view.world_to_eye.transform_vector3(Vec3::Y).to_array(),
            smoothing_radius: look.smoothing_radius,
            absorption: look.absorption,
            depth_range: look.depth_range,
            water: linear(view.water_colour),
            refraction: look.refraction,
            background: linear(view.background),
            white_water_speed: look.white_water_speed,
            size: [view.width as f32, view.height as f32],
            tan_half: [tan_y * aspect, tan_y],
            floor_min: [view.tank_min.x, view.tank_min.z],
            floor_max: [view.tank_max.x, view.tank_max.z],
            stage: stage_code(look.stage),
            // Half the smoothing, at a quarter of the resolution.
            thickness_radius: 0.5 * look.smoothing_radius * focal
                / distance
                / THICKNESS_SCALE as f32,
            tile: size.x.min(size.z) / TILES_ACROSS,
            depth_near: near,
            depth_far: far,
            coarse: coarse as f32,
            solid_depth: solid_depth(view),
        }
    }
}

/// Draws frames in the surface style into `SurfaceTargets::image`.
pub struct FluidSurface {
    uniforms: wgpu::Buffer,
    targets: SurfaceTargets,
    scene: scene::Scene,
    fluid: fluid::Fluid,
    /// The tiles with water, to which the smoothing and the shading keep.
    fluid_tiles: Option<fluid_tiles::FluidTiles>,
    smoothing: smoothing::Smoothing,
    blur: separable::Separable,
    shade: shade::Shade,
    /// `smoothing_scale` of the first view, which the targets are made for.
    coarse: u32,
}

impl FluidSurface {
    pub fn new(device: &wgpu::Device, view: &View) -> FluidSurface {
        let coarse = smoothing_scale(view);
        let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("surface uniforms"),
            contents: bytemuck::bytes_of(&Uniforms::new(view, coarse)),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let targets = SurfaceTargets::new(device, view.width, view.height, coarse);
        let t = &targets;
        let fluid_tiles = view.surface.near_water_only.then(|| {
            fluid_tiles::FluidTiles::new(device, &uniforms, &t.depth, [view.width, view.height])
        });
        let smoothed = fluid_tiles.as_ref().map_or(Cover::Screen, |f| f.cover());
        let image_pixels = [view.width as f32, view.height as f32];
        // A stage shows the screen, water or not.
        let shaded = match view.surface.stage {
            Stage::Final => smoothed.clone(),
            _ => Cover::Screen,
        };
        FluidSurface {
            scene: scene::Scene::new(device, view, &uniforms),
            fluid: fluid::Fluid::new(device, &uniforms, t),
            smoothing: smoothing::Smoothing::new(
                device,
                &uniforms,
                t,
                (smoothed, image_pixels.map(|p| p / coarse as f32)),
            ),
            blur: separable::Separable::new(
                device,
                &uniforms,
                separable::Filter::Thickness,
                [&t.thickness, &t.thickness_across, &t.thickness],
                (Cover::Screen, None),
            ),
            shade: shade::Shade::new(device, &uniforms, t, shaded),
            fluid_tiles,
            targets,
            uniforms,
            coarse,
        }
    }

    /// Draw the wheel solid, as `look` says, in place of its particles.
    pub fn add_wheel(&mut self, device: &wgpu::Device, look: WheelLook) {
        self.scene.wheel = Some(wheel::SolidWheel::new(device, &self.uniforms, look));
    }

    /// Look from `view`'s camera from the next submission on.
    pub fn set_view(&self, queue: &wgpu::Queue, view: &View) {
        let uniforms = Uniforms::new(view, self.coarse);
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        self.scene.set_view(queue, view);
    }

    /// Record the six passes of one frame: the fluid and the wheel from `dynamic`, the
    /// walls drawn only where they are shown.
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        dynamic: ParticleBuffers,
        walls: Option<ParticleBuffers>,
    ) {
        self.encode_until(encoder, dynamic, walls, SurfacePass::Shading);
    }

    /// The passes of a frame up to `last` (the tiles count as one: they find where the
    /// smoothing and the shading draw).
    pub fn encode_until(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        dynamic: ParticleBuffers,
        walls: Option<ParticleBuffers>,
        last: SurfacePass,
    ) {
        let t = &self.targets;
        for pass in SurfacePass::ALL
            .into_iter()
            .take_while(|&pass| pass <= last)
        {
            match pass {
                SurfacePass::Scene => self.scene.encode(encoder, t, dynamic, walls),
                SurfacePass::Depth => self.fluid.encode_depth(encoder, t, dynamic),
                SurfacePass::Tiles => {
                    if let Some(tiles) = &self.fluid_tiles {
                        tiles.encode(encoder, dynamic);
                    }
                }
                SurfacePass::Smoothing => self.smoothing.encode(encoder),
                SurfacePass::Thickness => self.fluid.encode_thickness(encoder, t, dynamic),
                SurfacePass::Blur => self.blur.encode(encoder),
                SurfacePass::Shading => self.shade.encode(encoder, t),
            }
        }
    }

    pub fn image(&self) -> &wgpu::Texture {
        &self.targets.image
    }
}
