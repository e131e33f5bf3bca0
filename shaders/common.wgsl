// Shared by every simulation pass: the scene's constants, the cell table and the neighbour
// search. Each pass's own file is appended to this one.

struct Scene {
    domain_min: vec3<f32>,
    cell_size: f32,
    domain_max: vec3<f32>,
    dt: f32,
    grid: vec3<u32>,
    // Number of real cells; index `cell_count` is the tail holding inactive particles.
    cell_count: u32,
    gravity: vec3<f32>,
    dynamic_count: u32,
    wheel_centre: vec3<f32>,
    wheel_first: u32,
    wheel_axis: vec3<f32>,
    wheel_count: u32,
    wall_count: u32,
    re_density: f32,
    re_gradient: f32,
    n0_density: f32,
    n0_gradient: f32,
    sound_speed: f32,
    density: f32,
    collision_distance: f32,
    restitution: f32,
    fluid_mass: f32,
    wheel_mass: f32,
    viscosity: f32,
    lambda0: f32,
    wheel_inertia: f32,
    wheel_fixed: u32,
    search_margin: f32,
    wheel_friction: f32,
    wheel_load: f32,
    wheel_load_coefficient: f32,
    _pad: f32,
    // The inflow's lattice: layer particle k at origin + (k % columns) across + (k / columns)
    // along; inflow_layer = 0 without an inflow.
    inflow_origin: vec3<f32>,
    inflow_columns: u32,
    inflow_across: vec3<f32>,
    inflow_layer: u32,
    inflow_along: vec3<f32>,
    has_drain: u32,
    inflow_velocity: vec3<f32>,
    _pad1: f32,
    drain_min: vec3<f32>,
    _pad2: f32,
    drain_max: vec3<f32>,
    _pad3: f32,
}

// Fluid particles the inflow has emitted, the drain has taken and that left the domain
// with a finite position, since the start (`inflow.wgsl`, `predict.wgsl`).
struct Flow {
    emitted: atomic<u32>,
    drained: atomic<u32>,
    escaped: atomic<u32>,
    _pad: u32,
}

// The rigid wheel's state (`wheel.wgsl` advances it, `frame_stats.wgsl` reports it).
struct WheelState {
    // Angle wrapped to [-pi, pi); the full angle is angle + 2 pi turns.
    angle: f32,
    omega: f32,
    // Angular impulses (torque * time) since the last frame statistics, by cause.
    impact_impulse: f32,
    turns: i32,
    pressure_impulse: f32,
    friction_impulse: f32,
    load_impulse: f32,
    _pad: f32,
}

// Per fluid particle, the neighbours within re_gradient that step 5 lists for step 6: a
// count, then the indices (NEIGHBOUR_SLOTS in all, generated), walls flagged by WALL_BIT.
const WALL_BIT: u32 = 0x80000000u;

// Number density weight: eq. 3 (re/r + r/re - 2) when true, re/r - 1 otherwise.
override SMOOTH_WEIGHT: bool = true;

// Group 0: what every pass reads and none writes (kept small: all bindings of a pipeline
// count against wgpu's default limit of 8 storage buffers). Each pass's own are group 1.
@group(0) @binding(0) var<uniform> scene: Scene;
// Start index of each cell: [0, cell_count] for the moving particles, then the same for walls.
@group(0) @binding(1) var<storage, read> cell_start: array<u32>;

fn kind_of(p: vec4<f32>) -> u32 {
    return u32(p.w);
}

fn cell_of(p: vec3<f32>) -> vec3<i32> {
    return vec3<i32>(floor((p - scene.domain_min) / scene.cell_size));
}

// The cells that overlap the cube of half-width radius + search_margin around r, clamped to
// the grid. The margin covers how far particles move after the grid was built in a step.
struct SearchBox {
    lo: vec3<i32>,
    hi: vec3<i32>,
}

fn search_box(r: vec3<f32>, radius: f32) -> SearchBox {
    let reach = radius + scene.search_margin;
    let last = vec3<i32>(scene.grid) - vec3<i32>(1);
    let lo = vec3<i32>(floor((r - reach - scene.domain_min) / scene.cell_size));
    let hi = vec3<i32>(floor((r + reach - scene.domain_min) / scene.cell_size));
    return SearchBox(clamp(lo, vec3<i32>(0), last), clamp(hi, vec3<i32>(0), last));
}

// Particles of table 0 (moving) or 1 (walls) in the box's cells of row (y, z): one contiguous
// index range [first, last), since cells are numbered x fastest.
fn row_span(b: SearchBox, y: i32, z: i32, table: u32) -> vec2<u32> {
    let row = u32((z * i32(scene.grid.y) + y) * i32(scene.grid.x));
    let base = table * (scene.cell_count + 1u);
    return vec2<u32>(cell_start[base + row + u32(b.lo.x)], cell_start[base + row + u32(b.hi.x) + 1u]);
}

// Eq. 3 (or eq. 2's form): weight of number density and viscosity.
fn density_weight(r: f32) -> f32 {
    if r <= 0.0 || r >= scene.re_density {
        return 0.0;
    }
    if SMOOTH_WEIGHT {
        return scene.re_density / r + r / scene.re_density - 2.0;
    }
    return scene.re_density / r - 1.0;
}

// Eq. 2: weight of the pressure gradient.
fn gradient_weight(r: f32) -> f32 {
    if r <= 0.0 || r >= scene.re_gradient {
        return 0.0;
    }
    return scene.re_gradient / r - 1.0;
}
