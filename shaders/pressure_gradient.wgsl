// Step 6: pressure gradient (eq. 9) and the correction of velocity and position:
// grad P_i = d / n0 sum_j (P_j - Pmin_i) r_ij / |r_ij|^2 w(r_ij), with Pmin_i the smallest
// pressure among i and its neighbours; u' = -dt grad P / rho; u += u'; r += dt u'.
// With SYMMETRIC (`physics.gradient = "symmetric"`), -P_i takes Pmin_i's place: the pair
// term (P_i + P_j), equal and opposite on i and j, so momentum is kept; with COMPRESSIBLE
// (common.wgsl) each side brings P / q^2 instead (`pair_pressure`).
// Optionally, for interior particles (the moment matrix M_i = d / n0 sum_j w r_ij r_ij^T /
// |r_ij|^2, the identity in a full lattice, with det M_i over INTERIOR_DETERMINANT): the
// gradient corrected, M_i^-1 grad P_i (Khayyer & Gotoh), and the position shifted by
// -SHIFTING l0^2 d / n0 sum_j r_ij / |r_ij|^2 w(r_ij) (Lind et al. 2012).
// Optionally an artificial viscosity (Monaghan's, in the form of eq. 9): each approaching
// fluid neighbour j adds Pi_ij = ARTIFICIAL_VISCOSITY c l0 max(0, -u_ij . r_ij) / |r_ij|^2
// (a pressure over rho0) to the sum, uncorrected, so that the pair pushes apart; with
// RECONSTRUCTED, only the part of its closing speed that the pair's velocity gradients
// (velocity_gradient.wgsl) do not explain (`closing_speed`).
// The neighbours come from the list step 5 made (positions have not moved since), or from
// the grid when the list overflowed. Walls that are fields join with their sites at the
// water's pressure extrapolated to them (`wall_terms`, walls/field.rs); with FLOOR_WEIGHT
// only the floor's sites carry weight, and the fluid pairs' vertical terms make up for the
// side walls' (`add_support`), as does the walls' answer to the pairs' P_i. Written into
// the scratch buffer, since neighbours still read the old positions; its tail holds the
// velocity gradients with RECONSTRUCTED (`velocity_gradient_at`). The vertical supports
// with FLOOR_WEIGHT lie in the lists' last slots (`support_slot`).

@group(1) @binding(0) var<storage, read> position: array<vec4<f32>>;
@group(1) @binding(1) var<storage, read> velocity: array<vec4<f32>>;
@group(1) @binding(2) var<storage, read> wall_state: array<vec2<f32>>;
@group(1) @binding(3) var<storage, read> neighbours: array<u32>;
@group(1) @binding(4) var<storage, read_write> scratch: array<vec4<f32>>;
@group(1) @binding(5) var<storage, read> wall_position: array<vec4<f32>>;

// sum P_j x w / r^2, sum x w / r^2 and min P_j, so that sum (P_j - Pmin) x w / r^2 needs
// one pass over the neighbours; and, for walls that are fields, what the water's pressure
// around the particle is extrapolated from: sum P_j w, sum x w, sum w.
struct GradientSums {
    weighted_pressure: vec3<f32>,
    weighted: vec3<f32>,
    smallest: f32,
    pressure_weighted: f32,
    offset_weighted: vec3<f32>,
    weights: f32,
    moment: mat3x3<f32>,
    // sum Pi_ij r_ij w / |r_ij|^2 / (alpha c l0), the artificial viscosity's.
    closing: vec3<f32>,
    // With FLOOR_WEIGHT, over the fluid j: sum P_j (s_j - 1) g^ . r_ij w / |r_ij|^2 and
    // sum g^ . r_ij w / |r_ij|^2 (`add_support`).
    supported_pressure: f32,
    fluid_vertical: f32,
}

// The corrected gradient and the shifting (`physics.gradient_correction`, `.shifting`).
override CORRECTED: bool = false;
override SYMMETRIC: bool = false;
override SHIFTING: f32 = 0.0;
override INTERIOR_DETERMINANT: f32 = 0.85;
override ARTIFICIAL_VISCOSITY: f32 = 0.0;
override RECONSTRUCTED: bool = false;
// `physics.wall_weight = "floor"` (walls that are fields, the symmetric form): the field's
// H holds the floor's sites alone, and the fluid pairs' vertical terms take the particles'
// vertical supports s (`vertical_support` in pressure.wgsl): P_i s_i + P_j s_j in place of
// P_i + P_j.
override FLOOR_WEIGHT: bool = false;

