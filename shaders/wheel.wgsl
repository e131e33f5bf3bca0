// Step 4: the wheel as a rigid body on a fixed axle (seed eqs. 10-12). `turn` sums the
// angular impulses of the collision step (and, with pressure coupling, those of the water's
// pressure in the previous step) in a fixed order (runs of particles, then the runs),
// applies bearing friction and the load, and advances omega and the angle; `place` puts
// every wheel particle at its rotated rest position with the rigid velocity.

const PI: f32 = 3.14159265358979;

// The collision torques of the active particles in this step's order [0, active), then the
// pressure torques of the wheel's particles [dynamic_count, dynamic_count + wheel_count).
@group(1) @binding(0) var<storage, read> wheel_torque: array<f32>;
@group(1) @binding(1) var<storage, read_write> wheel_state: WheelState;
@group(1) @binding(2) var<storage, read_write> position: array<vec4<f32>>;
@group(1) @binding(3) var<storage, read_write> velocity: array<vec4<f32>>;
@group(1) @binding(4) var<storage, read> wheel_rest: array<vec4<f32>>;
@group(1) @binding(5) var<storage, read> id: array<u32>;

var<workgroup> partial: array<vec2<f32>, REDUCTION_WORKGROUP>;

@compute @workgroup_size(REDUCTION_WORKGROUP)
fn turn(@builtin(local_invocation_id) lid: vec3<u32>) {
    // Each lane sums a run of consecutive particles, then the first lane the runs in order:
    // one barrier, a fixed order.
    let moving = cell_start[scene.cell_count];
    var sum = vec2<f32>(0.0);
    let run = (moving + REDUCTION_WORKGROUP - 1u) / REDUCTION_WORKGROUP;
    for (var k = lid.x * run; k < min((lid.x + 1u) * run, moving); k++) {
        sum.x += wheel_torque[k];
    }
    let wheel_run = (scene.wheel_count + REDUCTION_WORKGROUP - 1u) / REDUCTION_WORKGROUP;
    for (var k = lid.x * wheel_run; k < min((lid.x + 1u) * wheel_run, scene.wheel_count); k++) {
        sum.y += wheel_torque[scene.dynamic_count + k];
    }
    partial[lid.x] = sum;
    workgroupBarrier();
    if lid.x == 0u {
        var total = vec2<f32>(0.0);
        for (var lane = 0u; lane < REDUCTION_WORKGROUP; lane++) {
            total += partial[lane];
        }
        let impact = total.x;
        let pressure = total.y;
        var state = wheel_state;
        if scene.wheel_fixed == 0u {
            let omega = state.omega + (impact + pressure) / scene.wheel_inertia; // eq. 12
            let resisting = resisting_impulses(omega);
            state.omega = omega + (resisting.x + resisting.y) / scene.wheel_inertia;
            state.friction_impulse += resisting.x;
            state.load_impulse += resisting.y;
        }
        state.angle += state.omega * scene.dt;
        if state.angle >= PI {
            state.angle -= 2.0 * PI;
            state.turns += 1;
        } else if state.angle < -PI {
            state.angle += 2.0 * PI;
            state.turns -= 1;
        }
        state.impact_impulse += impact;
        state.pressure_impulse += pressure;
        wheel_state = state;
    }
}

// Friction and load angular impulses of a step, opposing omega; they may stop the wheel
// but never turn it backwards (as `wheel::resisting_impulses`).
fn resisting_impulses(omega: f32) -> vec2<f32> {
    let direction = sign(omega);
    let friction = -scene.wheel_friction * direction * scene.dt;
    let load = -(scene.wheel_load * direction + scene.wheel_load_coefficient * omega) * scene.dt;
    let stopping = scene.wheel_inertia * abs(omega);
    let total = abs(friction + load);
    if total > stopping {
        return vec2<f32>(friction, load) * (stopping / total);
    }
    return vec2<f32>(friction, load);
}

// Rodrigues' rotation of r about the unit axis by the angle.
fn rotate(r: vec3<f32>, axis: vec3<f32>, angle: f32) -> vec3<f32> {
    let c = cos(angle);
    let s = sin(angle);
    return r * c + cross(axis, r) * s + axis * dot(axis, r) * (1.0 - c);
}

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn place(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= scene.dynamic_count {
        return;
    }
    let p = position[i];
    if kind_of(p) != WHEEL {
        return;
    }
    let arm = rotate(wheel_rest[id[i] - scene.wheel_first].xyz, scene.wheel_axis, wheel_state.angle);
    position[i] = vec4<f32>(scene.wheel_centre + arm, p.w);
    velocity[i] = vec4<f32>(wheel_state.omega * cross(scene.wheel_axis, arm), velocity[i].w);
}
