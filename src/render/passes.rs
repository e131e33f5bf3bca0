//! What the drawing passes share: pipelines, bindings and attachments, and the surface
//! passes' common shader.

/// The common part of every surface shader.
const COMMON: &str = include_str!("../../shaders/surface_common.wgsl");

/// The sphere impostor's quad, which the sprites and the surface's fluid passes share.
const IMPOSTOR: &str = include_str!("../../shaders/impostor.wgsl");

/// A surface pass's shader: `impostor.wgsl`, `surface_common.wgsl`, then its own source.
pub fn shader(device: &wgpu::Device, label: &str, source: &str) -> wgpu::ShaderModule {
    with_impostor(device, label, &format!("{COMMON}\n{source}"))
}

/// A shader of `source` after `impostor.wgsl`.
pub fn with_impostor(device: &wgpu::Device, label: &str, source: &str) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(format!("{IMPOSTOR}\n{source}").into()),
    })
}

/// How a pipeline draws: entry points, vertex buffers, primitive, target and depth test.
pub struct Drawing<'a> {
    pub label: &'a str,
    pub module: &'a wgpu::ShaderModule,
    pub vertex: &'a str,
    pub fragment: &'a str,
    pub buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    pub topology: wgpu::PrimitiveTopology,
    pub target: wgpu::ColorTargetState,
    pub depth: Option<wgpu::DepthStencilState>,
}

pub fn pipeline(device: &wgpu::Device, d: Drawing) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(d.label),
        layout: None,
        vertex: wgpu::VertexState {
            module: d.module,
            entry_point: Some(d.vertex),
            compilation_options: Default::default(),
            buffers: d.buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology: d.topology,
            ..Default::default()
        },
        depth_stencil: d.depth,
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: d.module,
            entry_point: Some(d.fragment),
            compilation_options: Default::default(),
            targets: &[Some(d.target)],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// A full-screen triangle through `fragment` into a target of `format`.
pub fn full_screen(
    device: &wgpu::Device,
    label: &str,
    module: &wgpu::ShaderModule,
    fragment: &str,
    format: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    pipeline(
        device,
        Drawing {
            label,
            module,
            vertex: "vs_fullscreen",
            fragment,
            buffers: &[],
            topology: wgpu::PrimitiveTopology::TriangleList,
            target: format.into(),
            depth: None,
        },
    )
}

/// Group `group` of `pipeline` bound to `resources`, at bindings 0, 1, ...
pub fn bind_group(
    device: &wgpu::Device,
    pipeline: &wgpu::RenderPipeline,
    group: u32,
    resources: &[wgpu::BindingResource],
) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry> = resources
        .iter()
        .enumerate()
        .map(|(i, resource)| wgpu::BindGroupEntry {
            binding: i as u32,
            resource: resource.clone(),
        })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(group),
        entries: &entries,
    })
}

/// The uniforms as group 0 of `pipeline`.
pub fn uniforms_group(
    device: &wgpu::Device,
    pipeline: &wgpu::RenderPipeline,
    uniforms: &wgpu::Buffer,
) -> wgpu::BindGroup {
    bind_group(device, pipeline, 0, &[uniforms.as_entire_binding()])
}

/// A colour attachment cleared to `clear` and kept.
pub fn cleared(
    view: &wgpu::TextureView,
    clear: wgpu::Color,
) -> wgpu::RenderPassColorAttachment<'_> {
    wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations {
            load: wgpu::LoadOp::Clear(clear),
            store: wgpu::StoreOp::Store,
        },
    }
}

/// A pass into one colour attachment, optionally with a depth attachment.
pub fn begin<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &str,
    colour: wgpu::RenderPassColorAttachment,
    depth: Option<wgpu::RenderPassDepthStencilAttachment>,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(colour)],
        depth_stencil_attachment: depth,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// A full-screen pass: `pipeline` with its two groups into `target`.
pub fn run_full_screen(
    encoder: &mut wgpu::CommandEncoder,
    label: &str,
    target: &wgpu::TextureView,
    pipeline: &wgpu::RenderPipeline,
    groups: [&wgpu::BindGroup; 2],
) {
    let mut pass = begin(
        encoder,
        label,
        cleared(target, wgpu::Color::TRANSPARENT),
        None,
    );
    pass.set_pipeline(pipeline);
    pass.set_bind_group(0, groups[0], &[]);
    pass.set_bind_group(1, groups[1], &[]);
    pass.draw(0..3, 0..1);
}
