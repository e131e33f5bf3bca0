// Neighbour grid, last part: after the scan, the workgroups that cover the active particles
// (fluid and wheel), which the sort put before the tail cells; the passes of the rest of the
// step dispatch that many, and the drawing draws that many, so that inactive particles cost
// nothing there.

@group(1) @binding(0) var<storage, read_write> active_dispatch: array<u32>;
// The draw of the particles: four vertices (a quad) for each active one.
@group(1) @binding(1) var<storage, read_write> active_draw: array<u32>;

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn active_workgroups(@builtin(global_invocation_id) gid: vec3<u32>) {
    if gid.x != 0u {
        return;
    }
    let count = cell_start[scene.cell_count];
    active_dispatch[0] = max(1u, (count + PARTICLE_WORKGROUP - 1u) / PARTICLE_WORKGROUP);
    active_dispatch[1] = 1u;
    active_dispatch[2] = 1u;
    active_draw[0] = 4u;
    active_draw[1] = count;
    active_draw[2] = 0u;
    active_draw[3] = 0u;
}
