// Beyond the seed (its open problem): the force of the water's pressure on the wheel. The
// wheel particle i takes from each fluid particle j within re the symmetric (conservative)
// form of eq. 9, J_i = dt V d / n0 sum_j (P_i + P_j) (r_i - r_j) / r^2 w(r), with the wheel
// particle's pressure extrapolated from the water as for a wall in SPH (Adami et al. 2012):
// P_i = sum_j (P_j + rho g . (r_i - r_j)) w / sum_j w, which is also the pressure the
// water then feels from the wheel in step 6. Over a flat surface under still water this is
// the weight of the column above it (docs/WHEEL.md). Its torque about the axle turns the
// wheel in the next step. Runs after step 5, before step 6.

@group(1) @binding(0) var<storage, read> position: array<vec4<f32>>;
@group(1) @binding(1) var<storage, read_write> velocity: array<vec4<f32>>;
// Collision torques [0, count), pressure torques [count, 2 count).
@group(1) @binding(2) var<storage, read_write> wheel_torque: array<f32>;
@group(1) @binding(3) var<storage, read> id: array<u32>;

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
    let box = search_box(p.xyz, scene.re_gradient);
    let reach2 = scene.re_gradient * scene.re_gradient;
    // sum x w / r^2, sum P_j x w / r^2, sum (P_j + rho g . x) w, sum w; x = r_i - r_j.
    var weighted = vec3<f32>(0.0);
    var weighted_pressure = vec3<f32>(0.0);
    var extrapolated = 0.0;
    var weights = 0.0;
    for (var z = box.lo.z; z <= box.hi.z; z++) {
        for (var y = box.lo.y; y <= box.hi.y; y++) {
            let moving = row_span(box, y, z, 0u);
            for (var j = moving.x; j < moving.y; j++) {
                let q = position[j];
                let x = p.xyz - q.xyz;
                let r2 = dot(x, x);
                if kind_of(q) == FLUID && r2 < reach2 && r2 > 0.0 {
                    let w = gradient_weight(sqrt(r2));
                    weighted += x * (w / r2);
                    weighted_pressure += velocity[j].w * x * (w / r2);
                    extrapolated += (velocity[j].w + scene.density * dot(scene.gravity, x)) * w;
                    weights += w;
                }
            }
        }
    }
    let pressure = select(0.0, max(extrapolated / weights, 0.0), weights > 0.0);
    velocity[i].w = pressure;
    let impulse = (pressure * weighted + weighted_pressure) * scene.dt * scene.fluid_mass / scene.density * 3.0 / scene.n0_gradient;
    let arm = p.xyz - scene.wheel_centre;
    wheel_torque[scene.wheel_count + id[i] - scene.wheel_first] = dot(cross(arm, impulse), scene.wheel_axis);
}
