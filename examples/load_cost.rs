//! What a neighbour search pays per candidate on this adapter (docs/PERFORMANCE.md, "Stop
//! 35"): a density-like loop over 328 candidates a particle (the ~30k dam break's count),
//! its positions read from a storage buffer or a texture, one particle a thread or two
//! particles a thread sharing each candidate's load, with and without a store a candidate
//! (step 5's list). lavapipe loads a storage buffer lane by lane, so the loads are most of
//! the loop, and a load shared by two particles halves them.
//! Times, medians of 5 batches of 5: `cargo run --release --example load_cost`.

use mps_wheel::gpu::Gpu;
use mps_wheel::studies::bench::drawing::{dispatch_ms, measured_compute, scattered_positions};

const PARTICLES: u32 = 32768;
const CANDIDATES: u32 = 328;
/// The texture's width in texels (one particle a texel).
const WIDTH: u32 = 2048;

/// How a thread reads a candidate's position and how many particles it sums for.
#[derive(Clone, Copy, PartialEq)]
enum Search {
    Storage,
    Texture,
    StoragePaired,
}

impl Search {
    fn per_thread(self) -> u32 {
        if self == Search::StoragePaired {
            2
        } else {
            1
        }
    }
}

/// The loop: thread t sums for particles t * per (+ 1), over the CANDIDATES particles about
/// the first by index; `store` adds a store a candidate to a list of 48 slots a particle.
fn shader(search: Search, store: bool) -> String {
    let load = if search == Search::Texture {
        "textureLoad(texels, vec2<u32>(j % 2048u, j / 2048u), 0).xyz"
    } else {
        "position[j].xyz"
    };
    let per = search.per_thread();
    let sum = |p: u32| {
        let list = if store {
            format!("list[(first + {p}u) * 48u + min(listed[{p}], 47u)] = j; listed[{p}] += u32(r2 < 0.4);")
        } else {
            String::new()
        };
        format!(
            "{{ let x = q - at[{p}]; let r2 = dot(x, x);
               if r2 < 1.0 && r2 > 0.0 {{ n[{p}] += 1.0 / sqrt(r2) - 1.0; }}
               {list} }}"
        )
    };
    let sums: String = (0..per).map(sum).collect();
    format!(
        "@group(0) @binding(0) var<storage, read> position: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> out: array<f32>;
@group(0) @binding(2) var<storage, read_write> list: array<u32>;
@group(0) @binding(3) var texels: texture_2d<f32>;
@compute @workgroup_size(64) fn cs(@builtin(global_invocation_id) id: vec3<u32>) {{
    let first = {per}u * id.x;
    var at: array<vec3<f32>, {per}>;
    var n: array<f32, {per}>;
    var listed: array<u32, {per}>;
    for (var p = 0u; p < {per}u; p++) {{
        let j = first + p;
        at[p] = {load};
        n[p] = 0.0;
        listed[p] = 0u;
    }}
    let start = (first + {PARTICLES}u - {half}u) % {PARTICLES}u;
    for (var k = 0u; k < {CANDIDATES}u + {per}u - 1u; k++) {{
        let j = (start + k) % {PARTICLES}u;
        let q = {load};
        {sums}
    }}
    for (var p = 0u; p < {per}u; p++) {{
        out[first + p] = n[p];
    }}
}}",
        half = CANDIDATES / 2
    )
}

fn main() {
    let gpu = Gpu::new().expect("a GPU or lavapipe");
    println!("adapter: {}", gpu.describe());
    let d = &gpu.device;
    let (position, positions) = scattered_positions(&gpu, PARTICLES);
    let buffer = |size: u64, usage| {
        d.create_buffer(&wgpu::BufferDescriptor {
            label: None,
            size,
            usage,
            mapped_at_creation: false,
        })
    };
    let out = buffer(4 * PARTICLES as u64, wgpu::BufferUsages::STORAGE);
    let list = buffer(4 * 48 * PARTICLES as u64, wgpu::BufferUsages::STORAGE);
    let size = wgpu::Extent3d {
        width: WIDTH,
        height: PARTICLES / WIDTH,
        depth_or_array_layers: 1,
    };
    let texture = d.create_texture(&wgpu::TextureDescriptor {
        label: None,
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba32Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    gpu.queue.write_texture(
        texture.as_image_copy(),
        bytemuck::cast_slice(&positions),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(16 * WIDTH),
            rows_per_image: None,
        },
        size,
    );
    let view = texture.create_view(&Default::default());
    println!("| positions from | particles a thread | a store a candidate | ms | ns per particle and candidate |");
    println!("|---|---|---|---|---|");
    for (name, search) in [
        ("storage buffer", Search::Storage),
        ("texture", Search::Texture),
        ("storage buffer", Search::StoragePaired),
    ] {
        for store in [false, true] {
            let module = d.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: None,
                source: wgpu::ShaderSource::Wgsl(shader(search, store).into()),
            });
            let pipeline = measured_compute(d, &module);
            let mut entries = vec![wgpu::BindGroupEntry {
                binding: 1,
                resource: out.as_entire_binding(),
            }];
            entries.push(if search == Search::Texture {
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&view),
                }
            } else {
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: position.as_entire_binding(),
                }
            });
            if store {
                entries.push(wgpu::BindGroupEntry {
                    binding: 2,
                    resource: list.as_entire_binding(),
                });
            }
            let group = d.create_bind_group(&wgpu::BindGroupDescriptor {
                label: None,
                layout: &pipeline.get_bind_group_layout(0),
                entries: &entries,
            });
            let threads = PARTICLES / search.per_thread();
            let ms = dispatch_ms(&gpu, &pipeline, &group, threads / 64);
            let ns = ms * 1e6 / (PARTICLES as f64 * CANDIDATES as f64);
            let per = search.per_thread();
            println!("| {name} | {per} | {store} | {ms:.2} | {ns:.2} |");
        }
    }
}
