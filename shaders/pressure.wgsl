// Step 5: temporary number density n* (eq. 4) and the explicit pressure (eq. 8),
// P = c^2 rho0 / n0 (n* - n0), negative values clamped to zero. The pressure of a moving
// particle is kept in velocity.w. Walls never move, so the part of a wall particle's number
// density that comes from other walls is summed once (`wall_base_density`); a wall particle
// with no fluid within re has no pressure.

@group(0) @binding(2) var<storage, read> position: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read_write> velocity: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> number_density: array<f32>;
@group(0) @binding(5) var<storage, read> wall_position: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> wall_pressure: array<f32>;
@group(0) @binding(7) var<storage, read_write> wall_density: array<f32>;

fn pressure_of(n: f32) -> f32 {
    let c2 = scene.sound_speed * scene.sound_speed;
    return max(0.0, c2 * scene.density / scene.n0_density * (n - scene.n0_density));
}

// Sum of w over the moving particles near r (a particle at r itself has r = 0 and weighs
// nothing); .y is 1 if any of them is fluid within re.
fn moving_density(r: vec3<f32>) -> vec2<f32> {
    let box = search_box(r, scene.re_density);
    let reach2 = scene.re_density * scene.re_density;
    var n = 0.0;
    var near_fluid = 0.0;
    for (var z = box.lo.z; z <= box.hi.z; z++) {
        for (var y = box.lo.y; y <= box.hi.y; y++) {
            let moving = row_span(box, y, z, 0u);
            for (var j = moving.x; j < moving.y; j++) {
                // Inactive particles sit in the tail cell, outside every search box.
                let q = position[j];
                let x = q.xyz - r;
                let r2 = dot(x, x);
                if r2 < reach2 && r2 > 0.0 {
                    n += density_weight(sqrt(r2));
                    if kind_of(q) == FLUID {
                        near_fluid = 1.0;
                    }
                }
            }
        }
    }
    return vec2<f32>(n, near_fluid);
}

// Sum of w over the wall particles near r.
fn wall_density_at(r: vec3<f32>) -> f32 {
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
    return n;
}

@compute @workgroup_size(128)
fn moving_pressure(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= scene.dynamic_count {
        return;
    }
    let p = position[i];
    if kind_of(p) == INACTIVE {
        return;
    }
    let n = moving_density(p.xyz).x + wall_density_at(p.xyz);
    number_density[i] = n;
    velocity[i].w = pressure_of(n);
}

@compute @workgroup_size(128)
fn wall_pressures(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= scene.wall_count {
        return;
    }
    let moving = moving_density(wall_position[i].xyz);
    wall_pressure[i] = select(0.0, pressure_of(wall_density[i] + moving.x), moving.y > 0.0);
}

// Once, at start-up.
@compute @workgroup_size(128)
fn wall_base_density(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i < scene.wall_count {
        wall_density[i] = wall_density_at(wall_position[i].xyz);
    }
}
