// Neighbour grid, part 1 of the counting sort: each particle's cell among the slots
// [0, flow.sorted), and how many particles each cell holds. Inactive particles go to the
// tail cells after the real ones, TAIL_BLOCK by index, so that they keep their order after
// the active ones.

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
    let p = position[i];
    var cell = scene.cell_count + min(i / TAIL_BLOCK, scene.tail_cells - 1u);
    if kind_of(p) != INACTIVE {
        let c = vec3<u32>(cell_of(p.xyz));
        let g = scene.grid;
        cell = (c.z * g.y + c.y) * g.x + c.x;
    }
    particle_cell[i] = cell;
    atomicAdd(&cell_counts[cell], 1u);
}
