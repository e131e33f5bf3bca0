// Step 6: pressure gradient (eq. 9) and the correction of velocity and position:
// grad P_i = d / n0 sum_j (P_j - Pmin_i) r_ij / |r_ij|^2 w(r_ij), with Pmin_i the smallest
// pressure among i and its neighbours; u' = -dt grad P / rho; u += u'; r += dt u'.
// Written into the scratch buffer, since neighbours still read the old positions.

@group(0) @binding(2) var<storage, read> position: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> velocity: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> wall_position: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> wall_pressure: array<f32>;
@group(0) @binding(6) var<storage, read_write> scratch: array<vec4<f32>>;

@compute @workgroup_size(128)
fn correct(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= scene.dynamic_count {
        return;
    }
    let p = position[i];
    let u = velocity[i];
    scratch[i] = p;
    scratch[scene.dynamic_count + i] = u;
    if kind_of(p) != FLUID {
        return;
    }
    // sum P_j x w / r^2 and sum x w / r^2, so that sum (P_j - Pmin) x w / r^2 needs one loop.
    var weighted_pressure = vec3<f32>(0.0);
    var weighted = vec3<f32>(0.0);
    var smallest = u.w;
    let reach2 = scene.re_gradient * scene.re_gradient;
    let box = search_box(p.xyz, scene.re_gradient);
    for (var z = box.lo.z; z <= box.hi.z; z++) {
        for (var y = box.lo.y; y <= box.hi.y; y++) {
            let moving = row_span(box, y, z, 0u);
            for (var j = moving.x; j < moving.y; j++) {
                let q = position[j];
                let x = q.xyz - p.xyz;
                let r2 = dot(x, x);
                if r2 < reach2 && r2 > 0.0 {
                    let term = x * (gradient_weight(sqrt(r2)) / r2);
                    let pj = velocity[j].w;
                    weighted_pressure += pj * term;
                    weighted += term;
                    smallest = min(smallest, pj);
                }
            }
            let walls = row_span(box, y, z, 1u);
            for (var j = walls.x; j < walls.y; j++) {
                let x = wall_position[j].xyz - p.xyz;
                let r2 = dot(x, x);
                if r2 < reach2 && r2 > 0.0 {
                    let term = x * (gradient_weight(sqrt(r2)) / r2);
                    let pj = wall_pressure[j];
                    weighted_pressure += pj * term;
                    weighted += term;
                    smallest = min(smallest, pj);
                }
            }
        }
    }
    let gradient = 3.0 / scene.n0_gradient * (weighted_pressure - smallest * weighted);
    let correction = -scene.dt / scene.density * gradient;
    scratch[i] = vec4<f32>(p.xyz + scene.dt * correction, p.w);
    scratch[scene.dynamic_count + i] = vec4<f32>(u.xyz + correction, u.w);
}
