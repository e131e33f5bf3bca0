//! After pass 2: the tiles of the image that hold water in the fluid's depth
//! (`shaders/surface_tiles.wgsl`), so that the smoothing and the shading draw only there.

use crate::render::passes::{bind_group_of, with_tile, Cover, TILE};

pub struct FluidTiles {
    /// `WetTiles` in `surface_common.wgsl`: how many, then which.
    listed: wgpu::Buffer,
    pipeline: wgpu::ComputePipeline,
    group: wgpu::BindGroup,
    tiles: [u32; 2],
}

impl FluidTiles {
    /// The tiles of the depth in `depth`, an image of `size` pixels.
    pub fn new(device: &wgpu::Device, depth: &wgpu::TextureView, size: [u32; 2]) -> FluidTiles {
        let tiles = size.map(|s| s.div_ceil(TILE));
        let listed = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("wet tiles"),
            size: 4 * (1 + u64::from(tiles[0] * tiles[1])),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("wet tiles"),
            source: wgpu::ShaderSource::Wgsl(
                with_tile(include_str!("../../../shaders/surface_tiles.wgsl")).into(),
            ),
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("wet tiles"),
            layout: None,
            module: &module,
            entry_point: Some("list_wet_tiles"),
            compilation_options: Default::default(),
            cache: None,
        });
        let group = bind_group_of(
            device,
            &pipeline.get_bind_group_layout(0),
            &[
                wgpu::BindingResource::TextureView(depth),
                listed.as_entire_binding(),
            ],
        );
        FluidTiles {
            listed,
            pipeline,
            group,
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

    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.clear_buffer(&self.listed, 0, Some(4));
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("wet tiles"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.group, &[]);
        // 8 x 8 tiles a workgroup (`list_wet_tiles`).
        pass.dispatch_workgroups(self.tiles[0].div_ceil(8), self.tiles[1].div_ceil(8), 1);
    }
}
