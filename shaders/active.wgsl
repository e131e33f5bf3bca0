// Once a frame, after its steps: the draw of the active particles (fluid and wheel), which
// the last sort put before the tail cells, so that inactive particles cost the drawing
// nothing.

// Four vertices (a quad) for each active particle.
@group(1) @binding(0) var<storage, read_write> active_draw: array<u32>;

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn active_draw_count(@builtin(global_invocation_id) gid: vec3<u32>) {
    if gid.x != 0u {
        return;
    }
    active_draw[0] = 4u;
    active_draw[1] = cell_start[scene.cell_count];
    active_draw[2] = 0u;
    active_draw[3] = 0u;
}
