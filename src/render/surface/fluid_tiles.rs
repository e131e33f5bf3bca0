//! After pass 2: the tiles of the image that hold water in the fluid's depth, looked for
//! only where the fluid's spheres are (`shaders/surface_tiles.wgsl`), so that the smoothing
//! and the shading draw only there.

use crate::render::passes::{self, bind_group_of, Cover, TILE};
use crate::render::sprites::STRIDE;
use crate::render::ParticleBuffers;
use std::sync::Mutex;

pub struct FluidTiles {
    device: wgpu::Device,
    /// `WetTiles` in `surface_common.wgsl`: how many, then which.
    listed: wgpu::Buffer,
    /// A mark per tile.
    covered: wgpu::Buffer,
    mark: wgpu::ComputePipeline,
    list: wgpu::ComputePipeline,
    /// Each pipeline's frame constants and marks, and the listing's buffers.
    mark_uniforms: wgpu::BindGroup,
    list_uniforms: wgpu::BindGroup,
    list_marks: wgpu::BindGroup,
    list_buffers: wgpu::BindGroup,
    /// The marking's particles (a buffer and how many of it), made for the first frame and
    /// kept while they stay the same.
    mark_buffers: Mutex<Option<((wgpu::Buffer, u32), wgpu::BindGroup)>>,
    tiles: [u32; 2],
}

fn pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    entry: &str,
) -> wgpu::ComputePipeline {
    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(entry),
        layout: None,
        module,
        entry_point: Some(entry),
        compilation_options: Default::default(),
        cache: None,
    })
}

impl FluidTiles {
    /// The tiles of the fluid's `depth`, an image of `size` pixels seen as the surface's
    /// `uniforms` say.
    pub fn new(
        device: &wgpu::Device,
        uniforms: &wgpu::Buffer,
        depth: &wgpu::TextureView,
        size: [u32; 2],
    ) -> FluidTiles {
        let tiles = size.map(|s| s.div_ceil(TILE));
        let count = u64::from(tiles[0] * tiles[1]);
        let buffer = |label, bytes| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: bytes,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let listed = buffer("wet tiles", 4 * (1 + count));
        let covered = buffer("covered tiles", 4 * count);
        let module = passes::shader(
            device,
            "wet tiles",
            include_str!("../../../shaders/surface_tiles.wgsl"),
        );
        let mark = pipeline(device, &module, "mark_covered_tiles");
        let list = pipeline(device, &module, "list_wet_tiles");
        let group =
            |pipeline: &wgpu::ComputePipeline, index, resources: &[wgpu::BindingResource]| {
                bind_group_of(device, &pipeline.get_bind_group_layout(index), resources)
            };
        FluidTiles {
            mark_uniforms: group(&mark, 0, &[uniforms.as_entire_binding()]),
            list_uniforms: group(&list, 0, &[uniforms.as_entire_binding()]),
            list_marks: group(&list, 1, &[covered.as_entire_binding()]),
            list_buffers: group(
                &list,
                2,
                &[
                    listed.as_entire_binding(),
                    wgpu::BindingResource::TextureView(depth),
                ],
            ),
            device: device.clone(),
            mark_buffers: Mutex::new(None),
            listed,
            covered,
            mark,
            list,
            tiles,
        }
    }

    /// The listed tiles, for the passes drawn over them.
    pub fn cover(&self) -> Cover {
        Cover::FluidTiles {
            listed: self.listed.clone(),
            tiles: self.tiles[0] * self.tiles[1],
        }
    }

    /// List the tiles with water, among those that `fluid`'s fluid spheres cover.
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, fluid: ParticleBuffers) {
        encoder.clear_buffer(&self.listed, 0, Some(4));
        encoder.clear_buffer(&self.covered, 0, None);
        if fluid.count == 0 {
            return;
        }
        let mut cached = self.mark_buffers.lock().expect("no encoding panicked");
        let particles = (fluid.position.clone(), fluid.count);
        if cached.as_ref().is_none_or(|(of, _)| *of != particles) {
            let group = self.mark_group(fluid);
            *cached = Some((particles, group));
        }
        let mark_buffers = &cached.as_ref().expect("made above").1;
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("wet tiles"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&self.mark);
        pass.set_bind_group(0, &self.mark_uniforms, &[]);
        pass.set_bind_group(1, mark_buffers, &[]);
        // 64 particles a workgroup (`mark_covered_tiles`).
        pass.dispatch_workgroups(fluid.count.div_ceil(64), 1, 1);
        pass.set_pipeline(&self.list);
        pass.set_bind_group(0, &self.list_uniforms, &[]);
        pass.set_bind_group(1, &self.list_marks, &[]);
        pass.set_bind_group(2, &self.list_buffers, &[]);
        // 8 x 8 tiles a workgroup (`list_wet_tiles`).
        pass.dispatch_workgroups(self.tiles[0].div_ceil(8), self.tiles[1].div_ceil(8), 1);
    }

    /// The marking's group 1: the marks and `fluid`'s positions.
    fn mark_group(&self, fluid: ParticleBuffers) -> wgpu::BindGroup {
        let particles = wgpu::BufferBinding {
            buffer: fluid.position,
            offset: 0,
            size: wgpu::BufferSize::new(STRIDE * u64::from(fluid.count)),
        };
        bind_group_of(
            &self.device,
            &self.mark.get_bind_group_layout(1),
            &[
                self.covered.as_entire_binding(),
                wgpu::BindingResource::Buffer(particles),
            ],
        )
    }
}