// closing: the artificial viscosity's closing speed of the pair (`closing_speed`), zero
// for a wall or the wheel (the wheel would not feel the viscosity's reaction).
fn add_neighbour(sums: ptr<function, GradientSums>, x: vec3<f32>, pressure: f32, closing: f32) {
    let r2 = dot(x, x);
    if r2 < scene.re_gradient * scene.re_gradient && r2 > 0.0 {
        let term = x * (gradient_weight(sqrt(r2)) / r2);
        if ARTIFICIAL_VISCOSITY > 0.0 {
            (*sums).closing += closing / r2 * term;
        }
        (*sums).weighted_pressure += pair_pressure(pressure) * term;
        (*sums).weighted += term;
        (*sums).smallest = min((*sums).smallest, pressure);
        if CORRECTED || SHIFTING > 0.0 {
            (*sums).moment += mat3x3<f32>(x * x.x, x * x.y, x * x.z) * (gradient_weight(sqrt(r2)) / r2);
        }
        if !WALL_PARTICLES {
            let w = gradient_weight(sqrt(r2));
            (*sums).pressure_weighted += pressure * w;
            (*sums).offset_weighted += x * w;
            (*sums).weights += w;
        }
    }
}

// The walls' terms of eq. 9 where the walls are fields: their sites at the water's pressure
// extrapolated to them, not in Pmin. With P-_i the mean pressure of the water around i (i
// counted as a neighbour at l0, w(l0) = re/l0 - 1) and f_i = P-_i / (rho0 |g| re), clamped
// to [0, 1], the part of the hydrostatic gradient the water there carries (none in a free
// jet or at the free surface, all under a head of re), the sites take
// P_j = P~_i + f_i rho0 g . x_j with P~_i = P-_i - f_i rho0 g . x-_i, the mean extrapolated
// to r_i (in the manner of Adami et al. 2012): (P~_i - Pmin_i) V + f_i rho0 H (-P_i in
// Pmin_i's place with SYMMETRIC, `floor`). With COMPRESSIBLE the sites stand in for water
// as squeezed as i's: q_i times as many (`density_with_walls`), each at P / q_i^2, so the
// walls' terms are scaled by 1 / q_i.
fn wall_terms(walls: WallSums, pressure: f32, floor: f32, sums: ptr<function, GradientSums>) -> vec3<f32> {
    let own = scene.re_gradient * scene.inverse_spacing - 1.0;
    let weights = own + (*sums).weights;
    let mean = (own * pressure + (*sums).pressure_weighted) / weights;
    let weight = scene.density * scene.gravity;
    let head = clamp(mean / (length(weight) * scene.re_gradient), 0.0, 1.0);
    let base = mean - head * dot(weight, (*sums).offset_weighted) / weights;
    let squeeze = select(1.0, 1.0 / density_ratio(pressure), COMPRESSIBLE);
    return (squeeze * base - floor) * walls.gradient + squeeze * head * scene.density * walls.hydrostatic;
}

// With FLOOR_WEIGHT, fluid neighbour j (x = r_j - r_i, pressure P_j) adds its share of
// the vertical supports' terms.
fn add_support(sums: ptr<function, GradientSums>, x: vec3<f32>, pressure: f32, j: u32) {
    let r2 = dot(x, x);
    if r2 < scene.re_gradient * scene.re_gradient && r2 > 0.0 {
        let vertical = dot(x, normalize(scene.gravity)) * gradient_weight(sqrt(r2)) / r2;
        let support = bitcast<f32>(neighbours[support_slot(j)]);
        (*sums).supported_pressure += pair_pressure(pressure) * (support - 1.0) * vertical;
        (*sums).fluid_vertical += vertical;
    }
}

// Moving neighbour j at q with velocity v (pressure v.w), for i at p with velocity u.
fn add_moving(sums: ptr<function, GradientSums>, q: vec4<f32>, v: vec4<f32>, p: vec3<f32>, u: vec3<f32>, g_i: mat3x3<f32>, j: u32) {
    add_neighbour(sums, q.xyz - p, v.w, closing_speed(q, v, p, u, g_i, j));
    if FLOOR_WEIGHT && kind_of(q) == FLUID {
        add_support(sums, q.xyz - p, v.w, j);
    }
}

// G_j, written after the scratch's positions and velocities (velocity_gradient.wgsl).
fn velocity_gradient_at(j: u32) -> mat3x3<f32> {
    let at = 2u * scene.dynamic_count + 3u * j;
    return mat3x3<f32>(scratch[at].xyz, scratch[at + 1u].xyz, scratch[at + 2u].xyz);
}

