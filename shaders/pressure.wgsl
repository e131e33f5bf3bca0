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
// slots of `neighbours`), so that the wheel's pressure need not search. With FLOOR_WEIGHT
// it then gathers its vertical support over its list (`vertical_support`).
// A thread sums for two particles, neighbours in the cells' order whose searches share most
// of their candidates, and loads each candidate once for both (docs/PERFORMANCE.md, "Stop
// 35": lavapipe loads lane by lane, so the loads were most of the pass).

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
// `physics.wall_weight = "floor"` (walls that are fields): each fluid particle's vertical
// support s_i for step 6, in its list's last slot (`support_slot`).
override FLOOR_WEIGHT: bool = false;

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

// One of a thread's two particles: its sums and counts so far. It sums if it is fluid, or
// wheel when WHEEL_DENSITY; one that does not (the wheel under the pressure coupling, an
// inactive particle) only rides along with its partner. Only a fluid particle lists.
struct Summed {
    i: u32,
    at: vec3<f32>,
    sums: bool,
    fluid: bool,
    n: f32,
    listed: u32,
    wheels: u32,
}

fn summed(i: u32) -> Summed {
    let p = position[i];
    let kind = kind_of(p);
    let sums = kind == FLUID || (kind == WHEEL && WHEEL_DENSITY);
    return Summed(i, p.xyz, sums, kind == FLUID, 0.0, 0u, 0u);
}

// Moving particle at q (w: its kind): its share of eq. 4, and whether it lies within
// re_gradient (the particle itself too: `list_near` drops it), counting the wheel's.
fn add_moving(s: ptr<function, Summed>, q: vec4<f32>) -> bool {
    let x = q.xyz - (*s).at;
    let r2 = dot(x, x);
    if r2 < scene.re_density * scene.re_density && r2 > 0.0 {
        (*s).n += density_weight(sqrt(r2));
    }
    let near = r2 < scene.re_gradient * scene.re_gradient;
    if !WHEEL_DENSITY {
        (*s).wheels += u32((*s).fluid && near && r2 > 0.0 && kind_of(q) == WHEEL);
    }
    return near;
}

// The candidates first + k for each bit k of `near` but the particle itself, in order, into
// a fluid particle's list: a store per neighbour, not per candidate (lavapipe stores lane by
// lane; docs/PERFORMANCE.md, "Stop 36"). Past LISTED_MOST they go to the last slot, which
// no pass reads as a neighbour (`support_slot`).
fn list_near(s: ptr<function, Summed>, first: u32, near: u32) {
    var left = marks_of_others(select(0u, near, (*s).fluid), (*s).i, first);
    while left != 0u {
        let k = firstTrailingBit(left);
        left &= left - 1u;
        (*s).listed++;
        neighbours[list_slot((*s).i, min((*s).listed, LISTED_MOST + 1u))] = first + k;
    }
}

// The wall particles of row (y, z) of the search b: their share of eq. 4, and for a fluid
// particle their marks and their places in its list.
fn add_walls(s: ptr<function, Summed>, b: SearchBox, y: i32, z: i32) {
    if !(*s).sums {
        return;
    }
    let reach2 = scene.re_density * scene.re_density;
    let walls = row_span(b, y, z, 1u);
    for (var j = walls.x; j < walls.y; j++) {
        let x = wall_position[j].xyz - (*s).at;
        let r2 = dot(x, x);
        if r2 < reach2 && r2 > 0.0 {
            (*s).n += density_weight(sqrt(r2));
            if (*s).fluid {
                atomicStore(&near_fluid[j], 1u);
                if r2 < scene.re_gradient * scene.re_gradient {
                    (*s).listed++;
                    if (*s).listed <= LISTED_MOST {
                        neighbours[list_slot((*s).i, (*s).listed)] = j | WALL_BIT;
                    }
                }
            }
        }
    }
}

// The cells of a row that either of two searches crosses (x0 > x1: none).
fn either_cells(a: vec2<i32>, b: vec2<i32>) -> vec2<i32> {
    if a.x > a.y {
        return b;
    }
    if b.x > b.y {
        return a;
    }
    return vec2<i32>(min(a.x, b.x), max(a.y, b.y));
}

