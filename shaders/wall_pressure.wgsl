// Step 5 for the seed's wall particles: a wall particle's pressure (eq. 8), only for those
// a fluid particle marked while summing its number density (`pressure.wgsl`). Walls never
// move, so the part of a wall particle's number density that comes from other walls is
// summed once (`wall_base_density`, wall_state.x); wall_state.y is its pressure.

@group(1) @binding(0) var<storage, read> position: array<vec4<f32>>;
@group(1) @binding(1) var<storage, read_write> wall_state: array<vec2<f32>>;
// Wall marks first (buffers.rs `near_fluid`).
@group(1) @binding(2) var<storage, read_write> near_fluid: array<atomic<u32>>;
@group(1) @binding(3) var<storage, read> wall_position: array<vec4<f32>>;

// Sum of w over the moving particles near r (a particle at r itself has r = 0 and weighs
// nothing).
fn moving_density(r: vec3<f32>) -> f32 {
    let box = search_box(r, scene.re_density);
    let reach2 = scene.re_density * scene.re_density;
    var n = 0.0;
    for (var z = box.lo.z; z <= box.hi.z; z++) {
        for (var y = box.lo.y; y <= box.hi.y; y++) {
            let moving = row_span(box, y, z, 0u);
            for (var j = moving.x; j < moving.y; j++) {
                // Inactive particles sit in the tail cell, outside every search box.
                let x = position[j].xyz - r;
                let r2 = dot(x, x);
                if r2 < reach2 && r2 > 0.0 {
                    n += density_weight(sqrt(r2));
                }
            }
        }
    }
    return n;
}

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn wall_pressures(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= scene.wall_count {
        return;
    }
    if atomicLoad(&near_fluid[i]) == 0u {
        wall_state[i].y = 0.0;
        return;
    }
    atomicStore(&near_fluid[i], 0u);
    let n = wall_state[i].x + moving_density(wall_position[i].xyz);
    wall_state[i].y = pressure_of(n);
}

// Once, at start-up: the walls' own part of their number density.
@compute @workgroup_size(PARTICLE_WORKGROUP)
fn wall_base_density(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= scene.wall_count {
        return;
    }
    let r = wall_position[i].xyz;
    let box = search_box(r, scene.re_density);
    let reach2 = scene.re_density * scene.re_density;
    var n = 0.0;
    for (var z = box.lo.z; z <= box.hi.z; z++) {
        for (var y = box.lo.y; y <= box.hi.y; y++) {
            let walls = row_span(box, y, z, 1u);
            for (var j = walls.x; j < walls.y; j++) {
                let x = wall_position[j].xyz - r;
                let r2 = dot(x, x);
                if r2 < reach2 && r2 > 0.0 {
                    n += density_weight(sqrt(r2));
                }
            }
        }
    }
    wall_state[i] = vec2<f32>(n, 0.0);
}
