// Step 2: gravity (and viscosity) explicitly, eq. 1: u* = u + dt (g + nu lap u), r* = r + dt u*.
// A fluid particle that leaves the domain, or whose position is no longer finite, becomes
// inactive (its position is kept, so that the frame statistics can tell NaN from escape);
// so does one that enters the drain. Inactive particles are the inflow's pool.

override VISCOSITY: bool = false;

@group(1) @binding(0) var<storage, read_write> position: array<vec4<f32>>;
@group(1) @binding(1) var<storage, read_write> velocity: array<vec4<f32>>;
// The viscosity pass's Laplacian (first half of the scratch buffer); read only with VISCOSITY.
@group(1) @binding(2) var<storage, read> scratch: array<vec4<f32>>;
@group(1) @binding(3) var<storage, read_write> flow: Flow;

@compute @workgroup_size(PARTICLE_WORKGROUP)
fn predict(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= scene.dynamic_count {
        return;
    }
    let p = position[i];
    if kind_of(p) != FLUID {
        return;
    }
    var acceleration = scene.gravity;
    if VISCOSITY {
        acceleration += scene.viscosity * scratch[i].xyz;
    }
    let u = velocity[i].xyz + scene.dt * acceleration;
    let r = p.xyz + scene.dt * u;
    let inside = all(r >= scene.domain_min) && all(r <= scene.domain_max);
    let drained = scene.has_drain != 0u && all(r >= scene.drain_min) && all(r <= scene.drain_max);
    if inside && !drained {
        position[i] = vec4<f32>(r, p.w);
        velocity[i] = vec4<f32>(u, velocity[i].w);
        return;
    }
    position[i] = vec4<f32>(r, f32(INACTIVE));
    velocity[i] = vec4<f32>(0.0);
    if drained {
        atomicAdd(&flow.drained, 1u);
    } else if all(abs(r) < vec3<f32>(1e30)) {
        atomicAdd(&flow.escaped, 1u);
    }
}
