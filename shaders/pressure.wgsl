// Step 5: temporary number density n* (eq. 4) and the explicit pressure (eq. 8),
// P = c^2 rho0 / n0 (n* - n0), negative values clamped to zero. The pressure of a moving
// particle is kept in velocity.w.
// Walls never move, so the part of a wall particle's number density that comes from other
// walls is summed once (`wall_base_density`, wall_state.x). A wall particle has pressure
// (wall_state.y) only if a fluid particle is within re: the fluid particles mark those walls
// while they sum their own number density.
// While summing, each fluid particle also lists its neighbours within the gradient's radius
// for step 6 (`neighbours`: a count, then the indices; walls flagged by WALL_BIT).

@group(1) @binding(0) var<storage, read> position: array<vec4<f32>>;
@group(1) @binding(1) var<storage, read_write> velocity: array<vec4<f32>>;
@group(1) @binding(2) var<storage, read_write> number_density: array<f32>;
@group(1) @binding(3) var<storage, read_write> wall_state: array<vec2<f32>>;
@group(1) @binding(4) var<storage, read_write> wall_near_fluid: array<atomic<u32>>;
@group(1) @binding(5) var<storage, read_write> neighbours: array<u32>;
@group(1) @binding(6) var<storage, read> wall_position: array<vec4<f32>>;

fn pressure_of(n: f32) -> f32 {
    let c2 = scene.sound_speed * scene.sound_speed;
    return max(0.0, c2 * scene.density / scene.n0_density * (n - scene.n0_density));
}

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
fn moving_pressure(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= scene.dynamic_count {
        return;
    }
    let p = position[i];
    let kind = kind_of(p);
    if kind == INACTIVE {
        return;
    }
    let fluid = kind == FLUID;
    let box = search_box(p.xyz, scene.re_density);
    let reach2 = scene.re_density * scene.re_density;
    let gradient2 = scene.re_gradient * scene.re_gradient;
    let list = i * NEIGHBOUR_SLOTS;
    var listed = 0u;
    var n = 0.0;
    for (var z = box.lo.z; z <= box.hi.z; z++) {
        for (var y = box.lo.y; y <= box.hi.y; y++) {
            let moving = row_span(box, y, z, 0u);
            for (var j = moving.x; j < moving.y; j++) {
                let x = position[j].xyz - p.xyz;
                let r2 = dot(x, x);
                if r2 < reach2 && r2 > 0.0 {
                    n += density_weight(sqrt(r2));
                    if fluid && r2 < gradient2 {
                        listed++;
                        if listed < NEIGHBOUR_SLOTS {
                            neighbours[list + listed] = j;
                        }
                    }
                }
            }
            let walls = row_span(box, y, z, 1u);
            for (var j = walls.x; j < walls.y; j++) {
                let x = wall_position[j].xyz - p.xyz;
                let r2 = dot(x, x);
                if r2 < reach2 && r2 > 0.0 {
                    n += density_weight(sqrt(r2));
                    if fluid {
                        atomicStore(&wall_near_fluid[j], 1u);
                        if r2 < gradient2 {
                            listed++;
                            if listed < NEIGHBOUR_SLOTS {
                                neighbours[list + listed] = j | WALL_BIT;
                            }
                        }
                    }
                }
            }
        }
    }
    if fluid {
        // More than NEIGHBOUR_SLOTS - 1 neighbours: step 6 searches the grid instead.
        neighbours[list] = listed;
    }
    number_density[i] = n;
    velocity[i].w = pressure_of(n);
}

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn wall_pressures(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= scene.wall_count {
        return;
    }
    if atomicLoad(&wall_near_fluid[i]) == 0u {
        wall_state[i].y = 0.0;
        return;
    }
    atomicStore(&wall_near_fluid[i], 0u);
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
