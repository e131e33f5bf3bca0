// Between steps 5 and 6, only with `physics.wall_weight = "floor"`: how much of a fluid
// particle's vertical neighbourhood its moving neighbours hold. Near a side wall the wall's
// sites fill the rest, but there they carry no weight (walls/field.rs), so step 6 counts
// the fluid pairs' vertical terms for the whole: s_i = (m_w + m_f) / m_f, with m_f =
// sum_j (g^ . x)^2 w / r^2 over the moving j within re_gradient and m_w the side walls' share
// of the same sum (m_f at least a quarter of the two; s_i = 1 away from the side walls and
// for the wheel). Step 6 uses P_i s_i + P_j s_j, equal and opposite on i and j. The
// neighbours are step 5's list (the grid when it overflowed).

@group(1) @binding(0) var<storage, read> position: array<vec4<f32>>;
@group(1) @binding(1) var<storage, read> neighbours: array<u32>;
// s_i in the x of one vec4 per moving particle, from `support_at` (buffers.rs).
@group(1) @binding(2) var<storage, read_write> scratch: array<vec4<f32>>;

// Whether the velocity gradients come first in the scratch's tail.
override RECONSTRUCTED: bool = false;

fn vertical_moment(p: vec3<f32>, j: u32) -> f32 {
    let x = position[j].xyz - p;
    let r2 = dot(x, x);
    if r2 >= scene.re_gradient * scene.re_gradient || r2 <= 0.0 {
        return 0.0;
    }
    let up = dot(x, normalize(scene.gravity));
    return up * up * gradient_weight(sqrt(r2)) / r2;
}

fn moving_vertical_moment(i: u32, p: vec3<f32>) -> f32 {
    var moment = 0.0;
    let listed = neighbours[list_slot(i, 0u)];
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

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn vertical_support(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= scene.dynamic_count {
        return;
    }
    let p = position[i];
    var support = 1.0;
    if kind_of(p) == FLUID {
        let wall = wall_sums(p.xyz, true).side_moment;
        if wall > 0.0 {
            let own = moving_vertical_moment(i, p.xyz);
            let whole = wall + own;
            support = whole / max(own, 0.25 * whole);
        }
    }
    scratch[support_at(i, RECONSTRUCTED)] = vec4<f32>(support, 0.0, 0.0, 0.0);
}
