// Step 5: temporary number density n* (eq. 4) and the explicit pressure (eq. 8),
// P = c^2 rho0 / n0 (n* - n0), negative values clamped to zero, of the fluid (and of the
// wheel when its pressure comes from its own number density, WHEEL_DENSITY). The pressure
// of a moving particle is kept in velocity.w.
// The walls add their share: wall particles, which the fluid particles mark while summing
// so that only those get a pressure (`wall_pressure.wgsl`), or the walls' field n_w.
// While summing, each fluid particle also lists its neighbours within the gradient's radius
// for step 6 (`neighbours`: a count, then the indices; walls flagged by WALL_BIT). After
// the search, under the pressure coupling, it adds itself to the list of each wheel
// particle within that radius (counted in `near_fluid`, listed in the wheel particle's
// slots of `neighbours`), so that the wheel's pressure need not search.

@group(1) @binding(0) var<storage, read> position: array<vec4<f32>>;
@group(1) @binding(1) var<storage, read_write> velocity: array<vec4<f32>>;
@group(1) @binding(2) var<storage, read_write> number_density: array<f32>;
// Wall marks, then per moving particle the count of its list of fluid (buffers.rs).
@group(1) @binding(3) var<storage, read_write> near_fluid: array<atomic<u32>>;
@group(1) @binding(4) var<storage, read_write> neighbours: array<u32>;
@group(1) @binding(5) var<storage, read> wall_position: array<vec4<f32>>;

// The wheel's own number density is summed only when its pressure comes from it (the
// seed's impulse coupling); the pressure coupling extrapolates it from the water listed here.
override WHEEL_DENSITY: bool = true;

// Fluid particle i is within re_gradient of wheel particle j: i joins j's list, which lies
// in j's own slots of `neighbours` (a wheel particle lists none of its own here), after the
// count the atomic keeps. The order of the atomics varies; the wheel's pressure sorts its
// list.
fn list_at_wheel(j: u32, i: u32) {
    let slot = atomicAdd(&near_fluid[scene.wall_count + j], 1u);
    if slot < WHEEL_SLOTS {
        neighbours[list_slot(j, slot)] = i;
    }
}

// Fluid particle i joins the list of each of the `wheels` wheel particles within
// re_gradient: those of its own list (after the search, so that the atomics run for its
// listed neighbours rather than for every candidate: lavapipe runs a branch's body for
// every candidate), read up to the last of them (none read without one), or, when its list
// overflowed, those a search finds.
fn list_at_wheels(i: u32, r: vec3<f32>, listed: u32, wheels: u32) {
    if listed <= LISTED_MOST {
        var found = 0u;
        for (var k = 1u; k <= listed && found < wheels; k++) {
            let j = neighbours[list_slot(i, k)];
            if (j & WALL_BIT) == 0u && kind_of(position[j]) == WHEEL {
                list_at_wheel(j, i);
                found++;
            }
        }
        return;
    }
    let box = search_box(r, scene.re_gradient);
    let gradient2 = scene.re_gradient * scene.re_gradient;
    for (var z = box.lo.z; z <= box.hi.z; z++) {
        for (var y = box.lo.y; y <= box.hi.y; y++) {
            let moving = row_span(box, y, z, 0u);
            for (var j = moving.x; j < moving.y; j++) {
                let q = position[j];
                let x = q.xyz - r;
                let r2 = dot(x, x);
                if kind_of(q) == WHEEL && r2 < gradient2 && r2 > 0.0 {
                    list_at_wheel(j, i);
                }
            }
        }
    }
}

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn moving_pressure(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= scene.dynamic_count {
        return;
    }
    let p = position[i];
    let kind = kind_of(p);
    if kind == INACTIVE || (kind == WHEEL && !WHEEL_DENSITY) {
        return;
    }
    let fluid = kind == FLUID;
    let box = search_box(p.xyz, scene.re_density);
    let reach2 = scene.re_density * scene.re_density;
    let gradient2 = scene.re_gradient * scene.re_gradient;
    var listed = 0u;
    var wheels = 0u;
    var n = 0.0;
    for (var z = box.lo.z; z <= box.hi.z; z++) {
        for (var y = box.lo.y; y <= box.hi.y; y++) {
            let moving = row_span(box, y, z, 0u);
            for (var j = moving.x; j < moving.y; j++) {
                let q = position[j];
                let x = q.xyz - p.xyz;
                let r2 = dot(x, x);
                if r2 < reach2 && r2 > 0.0 {
                    n += density_weight(sqrt(r2));
                }
                // Stored whether listed or not (LISTED_MOST): lavapipe pays more for a store
                // under a branch than for one without. A wheel particle that sums its number
                // density (WHEEL_DENSITY) lists nothing, and its own slots are not read then.
                neighbours[list_slot(i, min(listed + 1u, LISTED_MOST + 1u))] = j;
                let near = fluid && r2 < gradient2 && r2 > 0.0;
                listed += u32(near);
                wheels += u32(near && kind_of(q) == WHEEL);
            }
            if !WALL_PARTICLES {
                continue;
            }
            let walls = row_span(box, y, z, 1u);
            for (var j = walls.x; j < walls.y; j++) {
                let x = wall_position[j].xyz - p.xyz;
                let r2 = dot(x, x);
                if r2 < reach2 && r2 > 0.0 {
                    n += density_weight(sqrt(r2));
                    if fluid {
                        atomicStore(&near_fluid[j], 1u);
                        if r2 < gradient2 {
                            listed++;
                            if listed <= LISTED_MOST {
                                neighbours[list_slot(i, listed)] = j | WALL_BIT;
                            }
                        }
                    }
                }
            }
        }
    }
    if fluid {
        // More than LISTED_MOST neighbours: step 6 searches the grid instead.
        neighbours[list_slot(i, 0u)] = listed;
        if !WHEEL_DENSITY {
            list_at_wheels(i, p.xyz, listed, wheels);
        }
    }
    if !WALL_PARTICLES {
        n = density_with_walls(n, wall_sums(p.xyz, false).density);
    }
    number_density[i] = n;
    velocity[i].w = pressure_of(n);
}
