// Between steps 5 and 6, only with `physics.viscosity_reconstruction`: each fluid
// particle's velocity gradient from its fluid neighbours within re_gradient, corrected by
// their moment matrix so that it is exact for a linear velocity field:
// G_i = (sum_j (u_j - u_i) x^T w / r^2) (sum_j x x^T w / r^2)^-1, x = r_j - r_i.
// Zero where the fluid around i is thinner than a half space (the normalised moment's
// determinant under RECONSTRUCTION_DETERMINANT): there the artificial viscosity of step 6
// acts unreconstructed. The neighbours are step 5's list (the grid when it overflowed).

@group(1) @binding(0) var<storage, read> position: array<vec4<f32>>;
@group(1) @binding(1) var<storage, read> velocity: array<vec4<f32>>;
@group(1) @binding(2) var<storage, read> neighbours: array<u32>;
// From 2 dynamic_count on: three vec4 per particle, G_i's columns (buffers.rs).
@group(1) @binding(3) var<storage, read_write> scratch: array<vec4<f32>>;

override RECONSTRUCTION_DETERMINANT: f32 = 0.1;

struct VelocitySums {
    // sum (u_j - u_i) x^T w / r^2 and sum x x^T w / r^2.
    change: mat3x3<f32>,
    moment: mat3x3<f32>,
}

fn add_fluid(sums: ptr<function, VelocitySums>, p: vec3<f32>, u: vec3<f32>, j: u32) {
    let q = position[j];
    let x = q.xyz - p;
    let r2 = dot(x, x);
    if kind_of(q) == FLUID && r2 < scene.re_gradient * scene.re_gradient && r2 > 0.0 {
        let w = gradient_weight(sqrt(r2)) / r2;
        let du = velocity[j].xyz - u;
        (*sums).change += mat3x3<f32>(du * x.x, du * x.y, du * x.z) * w;
        (*sums).moment += mat3x3<f32>(x * x.x, x * x.y, x * x.z) * w;
    }
}

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn velocity_gradient_of(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= scene.dynamic_count {
        return;
    }
    let p = position[i];
    let at = 2u * scene.dynamic_count + 3u * i;
    var gradient = mat3x3<f32>();
    if kind_of(p) == FLUID {
        gradient = fluid_velocity_gradient(i, p.xyz);
    }
    for (var k = 0u; k < 3u; k++) {
        scratch[at + k] = vec4<f32>(gradient[k], 0.0);
    }
}

fn fluid_velocity_gradient(i: u32, p: vec3<f32>) -> mat3x3<f32> {
    let u = velocity[i].xyz;
    var sums = VelocitySums(mat3x3<f32>(), mat3x3<f32>());
    let listed = neighbours[list_slot(i, 0u)];
    if listed <= LISTED_MOST {
        for (var k = 1u; k <= listed; k++) {
            let j = neighbours[list_slot(i, k)];
            if !WALL_PARTICLES || (j & WALL_BIT) == 0u {
                add_fluid(&sums, p, u, j);
            }
        }
    } else {
        let box = search_box(p, scene.re_gradient);
        for (var z = box.lo.z; z <= box.hi.z; z++) {
            for (var y = box.lo.y; y <= box.hi.y; y++) {
                let moving = row_span(box, y, z, 0u);
                for (var j = moving.x; j < moving.y; j++) {
                    add_fluid(&sums, p, u, j);
                }
            }
        }
    }
    if determinant(sums.moment * (3.0 / scene.n0_gradient)) > RECONSTRUCTION_DETERMINANT {
        return sums.change * inverse3(sums.moment);
    }
    return mat3x3<f32>();
}
