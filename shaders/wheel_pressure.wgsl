// Beyond the seed (its open problem): the pressure of the water on the wheel. A fluid
// particle j near wheel particle i is pushed by du_j = -dt / rho d / n0 (P_i - Pmin_j)
// (r_i - r_j) / r^2 w(r) (eq. 9); the wheel particle takes the opposite impulse,
// J_i = -sum_j m du_j, so that momentum is conserved pair by pair. Its torque about the
// axle turns the wheel in the next step. Runs after the gradient, before positions move.

@group(0) @binding(2) var<storage, read> position: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> velocity: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> id: array<u32>;
@group(0) @binding(5) var<storage, read> minimum_pressure: array<f32>;
// Collision torques [0, count), pressure torques [count, 2 count).
@group(0) @binding(6) var<storage, read_write> wheel_torque: array<f32>;

@compute @workgroup_size(128)
fn wheel_pressure(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= scene.dynamic_count {
        return;
    }
    let p = position[i];
    if kind_of(p) != WHEEL {
        return;
    }
    let pressure = velocity[i].w;
    let box = search_box(p.xyz, scene.re_gradient);
    let reach2 = scene.re_gradient * scene.re_gradient;
    var impulse = vec3<f32>(0.0);
    for (var z = box.lo.z; z <= box.hi.z; z++) {
        for (var y = box.lo.y; y <= box.hi.y; y++) {
            let moving = row_span(box, y, z, 0u);
            for (var j = moving.x; j < moving.y; j++) {
                let q = position[j];
                let x = p.xyz - q.xyz;
                let r2 = dot(x, x);
                if kind_of(q) == FLUID && r2 < reach2 && r2 > 0.0 {
                    impulse += (pressure - minimum_pressure[j]) * x * (gradient_weight(sqrt(r2)) / r2);
                }
            }
        }
    }
    impulse *= scene.dt * scene.fluid_mass / scene.density * 3.0 / scene.n0_gradient;
    let arm = p.xyz - scene.wheel_centre;
    wheel_torque[scene.wheel_count + id[i] - scene.wheel_first] = dot(cross(arm, impulse), scene.wheel_axis);
}
