// Beyond the seed: the inflow emits one layer of fluid on its outlet's l0 lattice, at the
// start of a step, into inactive particles. After the last step's sort the inactive ones
// follow the active ones (`flow.sorted` of them), so layer particle k takes the slot
// `sorted + k`, if it is inactive and finite (a NaN stays for the frame statistics to
// report); the next sort then covers the layer too. One workgroup, so that `sorted` moves
// on after every lane has read it.
// The layer sits `emission.x` along the velocity: where it would be had it left on time,
// so that the layers stay l0 apart and never overlap.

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
        let lattice = f32(k % scene.inflow_columns) * scene.inflow_across
            + f32(k / scene.inflow_columns) * scene.inflow_along;
        position[slot] = vec4<f32>(scene.inflow_origin + lattice + ahead, f32(FLUID));
        velocity[slot] = vec4<f32>(scene.inflow_velocity, 0.0);
        atomicAdd(&flow.emitted, 1u);
    }
    storageBarrier();
    if lid.x == 0u {
        flow.sorted = first + layer;
    }
}
