// Step 3: collision. Pairs closer than the collision distance that approach each other
// exchange momentum along the line of centres with restitution e; every du is computed from
// the old velocities and applied at once (into the scratch buffer). The wheel's particles
// do not search: each fluid particle keeps the angular impulse about the axle that its
// collisions with them gave the wheel (the reaction of its du, -m_f du of each pair), for
// step 4 (eq. 12). The positions are those the grid was just built from, so the search
// needs no margin for motion.

@group(1) @binding(0) var<storage, read> position: array<vec4<f32>>;
@group(1) @binding(1) var<storage, read> velocity: array<vec4<f32>>;
@group(1) @binding(2) var<storage, read_write> scratch: array<vec4<f32>>;
// With a wheel: per particle in this step's order, the angular impulse its collisions gave
// the wheel (0 but for fluid); then the wheel's pressure torques (wheel_pressure.wgsl).
@group(1) @binding(3) var<storage, read_write> wheel_torque: array<f32>;
@group(1) @binding(4) var<storage, read> wall_position: array<vec4<f32>>;

fn collision_impulse(ri: vec3<f32>, ui: vec3<f32>, mi: f32, rj: vec3<f32>, uj: vec3<f32>, mj: f32) -> vec3<f32> {
    let x = rj - ri;
    let d2 = dot(x, x);
    if d2 >= scene.collision_distance * scene.collision_distance || d2 == 0.0 {
        return vec3<f32>(0.0);
    }
    let normal = x * inverseSqrt(d2);
    let approach = dot(ui - uj, normal);
    if approach <= 0.0 {
        return vec3<f32>(0.0);
    }
    return -(1.0 + scene.restitution) * mj / (mi + mj) * approach * normal;
}

// The wall sites within the collision distance (the cubes of at most two sites along each
// axis), as wall particles at rest of the fluid's mass (scenario/packing.rs
// `for_each_site_near`).
fn wall_collisions(r: vec3<f32>, u: vec3<f32>) -> vec3<f32> {
    let x = r * scene.inverse_spacing;
    let reach = scene.collision_distance * scene.inverse_spacing;
    let side = scene.lattice_side;
    let first = scene.lattice_first;
    let spread = select(0.0, 0.5, LATTICE_SITES > 1u);
    let lo = ceil((x - reach) / side - first - spread);
    var hi = floor((x + reach) / side - first);
    // No site within reach of a particle whose reach lies inside the tank's inner box: its
    // loops are left empty (lavapipe runs a loop's body only while a lane is in it).
    let n = scene.tank_interior;
    if all(x - reach >= vec3<f32>(0.0)) && x.x + reach <= n.x && x.z + reach <= n.z {
        hi.z = lo.z - 1.0;
    }
    var du = vec3<f32>(0.0);
    for (var k = lo.z; k <= hi.z; k += 1.0) {
        for (var j = lo.y; j <= hi.y; j += 1.0) {
            for (var i = lo.x; i <= hi.x; i += 1.0) {
                for (var b = 0u; b < LATTICE_SITES; b++) {
                    let site = (vec3<f32>(i, j, k) + LATTICE_BASIS[b] + first) * side;
                    if is_wall_site(site) {
                        let centre = site / scene.inverse_spacing;
                        du += collision_impulse(r, u, scene.fluid_mass, centre, vec3<f32>(0.0), scene.fluid_mass);
                    }
                }
            }
        }
    }
    return du;
}

// The partners among candidates [first, last) (at most 32): a bit marks each one within the
// collision distance, and only the marked ones read a velocity. lavapipe runs a per-lane
// branch's body for every lane, so testing first and looping over the marks after makes the
// many candidates that are not partners cost a load and a compare (docs/PERFORMANCE.md,
// "Stop 37"). Adds each pair's du, and to `torque` the angular impulse it gave the wheel
// (-m_f du of a pair with a wheel particle).
fn collide_run(i: u32, ri: vec3<f32>, ui: vec3<f32>, first: u32, last: u32, du: ptr<function, vec3<f32>>, torque: ptr<function, f32>) {
    let reach2 = scene.collision_distance * scene.collision_distance;
    var marks = 0u;
    for (var j = first; j < last; j++) {
        let x = position[j].xyz - ri;
        marks |= select(0u, 1u << (j - first), dot(x, x) < reach2);
    }
    var near = marks_of_others(marks, i, first);
    let mi = scene.fluid_mass;
    while near != 0u {
        let j = first + firstTrailingBit(near);
        near &= near - 1u;
        let q = position[j];
        let wheel = kind_of(q) == WHEEL;
        let pair = collision_impulse(ri, ui, mi, q.xyz, velocity[j].xyz, select(mi, scene.wheel_mass, wheel));
        *du += pair;
        *torque -= select(0.0, dot(cross(q.xyz - scene.wheel_centre, mi * pair), scene.wheel_axis), wheel);
    }
}

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn collide(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= scene.dynamic_count {
        return;
    }
    let p = position[i];
    let u = velocity[i];
    let has_wheel = scene.wheel_count > 0u;
    if kind_of(p) != FLUID {
        scratch[i] = p;
        scratch[scene.dynamic_count + i] = u;
        if has_wheel {
            wheel_torque[i] = 0.0;
        }
        return;
    }
    let mi = scene.fluid_mass;
    var du = vec3<f32>(0.0);
    var torque = 0.0;
    let box = search_box_at_grid(p.xyz, scene.collision_distance);
    for (var z = box.lo.z; z <= box.hi.z; z++) {
        for (var y = box.lo.y; y <= box.hi.y; y++) {
            let moving = row_span(box, y, z, 0u);
            for (var first = moving.x; first < moving.y; first += 32u) {
                collide_run(i, p.xyz, u.xyz, first, min(first + 32u, moving.y), &du, &torque);
            }
            if WALL_PARTICLES {
                let walls = row_span(box, y, z, 1u);
                for (var j = walls.x; j < walls.y; j++) {
                    du += collision_impulse(p.xyz, u.xyz, mi, wall_position[j].xyz, vec3<f32>(0.0), mi);
                }
            }
        }
    }
    if !WALL_PARTICLES {
        du += wall_collisions(p.xyz, u.xyz);
    }
    scratch[i] = vec4<f32>(p.xyz + scene.dt * du, p.w);
    scratch[scene.dynamic_count + i] = vec4<f32>(u.xyz + du, u.w);
    if has_wheel {
        wheel_torque[i] = torque;
    }
}