// With FLOOR_WEIGHT: how much of fluid particle i's vertical neighbourhood its moving
// neighbours hold. Near a side wall the wall's sites fill the rest, but there they carry no
// weight (walls/field.rs), so step 6 counts the fluid pairs' vertical terms for the whole:
// s_i = (m_w + m_f) / m_f, with m_f = sum_j (g^ . x)^2 w / r^2 over the moving j within
// re_gradient and m_w (`side_moment`) the side walls' share of the same sum (m_f at least a
// quarter of the two; s_i = 1 away from the side walls). Step 6 uses P_i s_i + P_j s_j,
// equal and opposite on i and j. The neighbours are i's list (the grid when it overflowed).
fn vertical_support(i: u32, at: vec3<f32>, listed: u32, side_moment: f32) -> f32 {
    if side_moment <= 0.0 {
        return 1.0;
    }
    let own = moving_vertical_moment(i, at, listed);
    let whole = side_moment + own;
    return whole / max(own, 0.25 * whole);
}

fn vertical_moment(p: vec3<f32>, j: u32) -> f32 {
    let x = position[j].xyz - p;
    let r2 = dot(x, x);
    if r2 >= scene.re_gradient * scene.re_gradient || r2 <= 0.0 {
        return 0.0;
    }
    let up = dot(x, normalize(scene.gravity));
    return up * up * gradient_weight(sqrt(r2)) / r2;
}

fn moving_vertical_moment(i: u32, p: vec3<f32>, listed: u32) -> f32 {
    var moment = 0.0;
    if listed <= LISTED_MOST {
        for (var k = 1u; k <= listed; k++) {
            moment += vertical_moment(p, neighbours[list_slot(i, k)]);
        }
        return moment;
    }
    let box = search_box(p, scene.re_gradient);
    for (var z = box.lo.z; z <= box.hi.z; z++) {
        for (var y = box.lo.y; y <= box.hi.y; y++) {
            let moving = row_span(box, y, z, 0u);
            for (var j = moving.x; j < moving.y; j++) {
                moment += vertical_moment(p, j);
            }
        }
    }
    return moment;
}

// The sums done: the list's count, the walls' field, n and eq. 8, and with FLOOR_WEIGHT
// the vertical support.
fn finish(s: Summed) {
    if !s.sums {
        return;
    }
    if s.fluid {
        // More than LISTED_MOST neighbours: step 6 searches the grid instead.
        neighbours[list_slot(s.i, 0u)] = s.listed;
        if !WHEEL_DENSITY {
            list_at_wheels(s.i, s.at, s.listed, s.wheels);
        }
    }
    var n = s.n;
    if !WALL_PARTICLES {
        let supported = FLOOR_WEIGHT && s.fluid;
        let walls = wall_sums(s.at, supported);
        n = density_with_walls(n, walls.density);
        if supported {
            let support = vertical_support(s.i, s.at, s.listed, walls.side_moment);
            neighbours[support_slot(s.i)] = bitcast<u32>(support);
        }
    }
    number_density[s.i] = n;
    velocity[s.i].w = pressure_of(n);
}

// Thread t sums for particles 2t and 2t + 1 (2t twice when it is the last). Each candidate
// of either search is offered to both; one outside a particle's own search lies beyond re
// and adds nothing, so each particle's sums and list are those of its own search, in the
// same order.
@compute @workgroup_size(PARTICLE_WORKGROUP)
fn moving_pressure(@builtin(global_invocation_id) gid: vec3<u32>) {
    let first = 2u * gid.x;
    if first >= scene.dynamic_count {
        return;
    }
    var a = summed(first);
    var b = summed(min(first + 1u, scene.dynamic_count - 1u));
    if !a.sums && !b.sums {
        return;
    }
    let box_a = search_box(select(b.at, a.at, a.sums), scene.re_density);
    let box_b = search_box(select(a.at, b.at, b.sums), scene.re_density);
    let lo = min(box_a.lo, box_b.lo);
    let hi = max(box_a.hi, box_b.hi);
    for (var z = lo.z; z <= hi.z; z++) {
        for (var y = lo.y; y <= hi.y; y++) {
            let cells = either_cells(row_cells(box_a, y, z), row_cells(box_b, y, z));
            let moving = row_range(y, z, cells, 0u);
            // In runs of 32 candidates, each particle's neighbours marked by a bit.
            for (var first = moving.x; first < moving.y; first += 32u) {
                var near_a = 0u;
                var near_b = 0u;
                let last = min(first + 32u, moving.y);
                for (var j = first; j < last; j++) {
                    let q = position[j];
                    let bit = 1u << (j - first);
                    near_a |= select(0u, bit, add_moving(&a, q));
                    near_b |= select(0u, bit, add_moving(&b, q));
                }
                list_near(&a, first, near_a);
                list_near(&b, first, near_b);
            }
            if WALL_PARTICLES {
                add_walls(&a, box_a, y, z);
                add_walls(&b, box_b, y, z);
            }
        }
    }
    finish(a);
    if b.i != a.i {
        finish(b);
    }
}
