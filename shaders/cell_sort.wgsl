// Neighbour grid, part 4: each particle that part 3 put in a cell takes its place there by
// its previous index (its rank among the cell's), so the whole counting sort is stable and a
// run is bit-identical every time. One thread per sorted slot, over its cell's few slots:
// most cells of the grid are empty, and cost nothing here.
// The first tail cell starts where the active particles end: the next sort's slots, and the
// draw of the active particles.

@group(1) @binding(0) var<storage, read> cell_slots: array<u32>;
@group(1) @binding(1) var<storage, read> particle_cell: array<u32>;
@group(1) @binding(2) var<storage, read_write> sorted_index: array<u32>;
@group(1) @binding(3) var<storage, read_write> flow: Flow;
// Four vertices (a quad) for each active particle.
@group(1) @binding(4) var<storage, read_write> active_draw: array<u32>;

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn sort_cells(@builtin(global_invocation_id) gid: vec3<u32>) {
    let k = gid.x;
    if k == 0u {
        let moving = cell_start[scene.cell_count];
        flow.sorted = moving;
        active_draw[0] = 4u;
        active_draw[1] = moving;
        active_draw[2] = 0u;
        active_draw[3] = 0u;
    }
    if k >= sorted_count() {
        return;
    }
    let index = cell_slots[k];
    let cell = particle_cell[index];
    let first = cell_start[cell];
    var rank = 0u;
    for (var m = first; m < cell_start[cell + 1u]; m++) {
        rank += u32(cell_slots[m] < index);
    }
    sorted_index[first + rank] = index;
}
