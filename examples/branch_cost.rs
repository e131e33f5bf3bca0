//! What a branch that no thread takes costs on this adapter (docs/PERFORMANCE.md, "Stop 30").
//! A GPU skips the body of an `if` when no thread of a warp takes it; lavapipe (llvmpipe)
//! runs the body under a mask whenever the condition may differ between threads, and skips
//! it only when the condition is the same for all (read from a uniform). So on lavapipe a
//! thread that returns early, or a pixel that leaves the shading early, saves nothing.
//! Times, medians of 5 batches of 10, a 1280x720 fill and a compute pass of as many
//! threads, each with the same heavy body (40 `pow`) under a condition:
//! `cargo run --release --example branch_cost`.

use mps_wheel::gpu::Gpu;
use mps_wheel::studies::bench::drawing::{batch_ms, measured_compute, median};

const WIDTH: u32 = 1280;
const HEIGHT: u32 = 720;
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// The heavy body under `if condition`, in a fragment and a compute shader; `flag` is 0.
fn shaders(condition: &str) -> String {
    let body = "c = pow(c + vec3<f32>(0.01), vec3<f32>(x * 0.001 + 1.0));\n".repeat(40);
    format!(
        "@group(0) @binding(0) var<uniform> flag: vec4<f32>;
@group(0) @binding(1) var<storage, read_write> out: array<vec4<f32>>;
// flag.y (0) keeps the compiler from proving the condition at compile time.
fn shade(at: f32) -> vec3<f32> {{
    let x = at + flag.y;
    var c = vec3<f32>(0.5);
    if {condition} {{ {body} }}
    return c;
}}
@vertex fn vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {{
    let c = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(c * 2.0 - 1.0, 0.0, 1.0);
}}
@fragment fn fs(@builtin(position) at: vec4<f32>) -> @location(0) vec4<f32> {{
    return vec4<f32>(shade(at.x), 1.0);
}}
@compute @workgroup_size(64) fn cs(@builtin(global_invocation_id) id: vec3<u32>) {{
    out[id.x] = vec4<f32>(shade(f32(id.x % {WIDTH}u)), 1.0);
}}"
    )
}

/// Milliseconds per run of `record`: the median of 5 batches of 10 in one submission (the
/// batch timer of `bench speed`'s profiles).
fn time(gpu: &Gpu, mut record: impl FnMut(&mut wgpu::CommandEncoder)) -> f64 {
    median((0..5).map(|_| batch_ms(gpu, 10, &mut record)).collect())
}

/// The fill's and the compute pass's pipelines of `shaders(condition)`.
fn pipelines(gpu: &Gpu, condition: &str) -> (wgpu::RenderPipeline, wgpu::ComputePipeline) {
    let d = &gpu.device;
    let module = d.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("branch cost"),
        source: wgpu::ShaderSource::Wgsl(shaders(condition).into()),
    });
    let draw = d.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: None,
        layout: None,
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs"),
            compilation_options: Default::default(),
            targets: &[Some(FORMAT.into())],
        }),
        primitive: Default::default(),
        depth_stencil: None,
        multisample: Default::default(),
        multiview_mask: None,
        cache: None,
    });
    let compute = measured_compute(d, &module);
    (draw, compute)
}

/// Fill and compute pass, ms each, with the heavy body under `condition`.
fn measure(gpu: &Gpu, condition: &str, target: &wgpu::TextureView) -> (f64, f64) {
    let d = &gpu.device;
    let (draw, compute) = pipelines(gpu, condition);
    let flag = d.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: 16,
        usage: wgpu::BufferUsages::UNIFORM,
        mapped_at_creation: false,
    });
    let out = d.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: 16 * (WIDTH * HEIGHT) as u64,
        usage: wgpu::BufferUsages::STORAGE,
        mapped_at_creation: false,
    });
    let group = |layout: wgpu::BindGroupLayout, entries: &[wgpu::BindGroupEntry]| {
        d.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &layout,
            entries,
        })
    };
    let flag_entry = wgpu::BindGroupEntry {
        binding: 0,
        resource: flag.as_entire_binding(),
    };
    let out_entry = wgpu::BindGroupEntry {
        binding: 1,
        resource: out.as_entire_binding(),
    };
    let draw_group = group(
        draw.get_bind_group_layout(0),
        std::slice::from_ref(&flag_entry),
    );
    let compute_group = group(compute.get_bind_group_layout(0), &[flag_entry, out_entry]);
    let fill = time(gpu, |encoder| {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: None,
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                resolve_target: None,
                depth_slice: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&draw);
        pass.set_bind_group(0, &draw_group, &[]);
        pass.draw(0..3, 0..1);
    });
    let threads = time(gpu, |encoder| {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&compute);
        pass.set_bind_group(0, &compute_group, &[]);
        pass.dispatch_workgroups(WIDTH * HEIGHT / 64, 1, 1);
    });
    (fill, threads)
}

fn main() {
    let gpu = Gpu::new().expect("a GPU or lavapipe");
    println!("adapter: {}", gpu.describe());
    let target = gpu
        .device
        .create_texture(&wgpu::TextureDescriptor {
            label: None,
            size: wgpu::Extent3d {
                width: WIDTH,
                height: HEIGHT,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        })
        .create_view(&Default::default());
    println!("| the heavy body runs | condition | fill (ms) | compute (ms) |");
    println!("|---|---|---|---|");
    for (runs, condition) in [
        ("never (no body)", "x < -1.0 && false"),
        ("never (per thread)", "x < -1.0"),
        ("always (per thread)", "x > -1.0"),
        ("for half the threads", "x < 640.0"),
        ("never (a uniform)", "flag.x > 0.5"),
    ] {
        let (fill, threads) = measure(&gpu, condition, &target);
        println!("| {runs} | `{condition}` | {fill:.1} | {threads:.1} |");
    }
}
