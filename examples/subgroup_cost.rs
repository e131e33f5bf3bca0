//! Whether a subgroup sharing its candidates' loads pays on this adapter (docs/PERFORMANCE.md,
//! "Stop 36"): a density-like loop over CANDIDATES candidates a particle, marking the
//! neighbours within a smaller radius by bits as step 5 does, with two particles a thread
//! sharing each load, or one a lane and each lane loading one candidate of every subgroup's
//! worth, passed round by `subgroupShuffle` (or by `subgroupBroadcast`, unrolled).
//! Times, medians of 5 batches of 5: `cargo run --release --example subgroup_cost`.

use mps_wheel::gpu::Gpu;
use mps_wheel::studies::bench::drawing::{dispatch_ms, measured_compute, scattered_positions};

const PARTICLES: u32 = 32768;
const CANDIDATES: u32 = 328;

/// Candidate q offered to particle `p` at at{p}: its weight and its bit.
fn offer(p: &str, q: &str) -> String {
    format!(
        "{{ let x = {q} - at{p}; let r2 = dot(x, x);
           if r2 < 1.0 && r2 > 0.0 {{ n{p} += 1.0 / sqrt(r2) - 1.0; }}
           near{p} |= select(0u, bit, r2 < 0.4); }}
         bit = (bit << 1u) | (bit >> 31u);\n"
    )
}

/// Thread t sums for particles 2t and 2t + 1 over the candidates about 2t.
fn paired() -> String {
    format!(
        "@group(0) @binding(0) var<storage, read> position: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> out: array<f32>;
@compute @workgroup_size(64) fn cs(@builtin(global_invocation_id) id: vec3<u32>) {{
    let first = 2u * id.x;
    let at0 = position[first].xyz;
    let at1 = position[first + 1u].xyz;
    var n0 = 0.0; var n1 = 0.0; var near0 = 0u; var near1 = 0u; var bit = 1u;
    let start = (first + {PARTICLES}u - {half}u) % {PARTICLES}u;
    for (var k = 0u; k < {CANDIDATES}u + 1u; k++) {{
        let q = position[(start + k) % {PARTICLES}u].xyz;
        {a}
        bit = (bit << 31u) | (bit >> 1u);
        {b}
    }}
    out[first] = n0 + f32(near0);
    out[first + 1u] = n1 + f32(near1);
}}",
        half = CANDIDATES / 2,
        a = offer("0", "q"),
        b = offer("1", "q"),
    )
}

/// A lane sums for one particle over the candidates about its subgroup's first, `size` a
/// round, each round's loaded one a lane and passed round by `how`.
fn shared(size: u32, how: &str) -> String {
    let round: String = if how == "subgroupBroadcast" {
        (0..size)
            .map(|c| offer("", &format!("subgroupBroadcast(mine, {c}u)")))
            .collect()
    } else {
        format!(
            "for (var c = 0u; c < {size}u; c++) {{ {} }}",
            offer("", "subgroupShuffle(mine, c)")
        )
    };
    format!(
        "@group(0) @binding(0) var<storage, read> position: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> out: array<f32>;
@compute @workgroup_size(64) fn cs(@builtin(global_invocation_id) id: vec3<u32>, @builtin(subgroup_invocation_id) lane: u32) {{
    let i = id.x;
    let at = position[i].xyz;
    var n = 0.0; var near = 0u; var bit = 1u;
    let start = (i - lane + {PARTICLES}u - {half}u) % {PARTICLES}u;
    for (var k = 0u; k < {CANDIDATES}u; k += {size}u) {{
        let mine = position[(start + k + lane) % {PARTICLES}u].xyz;
        {round}
    }}
    out[i] = n + f32(near);
}}",
        half = CANDIDATES / 2,
    )
}

fn main() {
    let gpu = Gpu::with_features(wgpu::Features::SUBGROUP).expect("a GPU or lavapipe");
    let size = gpu.info.subgroup_min_size;
    let subgroups =
        gpu.features.contains(wgpu::Features::SUBGROUP) && size == gpu.info.subgroup_max_size;
    println!(
        "adapter: {}, subgroups of {size}: {subgroups}",
        gpu.describe()
    );
    let d = &gpu.device;
    let (position, _) = scattered_positions(&gpu, PARTICLES);
    let out = d.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: 4 * PARTICLES as u64,
        usage: wgpu::BufferUsages::STORAGE,
        mapped_at_creation: false,
    });
    let mut variants = vec![("two particles a thread", paired(), PARTICLES / 2)];
    if subgroups {
        for how in ["subgroupShuffle", "subgroupBroadcast"] {
            variants.push((how, shared(size, how), PARTICLES));
        }
    }
    println!("| candidates passed by | ms | ns per particle and candidate |");
    println!("|---|---|---|");
    for (name, wgsl, threads) in variants {
        let module = d.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: None,
            source: wgpu::ShaderSource::Wgsl(wgsl.into()),
        });
        let pipeline = measured_compute(d, &module);
        let group = d.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &pipeline.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: position.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: out.as_entire_binding(),
                },
            ],
        });
        let ms = dispatch_ms(&gpu, &pipeline, &group, threads / 64);
        let ns = ms * 1e6 / (PARTICLES as f64 * CANDIDATES as f64);
        println!("| {name} | {ms:.2} | {ns:.2} |");
    }
}
