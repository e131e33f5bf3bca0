// Beyond the seed (its open problem): the force of the water's pressure on the wheel. The
// wheel particle i takes from each fluid particle j within re the symmetric (conservative)
// form of eq. 9, J_i = dt V d / n0 sum_j (P_i + P_j) (r_i - r_j) / r^2 w(r) (with
// COMPRESSIBLE each side's P / q^2, `pair_pressure`, as in step 6), with the wheel
// particle's pressure extrapolated from the water as for a wall in SPH (Adami et al. 2012):
// P_i = sum_j (P_j + rho g . (r_i - r_j)) w / sum_j w, which is also the pressure the
// water then feels from the wheel in step 6. Over a flat surface under still water this is
// the weight of the column above it (docs/WHEEL.md). Its torque about the axle turns the
// wheel in the next step. Runs after step 5, before step 6. The fluid j within re are those
// step 5 listed for the particle (sorted here into the order of a search, so the sums are
// the same to the bit), or found by a search when there were more than WHEEL_SLOTS.

@group(1) @binding(0) var<storage, read> position: array<vec4<f32>>;
@group(1) @binding(1) var<storage, read_write> velocity: array<vec4<f32>>;
// Collision torques [0, dynamic_count) (collision.wgsl), then pressure torques, one per
// wheel particle.
@group(1) @binding(2) var<storage, read_write> wheel_torque: array<f32>;
@group(1) @binding(3) var<storage, read> id: array<u32>;
// Wall marks, then per moving particle the count of its list (buffers.rs).
@group(1) @binding(4) var<storage, read_write> near_fluid: array<atomic<u32>>;
// The wheel particle's list of fluid: the first WHEEL_SLOTS of its slots (pressure.wgsl).
@group(1) @binding(5) var<storage, read> neighbours: array<u32>;

// sum x w / r^2, sum P_j x w / r^2, sum (P_j + rho g . x) w, sum w; x = r_i - r_j.
struct WheelSums {
    weighted: vec3<f32>,
    weighted_pressure: vec3<f32>,
    extrapolated: f32,
    weights: f32,
}

fn add_fluid(sums: ptr<function, WheelSums>, r: vec3<f32>, j: u32) {
    let q = position[j];
    let x = r - q.xyz;
    let r2 = dot(x, x);
    if kind_of(q) == FLUID && r2 < scene.re_gradient * scene.re_gradient && r2 > 0.0 {
        let w = gradient_weight(sqrt(r2));
        (*sums).weighted += x * (w / r2);
        (*sums).weighted_pressure += pair_pressure(velocity[j].w) * x * (w / r2);
        (*sums).extrapolated += (velocity[j].w + scene.density * dot(scene.gravity, x)) * w;
        (*sums).weights += w;
    }
}

// The fluid of particle i's list in increasing index, the order of a search's rows: each
// the smallest of the list past the one before (no array to sort into: lavapipe pays for
// stores under a branch, not for the loads).
fn add_listed(sums: ptr<function, WheelSums>, r: vec3<f32>, i: u32, count: u32) {
    var last = 0u;
    for (var k = 0u; k < count; k++) {
        var next = 0xffffffffu;
        for (var m = 0u; m < count; m++) {
            let j = neighbours[list_slot(i, m)];
            next = select(next, min(next, j), k == 0u || j > last);
        }
        add_fluid(sums, r, next);
        last = next;
    }
}

fn add_searched(sums: ptr<function, WheelSums>, r: vec3<f32>) {
    let box = search_box(r, scene.re_gradient);
    for (var z = box.lo.z; z <= box.hi.z; z++) {
        for (var y = box.lo.y; y <= box.hi.y; y++) {
            let moving = row_span(box, y, z, 0u);
            for (var j = moving.x; j < moving.y; j++) {
                add_fluid(sums, r, j);
            }
        }
    }
}

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn wheel_pressure(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= scene.dynamic_count {
        return;
    }
    let p = position[i];
    if kind_of(p) != WHEEL {
        return;
    }
    let count = atomicLoad(&near_fluid[scene.wall_count + i]);
    var sums = WheelSums(vec3<f32>(0.0), vec3<f32>(0.0), 0.0, 0.0);
    if count <= WHEEL_SLOTS {
        add_listed(&sums, p.xyz, i, count);
    } else {
        add_searched(&sums, p.xyz);
    }
    let pressure = select(0.0, max(sums.extrapolated / sums.weights, 0.0), sums.weights > 0.0);
    velocity[i].w = pressure;
    let impulse = (pair_pressure(pressure) * sums.weighted + sums.weighted_pressure) * scene.dt * scene.fluid_mass / scene.density * 3.0 / scene.n0_gradient;
    let arm = p.xyz - scene.wheel_centre;
    wheel_torque[scene.dynamic_count + id[i] - scene.wheel_first] = dot(cross(arm, impulse), scene.wheel_axis);
}
