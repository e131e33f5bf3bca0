// Beyond the seed: the inflow emits one layer of fluid on its outlet's lattice, at the
// start of a step, into inactive particles. On the cubic lattice a layer is every point
// (c, r) of the outlet's grid of l0; on fcc (CHECKERBOARD) the grid's step is half the
// cube's side and a layer holds the points with c + r + its index even (`emission.y`), a
// (100) plane of the lattice, so that two layers are one cube of fcc. After the last step's
// sort the inactive ones follow the active ones (`flow.sorted` of them), so layer particle
// k takes the slot `sorted + k`, if it is inactive and finite (a NaN stays for the frame
// statistics to report); the next sort then covers the layer too. One workgroup, so that
// `sorted` moves on after every lane has read it.
// The layer sits `emission.x` along the velocity: where it would be had it left on time,
// so that the layers stay a layer spacing apart and never overlap.

override CHECKERBOARD: bool = false;

// Layer particle k's point (c, r) of the outlet's grid, r = rows where it has none (the
// last pair of rows of a checkerboard with an odd count: every pair of rows holds `columns`
// of its points).
fn grid_point(k: u32, parity: u32) -> vec2<u32> {
    let columns = scene.inflow_columns;
    if !CHECKERBOARD {
        return vec2<u32>(k % columns, k / columns);
    }
    let row = 2u * (k / columns);
    let m = k % columns;
    let first = (row + parity) & 1u;
    let in_first = (columns - first + 1u) / 2u;
    if m < in_first {
        return vec2<u32>(first + 2u * m, row);
    }
    return vec2<u32>(1u - first + 2u * (m - in_first), row + 1u);
}

@group(1) @binding(0) var<storage, read_write> position: array<vec4<f32>>;
@group(1) @binding(1) var<storage, read_write> velocity: array<vec4<f32>>;
@group(1) @binding(2) var<storage, read> emission: vec4<f32>;
@group(1) @binding(3) var<storage, read_write> flow: Flow;

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn emit(@builtin(local_invocation_id) lid: vec3<u32>) {
    let first = flow.sorted;
    let layer = min(scene.inflow_layer, scene.dynamic_count - first);
    let ahead = emission.x * normalize(scene.inflow_velocity);
    for (var k = lid.x; k < layer; k += PARTICLE_WORKGROUP) {
        let slot = first + k;
        let p = position[slot];
        if kind_of(p) != INACTIVE || !all(abs(p.xyz) < vec3<f32>(1e30)) {
            continue;
        }
        let point = grid_point(k, u32(emission.y));
        if point.y >= scene.inflow_rows {
            continue;
        }
        let lattice = f32(point.x) * scene.inflow_across + f32(point.y) * scene.inflow_along;
        position[slot] = vec4<f32>(scene.inflow_origin + lattice + ahead, f32(FLUID));
        velocity[slot] = vec4<f32>(scene.inflow_velocity, 0.0);
        atomicAdd(&flow.emitted, 1u);
    }
    storageBarrier();
    if lid.x == 0u {
        flow.sorted = first + layer;
    }
}
