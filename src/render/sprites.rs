//! The particles: instanced sphere impostors (`shaders/sprite.wgsl`).

use super::targets::COLOUR_FORMAT;
use super::{camera, passes, ParticleBuffers, View};
use crate::scenario::ColourBy;
use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

/// The lightest water, for particles at `speed_scale` or faster (sRGB).
const FOAM: [f32; 3] = [0.92, 0.95, 0.98];

/// One `vec4<f32>` per particle.
pub const STRIDE: wgpu::BufferAddress = 16;

/// `Frame` in the shader.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Uniforms {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 3],
    radius: f32,
    light: [f32; 3],
    speed_scale: f32,
    /// sRGB, alpha unused.
    water: [f32; 4],
    foam: [f32; 4],
    wheel: [f32; 4],
    wall: [f32; 4],
    colour_by_speed: u32,
    show_walls: u32,
    drawn_kinds: u32,
    padding: u32,
}

/// Bits of `drawn_kinds`: every kind, or the solids only.
pub const ALL_KINDS: u32 = 0b111;
pub const SOLIDS: u32 = 0b110;

impl Uniforms {
    fn new(view: &View, drawn_kinds: u32) -> Uniforms {
        let rgba = |[r, g, b]: [f32; 3]| [r, g, b, 1.0];
        Uniforms {
            view_proj: view.view_proj.to_cols_array_2d(),
            eye: view.eye.to_array(),
            radius: view.particle_radius,
            light: camera::key_light(view.view_proj, view.eye).to_array(),
            speed_scale: view.speed_scale,
            water: rgba(view.water_colour),
            foam: rgba(FOAM),
            wheel: rgba(view.wheel_colour),
            wall: rgba(view.wall_colour),
            colour_by_speed: u32::from(view.colour_by == ColourBy::Speed),
            show_walls: u32::from(view.show_walls),
            drawn_kinds,
            padding: 0,
        }
    }
}

/// A buffer read once per instance: one particle per quad.
pub fn per_particle(attributes: &[wgpu::VertexAttribute]) -> wgpu::VertexBufferLayout<'_> {
    wgpu::VertexBufferLayout {
        array_stride: STRIDE,
        step_mode: wgpu::VertexStepMode::Instance,
        attributes,
    }
}

pub struct Sprites {
    pipeline: wgpu::RenderPipeline,
    bind_group: wgpu::BindGroup,
    uniforms: wgpu::Buffer,
    drawn_kinds: u32,
}

impl Sprites {
    /// Sprites of the kinds `drawn_kinds` selects, into targets of `samples` per pixel.
    pub fn new(device: &wgpu::Device, view: &View, samples: u32, drawn_kinds: u32) -> Sprites {
        let source = include_str!("../../shaders/sprite.wgsl");
        let shader = passes::with_impostor(device, "sprites", source);
        let position = wgpu::vertex_attr_array![0 => Float32x4];
        let velocity = wgpu::vertex_attr_array![1 => Float32x4];
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("sprites"),
            layout: None,
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(per_particle(&position)), Some(per_particle(&velocity))],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleStrip,
                ..Default::default()
            },
            depth_stencil: Some(passes::depth_test(wgpu::CompareFunction::Less)),
            multisample: wgpu::MultisampleState {
                count: samples,
                ..Default::default()
            },
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(COLOUR_FORMAT.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("sprite uniforms"),
            contents: bytemuck::bytes_of(&Uniforms::new(view, drawn_kinds)),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("sprite uniforms"),
            layout: &pipeline.get_bind_group_layout(0),
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniforms.as_entire_binding(),
            }],
        });
        Sprites {
            pipeline,
            bind_group,
            uniforms,
            drawn_kinds,
        }
    }

    /// Look from `view`'s camera from the next submission on.
    pub fn set_view(&self, queue: &wgpu::Queue, view: &View) {
        let uniforms = Uniforms::new(view, self.drawn_kinds);
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
    }

    pub fn draw(&self, pass: &mut wgpu::RenderPass, particles: ParticleBuffers) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        draw_quads(pass, particles);
    }
}

/// One quad (a four-vertex strip) per particle, with the pipeline and its bindings set.
pub fn draw_quads(pass: &mut wgpu::RenderPass, particles: ParticleBuffers) {
    if particles.count == 0 {
        return;
    }
    let bytes = STRIDE * u64::from(particles.count);
    pass.set_vertex_buffer(0, particles.position.slice(..bytes));
    pass.set_vertex_buffer(1, particles.velocity.slice(..bytes));
    match particles.drawn {
        Some(arguments) => pass.draw_indirect(arguments, 0),
        None => pass.draw(0..4, 0..particles.count),
    }
}
