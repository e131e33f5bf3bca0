// Step 4: the wheel as a rigid body on a fixed axle (seed eqs. 10-12). `turn` sums the
// angular impulses of the collision step in a fixed order and advances omega and the angle;
// `place` puts every wheel particle at its rotated rest position with the rigid velocity.

struct WheelState {
    // Angle wrapped to [-pi, pi); the full angle is angle + 2 pi turns.
    angle: f32,
    omega: f32,
    // Sum of the angular impulses since the last frame statistics (torque * time).
    frame_impulse: f32,
    turns: i32,
}

const PI: f32 = 3.14159265358979;

@group(0) @binding(2) var<storage, read> wheel_torque: array<f32>;
@group(0) @binding(3) var<storage, read_write> wheel_state: WheelState;
@group(0) @binding(4) var<storage, read_write> position: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> velocity: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read> id: array<u32>;
@group(0) @binding(7) var<storage, read> wheel_rest: array<vec4<f32>>;

var<workgroup> partial: array<f32, 256>;

@compute @workgroup_size(256)
fn turn(@builtin(local_invocation_id) lid: vec3<u32>) {
    var sum = 0.0;
    for (var k = lid.x; k < scene.wheel_count; k += 256u) {
        sum += wheel_torque[k];
    }
    partial[lid.x] = sum;
    workgroupBarrier();
    for (var half = 128u; half > 0u; half /= 2u) {
        if lid.x < half {
            partial[lid.x] += partial[lid.x + half];
        }
        workgroupBarrier();
    }
    if lid.x == 0u {
        let impulse = partial[0];
        var state = wheel_state;
        if scene.wheel_fixed == 0u {
            state.omega += impulse / scene.wheel_inertia; // eq. 12
        }
        state.angle += state.omega * scene.dt;
        if state.angle >= PI {
            state.angle -= 2.0 * PI;
            state.turns += 1;
        } else if state.angle < -PI {
            state.angle += 2.0 * PI;
            state.turns -= 1;
        }
        state.frame_impulse += impulse;
        wheel_state = state;
    }
}

// Rodrigues' rotation of r about the unit axis by the angle.
fn rotate(r: vec3<f32>, axis: vec3<f32>, angle: f32) -> vec3<f32> {
    let c = cos(angle);
    let s = sin(angle);
    return r * c + cross(axis, r) * s + axis * dot(axis, r) * (1.0 - c);
}

@compute @workgroup_size(128)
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