// The closing speed -(u_j - u_i) . x >= 0 the artificial viscosity acts on, zero unless
// moving j (at q, velocity v; i at p, velocity u) is fluid. With RECONSTRUCTED, only what a
// linear field leaves of it: each side carried to the midpoint along its own gradient,
// u_i + phi G_i x / 2 and u_j - phi G_j x / 2, with van Leer's limiter phi = 4 q / (1 + q)^2
// of q = x.G_i x / x.G_j x (zero where they disagree in sign), as in CRKSPH (Frontiere,
// Raskin & Owen 2017); never more than the pair's own (src/reference/pressure_gradient.rs,
// `closing_speed`).
fn closing_speed(q: vec4<f32>, v: vec4<f32>, p: vec3<f32>, u: vec3<f32>, g_i: mat3x3<f32>, j: u32) -> f32 {
    if ARTIFICIAL_VISCOSITY == 0.0 || kind_of(q) != FLUID {
        return 0.0;
    }
    let x = q.xyz - p;
    let du = v.xyz - u;
    let closing = max(0.0, -dot(du, x));
    if !RECONSTRUCTED || closing == 0.0 {
        return closing;
    }
    let g_j = velocity_gradient_at(j);
    let a = dot(x, g_i * x);
    let b = dot(x, g_j * x);
    var phi = 0.0;
    if a * b > 0.0 {
        let ratio = a / b;
        phi = 4.0 * ratio / ((1.0 + ratio) * (1.0 + ratio));
    }
    return clamp(-dot(du - 0.5 * phi * (g_i + g_j) * x, x), 0.0, closing);
}

@compute @workgroup_size(PARTICLE_WORKGROUP)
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
    var g_i = mat3x3<f32>();
    if RECONSTRUCTED {
        g_i = velocity_gradient_at(i);
    }
    var sums = GradientSums(vec3<f32>(0.0), vec3<f32>(0.0), u.w, 0.0, vec3<f32>(0.0), 0.0, mat3x3<f32>(), vec3<f32>(0.0), 0.0, 0.0);
    let listed = neighbours[list_slot(i, 0u)];
    if listed <= LISTED_MOST {
        for (var k = 1u; k <= listed; k++) {
            let j = neighbours[list_slot(i, k)];
            if WALL_PARTICLES && (j & WALL_BIT) != 0u {
                let w = j & ~WALL_BIT;
                add_neighbour(&sums, wall_position[w].xyz - p.xyz, wall_state[w].y, 0.0);
            } else {
                add_moving(&sums, position[j], velocity[j], p.xyz, u.xyz, g_i, j);
            }
        }
    } else {
        let box = search_box(p.xyz, scene.re_gradient);
        for (var z = box.lo.z; z <= box.hi.z; z++) {
            for (var y = box.lo.y; y <= box.hi.y; y++) {
                let moving = row_span(box, y, z, 0u);
                for (var j = moving.x; j < moving.y; j++) {
                    add_moving(&sums, position[j], velocity[j], p.xyz, u.xyz, g_i, j);
                }
                if WALL_PARTICLES {
                    let walls = row_span(box, y, z, 1u);
                    for (var j = walls.x; j < walls.y; j++) {
                        add_neighbour(&sums, wall_position[j].xyz - p.xyz, wall_state[j].y, 0.0);
                    }
                }
            }
        }
    }
    let floor = select(sums.smallest, -pair_pressure(u.w), SYMMETRIC);
    var sum = sums.weighted_pressure - floor * sums.weighted;
    if !WALL_PARTICLES {
        let walls = wall_sums(p.xyz, true);
        sum += wall_terms(walls, u.w, floor, &sums);
        if FLOOR_WEIGHT {
            // The walls answer the fluid pairs' P_i (background) term through P_i V; as those
            // pairs bring P_i s_i along g, so does V's vertical part.
            let support = bitcast<f32>(neighbours[support_slot(i)]);
            let down = normalize(scene.gravity);
            let background = sums.fluid_vertical + dot(walls.gradient, down);
            let vertical = sums.supported_pressure + pair_pressure(u.w) * (support - 1.0) * background;
            sum += vertical * down;
        }
    }
    var gradient = 3.0 / scene.n0_gradient * sum;
    let moment = sums.moment * (3.0 / scene.n0_gradient);
    let interior = determinant(moment) > INTERIOR_DETERMINANT;
    if CORRECTED && interior {
        gradient = inverse3(moment) * gradient;
    }
    var shift = vec3<f32>(0.0);
    if SHIFTING > 0.0 && interior {
        let l0 = 1.0 / scene.inverse_spacing;
        shift = -SHIFTING * l0 * l0 * (3.0 / scene.n0_gradient) * sums.weighted;
    }
    if ARTIFICIAL_VISCOSITY > 0.0 {
        let l0 = 1.0 / scene.inverse_spacing;
        let alpha = ARTIFICIAL_VISCOSITY * scene.sound_speed * l0;
        gradient += scene.density * alpha * (3.0 / scene.n0_gradient) * sums.closing;
    }
    let correction = -scene.dt / scene.density * gradient;
    scratch[i] = vec4<f32>(p.xyz + scene.dt * correction + shift, p.w);
    scratch[scene.dynamic_count + i] = vec4<f32>(u.xyz + correction, u.w);
}
