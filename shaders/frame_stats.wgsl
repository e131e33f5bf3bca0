// Once per frame: reduce the health of the run and the box of the fluid and the wheel in a
// fixed order (one workgroup), copy the wheel's state and the flow totals, and restart the
// wheel's impulse sum.

struct FrameStats {
    max_speed: f32,
    density_ratio_sum: f32,
    max_density_ratio: f32,
    fluid: u32,
    inactive: u32,
    non_finite: u32,
    wheel_angle: f32,
    wheel_omega: f32,
    wheel_impact_impulse: f32,
    wheel_turns: i32,
    wheel_pressure_impulse: f32,
    wheel_friction_impulse: f32,
    wheel_load_impulse: f32,
    emitted: u32,
    drained: u32,
    escaped: u32,
    // The box of the fluid and the wheel (finite positions): the next frame's cell grid.
    active_min_x: f32,
    active_min_y: f32,
    active_min_z: f32,
    active_max_x: f32,
    active_max_y: f32,
    active_max_z: f32,
}

@group(1) @binding(0) var<storage, read> position: array<vec4<f32>>;
@group(1) @binding(1) var<storage, read> velocity: array<vec4<f32>>;
@group(1) @binding(2) var<storage, read> number_density: array<f32>;
@group(1) @binding(3) var<storage, read_write> wheel_state: WheelState;
@group(1) @binding(4) var<storage, read_write> stats: FrameStats;
@group(1) @binding(5) var<storage, read_write> flow: Flow;

var<workgroup> max_speed: array<f32, REDUCTION_WORKGROUP>;
var<workgroup> ratio_sum: array<f32, REDUCTION_WORKGROUP>;
var<workgroup> max_ratio: array<f32, REDUCTION_WORKGROUP>;
var<workgroup> counts: array<vec3<u32>, REDUCTION_WORKGROUP>;
var<workgroup> lowest: array<vec3<f32>, REDUCTION_WORKGROUP>;
var<workgroup> highest: array<vec3<f32>, REDUCTION_WORKGROUP>;

// NaN or infinity in any component (exponent all ones), immune to fast-math folding.
fn non_finite(v: vec3<f32>) -> bool {
    let exponent = bitcast<vec3<u32>>(v) & vec3<u32>(0x7f800000u);
    return any(exponent == vec3<u32>(0x7f800000u));
}

@compute @workgroup_size(REDUCTION_WORKGROUP)
fn frame_stats(@builtin(local_invocation_id) lid: vec3<u32>) {
    var speed = 0.0;
    var sum = 0.0;
    var ratio = 0.0;
    var count = vec3<u32>(0u); // fluid, inactive, non-finite
    var low = vec3<f32>(3.0e38);
    var high = vec3<f32>(-3.0e38);
    for (var i = lid.x; i < scene.dynamic_count; i += REDUCTION_WORKGROUP) {
        let p = position[i];
        let kind = kind_of(p);
        let u = velocity[i].xyz;
        if kind != INACTIVE && !non_finite(p.xyz) {
            low = min(low, p.xyz);
            high = max(high, p.xyz);
        }
        if kind == FLUID {
            if non_finite(p.xyz) || non_finite(u) {
                count.z += 1u;
            } else {
                speed = max(speed, length(u));
                let r = number_density[i] / scene.n0_density;
                sum += r;
                ratio = max(ratio, r);
            }
            count.x += 1u;
        } else if kind == INACTIVE {
            count.y += 1u;
            if non_finite(p.xyz) {
                count.z += 1u;
            }
        }
    }
    max_speed[lid.x] = speed;
    ratio_sum[lid.x] = sum;
    max_ratio[lid.x] = ratio;
    counts[lid.x] = count;
    lowest[lid.x] = low;
    highest[lid.x] = high;
    workgroupBarrier();
    for (var half = REDUCTION_WORKGROUP / 2u; half > 0u; half /= 2u) {
        if lid.x < half {
            max_speed[lid.x] = max(max_speed[lid.x], max_speed[lid.x + half]);
            ratio_sum[lid.x] += ratio_sum[lid.x + half];
            max_ratio[lid.x] = max(max_ratio[lid.x], max_ratio[lid.x + half]);
            counts[lid.x] += counts[lid.x + half];
            lowest[lid.x] = min(lowest[lid.x], lowest[lid.x + half]);
            highest[lid.x] = max(highest[lid.x], highest[lid.x + half]);
        }
        workgroupBarrier();
    }
    if lid.x == 0u {
        var state = wheel_state;
        stats = FrameStats(max_speed[0], ratio_sum[0], max_ratio[0], counts[0].x, counts[0].y, counts[0].z,
            state.angle, state.omega, state.impact_impulse, state.turns, state.pressure_impulse,
            state.friction_impulse, state.load_impulse, atomicLoad(&flow.emitted),
            atomicLoad(&flow.drained), atomicLoad(&flow.escaped), lowest[0].x, lowest[0].y,
            lowest[0].z, highest[0].x, highest[0].y, highest[0].z);
        state.impact_impulse = 0.0;
        state.pressure_impulse = 0.0;
        state.friction_impulse = 0.0;
        state.load_impulse = 0.0;
        wheel_state = state;
    }
}
