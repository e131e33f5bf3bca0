// Neighbour grid, part 5: gather the particle arrays into cell order (into the scratch
// buffer: positions then velocities; the stepper copies back as many as it dispatched).
// Slots past the sorted ones keep their particle.

@group(1) @binding(0) var<storage, read> sorted_index: array<u32>;
@group(1) @binding(1) var<storage, read> position: array<vec4<f32>>;
@group(1) @binding(2) var<storage, read> velocity: array<vec4<f32>>;
@group(1) @binding(3) var<storage, read_write> scratch: array<vec4<f32>>;
@group(1) @binding(4) var<storage, read_write> id_sorted: array<u32>;
@group(1) @binding(5) var<storage, read> id: array<u32>;

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn reorder(@builtin(global_invocation_id) gid: vec3<u32>) {
    let k = gid.x;
    if k >= scene.dynamic_count {
        return;
    }
    let source = select(k, sorted_index[k], k < sorted_count());
    scratch[k] = position[source];
    scratch[scene.dynamic_count + k] = velocity[source];
    id_sorted[k] = id[source];
}
