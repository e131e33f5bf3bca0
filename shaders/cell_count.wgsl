// Neighbour grid, part 1 of the counting sort: each particle's cell among the slots
// [0, flow.sorted), and how many particles each cell holds.

@group(1) @binding(0) var<storage, read> position: array<vec4<f32>>;
@group(1) @binding(1) var<storage, read_write> cell_counts: array<atomic<u32>>;
@group(1) @binding(2) var<storage, read_write> particle_cell: array<u32>;
@group(1) @binding(3) var<storage, read_write> flow: Flow;

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn count_cells(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= flow.sorted {
        return;
    }
    let cell = sorting_cell(i, position[i]);
    particle_cell[i] = cell;
    atomicAdd(&cell_counts[cell], 1u);
}
