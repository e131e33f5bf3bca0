//! What the drawing passes share: pipelines, bindings and attachments, and the surface
//! passes' common shader.

/// The common part of every surface shader.
const COMMON: &str = include_str!("../../shaders/surface_common.wgsl");

/// The sphere impostor's quad, which the sprites and the surface's fluid passes share.
const IMPOSTOR: &str = include_str!("../../shaders/impostor.wgsl");

/// The side in pixels of the tiles the surface style lists where there is water
/// (`surface_tiles.wgsl`), as `TILE` in the surface shaders.
pub const TILE: u32 = 16;

/// `TILE` in WGSL, before a surface shader's source.
pub fn with_tile(source: &str) -> String {
    format!("const TILE: u32 = {TILE}u;\n{source}")
}

/// A surface pass's shader: `impostor.wgsl`, `TILE`, `surface_common.wgsl`, then its own
/// source.
pub fn shader(device: &wgpu::Device, label: &str, source: &str) -> wgpu::ShaderModule {
    with_impostor(device, label, &with_tile(&format!("{COMMON}\n{source}")))
}

/// A shader of `source` after `impostor.wgsl`.
pub fn with_impostor(device: &wgpu::Device, label: &str, source: &str) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(format!("{IMPOSTOR}\n{source}").into()),
    })
}

/// A depth test against `DEPTH_FORMAT` that keeps what passes `compare` and writes its depth.
pub fn depth_test(compare: wgpu::CompareFunction) -> wgpu::DepthStencilState {
    wgpu::DepthStencilState {
        format: super::targets::DEPTH_FORMAT,
        depth_write_enabled: Some(true),
        depth_compare: Some(compare),
        stencil: Default::default(),
        bias: Default::default(),
    }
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

/// Where a screen pass draws: the whole target, or only the tiles with water listed on the
/// device (`surface_tiles.wgsl`; an instance for each of the image's `tiles`, those not
/// listed drawn as nothing), outside which the target keeps what its load left.
#[derive(Debug, Clone)]
pub enum Cover {
    Screen,
    FluidTiles { listed: wgpu::Buffer, tiles: u32 },
}

impl Cover {
    fn vertex(&self) -> &'static str {
        match self {
            Cover::Screen => "vs_fullscreen",
            Cover::FluidTiles { .. } => "vs_fluid_tile",
        }
    }

    pub fn draw(&self, pass: &mut wgpu::RenderPass) {
        match self {
            Cover::Screen => pass.draw(0..3, 0..1),
            Cover::FluidTiles { tiles, .. } => pass.draw(0..6, 0..*tiles),
        }
    }
}

/// A screen pass through `fragment` into a target of `format`, over `cover`.
pub fn full_screen(
    device: &wgpu::Device,
    label: &str,
    module: &wgpu::ShaderModule,
    fragment: &str,
    format: wgpu::TextureFormat,
    cover: &Cover,
) -> wgpu::RenderPipeline {
    pipeline(
        device,
        Drawing {
            label,
            module,
            vertex: cover.vertex(),
            fragment,
            buffers: &[],
            topology: wgpu::PrimitiveTopology::TriangleList,
            target: format.into(),
            depth: None,
        },
    )
}

/// Group 0 of a screen pass's `pipeline`: the uniforms, and the listed tiles where it
/// covers only those.
pub fn screen_group(
    device: &wgpu::Device,
    pipeline: &wgpu::RenderPipeline,
    uniforms: &wgpu::Buffer,
    cover: &Cover,
) -> wgpu::BindGroup {
    match cover {
        Cover::Screen => uniforms_group(device, pipeline, uniforms),
        Cover::FluidTiles { listed, .. } => bind_group(
            device,
            pipeline,
            0,
            &[uniforms.as_entire_binding(), listed.as_entire_binding()],
        ),
    }
}

/// Group `group` of `pipeline` bound to `resources`, at bindings 0, 1, ...
pub fn bind_group(
    device: &wgpu::Device,
    pipeline: &wgpu::RenderPipeline,
    group: u32,
    resources: &[wgpu::BindingResource],
) -> wgpu::BindGroup {
    bind_group_of(device, &pipeline.get_bind_group_layout(group), resources)
}

/// A group of `layout` (a render or compute pipeline's) bound to `resources`, at bindings
/// 0, 1, ...
pub fn bind_group_of(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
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
        layout,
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

/// A colour attachment loaded as `load` says and kept.
pub fn attachment(
    view: &wgpu::TextureView,
    load: wgpu::LoadOp<wgpu::Color>,
) -> wgpu::RenderPassColorAttachment<'_> {
    wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations {
            load,
            store: wgpu::StoreOp::Store,
        },
    }
}

/// A colour attachment cleared to `clear` and kept.
pub fn cleared(
    view: &wgpu::TextureView,
    clear: wgpu::Color,
) -> wgpu::RenderPassColorAttachment<'_> {
    attachment(view, wgpu::LoadOp::Clear(clear))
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
