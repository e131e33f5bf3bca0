// Neighbour grid, last part: after the scan, the workgroups that cover the active particles
// (fluid and wheel), which the sort put before the tail cells; the passes of the rest of the
// step dispatch that many, so that inactive particles cost nothing there.

@group(1) @binding(0) var<storage, read_write> active_dispatch: array<u32>;

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn active_workgroups(@builtin(global_invocation_id) gid: vec3<u32>) {
    if gid.x != 0u {
        return;
    }
    let count = cell_start[scene.cell_count];
    active_dispatch[0] = max(1u, (count + PARTICLE_WORKGROUP - 1u) / PARTICLE_WORKGROUP);
    active_dispatch[1] = 1u;
    active_dispatch[2] = 1u;
}
