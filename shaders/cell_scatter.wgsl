// Neighbour grid, part 3: each particle counted in part 1 takes a slot in its cell, and counts
// the cell's count back down, so that every count is zero again for the next step's part 1.
// The order inside a cell depends on atomic timing here; cell_sort makes it deterministic.
// The first tail cell starts where the active particles end: the next sort's slots, and the
// draw of the active particles.

@group(1) @binding(0) var<storage, read> particle_cell: array<u32>;
@group(1) @binding(1) var<storage, read_write> cell_counts: array<atomic<u32>>;
@group(1) @binding(2) var<storage, read_write> cell_slots: array<u32>;
@group(1) @binding(3) var<storage, read_write> flow: Flow;
// Four vertices (a quad) for each active particle.
@group(1) @binding(4) var<storage, read_write> active_draw: array<u32>;

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn scatter(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i == 0u {
        let moving = cell_start[scene.cell_count];
        flow.sorted = moving;
        active_draw[0] = 4u;
        active_draw[1] = moving;
        active_draw[2] = 0u;
        active_draw[3] = 0u;
    }
    if i >= sorted_count() {
        return;
    }
    let cell = particle_cell[i];
    cell_slots[cell_start[cell] + atomicSub(&cell_counts[cell], 1u) - 1u] = i;
}
