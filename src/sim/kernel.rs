//! A compute kernel: one WGSL entry point with its pipeline and its one bind group.

/// The scene constants and the neighbour search every simulation pass starts with.
pub const COMMON: &str = include_str!("../../shaders/common.wgsl");

pub const PARTICLE_WORKGROUP: u32 = 128;

#[derive(Clone, Copy)]
pub enum Access {
    Uniform,
    Read,
    ReadWrite,
}

pub struct Kernel {
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
}

/// A shader module of a pass's WGSL, with `common.wgsl` in front when `with_common`.
pub fn module(
    device: &wgpu::Device,
    label: &str,
    source: &str,
    with_common: bool,
) -> wgpu::ShaderModule {
    let text = if with_common {
        format!("{COMMON}\n{source}")
    } else {
        source.to_string()
    };
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(text.into()),
    })
}

impl Kernel {
    /// `buffers[k]` is bound at binding k of group 0.
    pub fn new(
        device: &wgpu::Device,
        module: &wgpu::ShaderModule,
        label: &'static str,
        buffers: &[(&wgpu::Buffer, Access)],
        constants: &[(&str, f64)],
    ) -> Kernel {
        let layout_entries: Vec<wgpu::BindGroupLayoutEntry> = buffers
            .iter()
            .enumerate()
            .map(|(binding, (_, access))| wgpu::BindGroupLayoutEntry {
                binding: binding as u32,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Buffer {
                    ty: match access {
                        Access::Uniform => wgpu::BufferBindingType::Uniform,
                        Access::Read => wgpu::BufferBindingType::Storage { read_only: true },
                        Access::ReadWrite => wgpu::BufferBindingType::Storage { read_only: false },
                    },
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            })
            .collect();
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some(label),
            entries: &layout_entries,
        });
        let entries: Vec<wgpu::BindGroupEntry> = buffers
            .iter()
            .enumerate()
            .map(|(binding, (buffer, _))| wgpu::BindGroupEntry {
                binding: binding as u32,
                resource: buffer.as_entire_binding(),
            })
            .collect();
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout: &layout,
            entries: &entries,
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(label),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(label),
            layout: Some(&pipeline_layout),
            module,
            entry_point: Some(label),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants,
                zero_initialize_workgroup_memory: false,
            },
            cache: None,
        });
        Kernel {
            pipeline,
            bind_group,
        }
    }

    pub fn dispatch(&self, pass: &mut wgpu::ComputePass, workgroups: u32) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.dispatch_workgroups(workgroups, 1, 1);
    }
}

/// Workgroups of `PARTICLE_WORKGROUP` threads that cover `count` items.
pub fn groups_for(count: u32) -> u32 {
    count.div_ceil(PARTICLE_WORKGROUP).max(1)
}
