// Neighbour grid, part 4: sort each cell's slots by the particles' previous index, so the
// whole counting sort is stable and a run is bit-identical every time. Zeroes the fill counts.
// The first tail cell starts where the active particles end: the next sort's slots, and the
// draw of the active particles.

@group(1) @binding(0) var<storage, read_write> sorted_index: array<u32>;
@group(1) @binding(1) var<storage, read_write> cell_counts: array<u32>;
@group(1) @binding(2) var<storage, read_write> flow: Flow;
// Four vertices (a quad) for each active particle.
@group(1) @binding(3) var<storage, read_write> active_draw: array<u32>;

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn sort_cells(@builtin(global_invocation_id) gid: vec3<u32>) {
    let cell = gid.x;
    if cell >= scene.cell_count + scene.tail_cells {
        return;
    }
    let first = cell_start[cell];
    let last = cell_start[cell + 1u];
    if cell == scene.cell_count {
        flow.sorted = first;
        active_draw[0] = 4u;
        active_draw[1] = first;
        active_draw[2] = 0u;
        active_draw[3] = 0u;
    }
    for (var k = first + 1u; k < last; k++) {
        let index = sorted_index[k];
        var slot = k;
        while slot > first && sorted_index[slot - 1u] > index {
            sorted_index[slot] = sorted_index[slot - 1u];
            slot--;
        }
        sorted_index[slot] = index;
    }
    cell_counts[cell] = 0u;
}
