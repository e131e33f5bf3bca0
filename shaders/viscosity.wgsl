// Step 1 (only when nu > 0): the Laplacian model of the viscous term, into the first half
// of the scratch buffer for step 2,
// lap u_i = 2d / (lambda0 n0) sum_j (u_j - u_i) w(r_ij), walls at rest.

@group(1) @binding(0) var<storage, read> position: array<vec4<f32>>;
@group(1) @binding(1) var<storage, read> velocity: array<vec4<f32>>;
@group(1) @binding(2) var<storage, read_write> scratch: array<vec4<f32>>;
@group(1) @binding(3) var<storage, read> wall_position: array<vec4<f32>>;

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn viscosity(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= scene.dynamic_count {
        return;
    }
    let p = position[i];
    if kind_of(p) != FLUID {
        return;
    }
    let u = velocity[i].xyz;
    var sum = vec3<f32>(0.0);
    let box = search_box(p.xyz, scene.re_density);
    for (var z = box.lo.z; z <= box.hi.z; z++) {
        for (var y = box.lo.y; y <= box.hi.y; y++) {
            let moving = row_span(box, y, z, 0u);
            for (var j = moving.x; j < moving.y; j++) {
                let q = position[j];
                if j != i {
                    sum += (velocity[j].xyz - u) * density_weight(distance(q.xyz, p.xyz));
                }
            }
            if WALL_PARTICLES {
                let walls = row_span(box, y, z, 1u);
                for (var j = walls.x; j < walls.y; j++) {
                    sum -= u * density_weight(distance(wall_position[j].xyz, p.xyz));
                }
            }
        }
    }
    if !WALL_PARTICLES {
        sum -= u * wall_sums(p.xyz, false).density;
    }
    scratch[i] = vec4<f32>(2.0 * 3.0 / (scene.lambda0 * scene.n0_density) * sum, 0.0);
}
