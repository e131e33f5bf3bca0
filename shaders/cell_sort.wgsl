// Neighbour grid, part 4: each particle that part 3 put in a cell takes its place there by
// its previous index (its rank among the cell's), so the whole counting sort is stable and a
// run is bit-identical every time, and its position, velocity and id are gathered to that
// place (into the scratch buffer: positions then velocities; the stepper copies back as many
// as it dispatched). One thread per sorted slot, over its cell's few slots: most cells of the
// grid are empty, and cost nothing here. Slots past the sorted ones keep their particle.

@group(1) @binding(0) var<storage, read> cell_slots: array<u32>;
@group(1) @binding(1) var<storage, read> position: array<vec4<f32>>;
@group(1) @binding(2) var<storage, read> velocity: array<vec4<f32>>;
@group(1) @binding(3) var<storage, read_write> scratch: array<vec4<f32>>;
@group(1) @binding(4) var<storage, read_write> id_sorted: array<u32>;
@group(1) @binding(5) var<storage, read> id: array<u32>;

fn gather(slot: u32, source: u32) {
    scratch[slot] = position[source];
    scratch[scene.dynamic_count + slot] = velocity[source];
    id_sorted[slot] = id[source];
}

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn sort_cells(@builtin(global_invocation_id) gid: vec3<u32>) {
    let k = gid.x;
    if k >= scene.dynamic_count {
        return;
    }
    if k >= sorted_count() {
        gather(k, k);
        return;
    }
    let index = cell_slots[k];
    // Part 1's cell again, from the position (fewer bindings than reading it back).
    let cell = sorting_cell(index, position[index]);
    let first = cell_start[cell];
    var rank = 0u;
    for (var m = first; m < cell_start[cell + 1u]; m++) {
        rank += u32(cell_slots[m] < index);
    }
    gather(first + rank, index);
}
