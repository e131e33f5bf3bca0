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
    // The cells' side along x: `cell_size`, or a part of it where the water is dense.
    cell_size_x: f32,
    // The inflow's lattice: its layers' points at origin + c across + r along, c < columns,
    // r < rows (inflow.wgsl); inflow_layer = 0 without an inflow.
    inflow_origin: vec3<f32>,
    inflow_columns: u32,
    inflow_across: vec3<f32>,
    inflow_layer: u32,
    inflow_along: vec3<f32>,
    has_drain: u32,
    inflow_velocity: vec3<f32>,
    inflow_rows: u32,
    drain_min: vec3<f32>,
    _pad2: f32,
    drain_max: vec3<f32>,
    _pad3: f32,
    // The walls as fields (walls/field.rs), in lattice units (l0, tank's inner corner at 0).
    field_origin: vec3<f32>,
    field_fold: f32,
    field_dims: vec3<u32>,
    wall_layers: f32,
    // The tank's inner size (l0); the walls' lattice: its period (a cube's side, l0), and how
    // far each long axis's far end folds (walls/mod.rs `Fold`).
    tank_interior: vec3<f32>,
    inverse_spacing: f32,
    field_shift: vec3<f32>,
    lattice_side: f32,
    // The cell grid's first corner; `grid` cells of `cell_size` from there.
    grid_origin: vec3<f32>,
    // Tail cells after the real ones, for inactive particles by index (TAIL_BLOCK each).
    tail_cells: u32,
    // Where the wall particles' part of `cell_start` begins.
    wall_table: u32,
    // The lattice's first site from the inner corner, in cube sides.
    lattice_first: f32,
    _pad4: u32,
    // The walls' field's samples per l0.
    field_samples: f32,
}

// The sites of a cube of the walls' lattice, in cube sides (scenario/packing.rs): the
// cubic lattice's one, or the four of fcc.
const LATTICE_BASIS = array<vec3<f32>, 4>(
    vec3<f32>(0.0, 0.0, 0.0),
    vec3<f32>(0.5, 0.5, 0.0),
    vec3<f32>(0.5, 0.0, 0.5),
    vec3<f32>(0.0, 0.5, 0.5),
);

// Fluid particles the inflow has emitted, the drain has taken and that left the domain
// with a finite position, since the start (`inflow.wgsl`, `predict.wgsl`); and the slots
// [0, sorted) that the next sort covers: the active particles, which the last sort put
// first (`cell_sort.wgsl`), and the layer emitted since (`inflow.wgsl`). Every slot from
// `sorted` on holds an inactive particle, and costs the steps nothing.
struct Flow {
    emitted: atomic<u32>,
    drained: atomic<u32>,
    escaped: atomic<u32>,
    sorted: u32,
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
// Slot k of every particle's list lies together, so that neighbouring threads reading or
// writing the same slot touch neighbouring words.
fn list_slot(i: u32, k: u32) -> u32 {
    return k * scene.dynamic_count + i;
}
const WALL_BIT: u32 = 0x80000000u;
// A list holds at most LISTED_MOST neighbours (generated; src/sim/sizes.rs says why); a longer
// count means it overflowed, and the pass reading it searches the grid instead.

// The last slot of a list, past LISTED_MOST: the sink for neighbours past a full list while
// step 5 searches, then, with `wall_weight = "floor"`, a fluid particle's vertical support
// s_i (as f32 bits) for step 6 (`vertical_support` in pressure.wgsl).
fn support_slot(i: u32) -> u32 {
    return list_slot(i, LISTED_MOST + 1u);
}

// Number density weight: eq. 3 (re/r + r/re - 2) when true, re/r - 1 otherwise.
override SMOOTH_WEIGHT: bool = true;
// The walls are the seed's wall particles when true, fields of position otherwise.
override WALL_PARTICLES: bool = true;
// Sites per cube of the walls' lattice: the first LATTICE_SITES of LATTICE_BASIS (1 on the
// cubic lattice, 4 on fcc; a constant, so that the cubic lattice's loops over them vanish).
override LATTICE_SITES: u32 = 1u;
// `physics.gradient = "compressible"`: each side of eq. 9's symmetric pair term brings
// P / q^2, q = n / n0 = 1 + P / (rho0 c^2) (`pair_pressure`).
override COMPRESSIBLE: bool = false;

// Group 0: what every pass reads and none writes (kept small: all bindings of a pipeline
// count against wgpu's default limit of 8 storage buffers). Each pass's own are group 1.
@group(0) @binding(0) var<uniform> scene: Scene;
// Start index of each cell: the moving particles' cells [0, cell_count), their tail cells
// and the end, then from `wall_table` the same for the walls.
@group(0) @binding(1) var<storage, read> cell_start: array<u32>;
// Without wall particles, the walls' sums on a grid of 1 / field_samples l0: per
// sample (V in 1/m, n_w), (H, the side walls' vertical moment) (walls/field.rs).
@group(0) @binding(2) var<storage, read> wall_field: array<vec4<f32>>;

// How many particles the last scan of the cell counts covered: the slots the sort permutes.
fn sorted_count() -> u32 {
    return cell_start[scene.cell_count + scene.tail_cells];
}

fn kind_of(p: vec4<f32>) -> u32 {
    return u32(p.w);
}

// The cell of a point, clamped to the grid: particles beyond it sit in its boundary cells,
// which the clamped search boxes visit.
fn cell_extent() -> vec3<f32> {
    return vec3<f32>(scene.cell_size_x, scene.cell_size, scene.cell_size);
}

fn cell_of(p: vec3<f32>) -> vec3<i32> {
    let c = vec3<i32>(floor((p - scene.grid_origin) / cell_extent()));
    return clamp(c, vec3<i32>(0), vec3<i32>(scene.grid) - vec3<i32>(1));
}

// The cell of the counting sort for particle i at p: its grid cell, or when inactive the tail
// cells after the real ones, TAIL_BLOCK by index, so that inactive particles keep their
// order after the active ones.
fn sorting_cell(i: u32, p: vec4<f32>) -> u32 {
    if kind_of(p) == INACTIVE {
        return scene.cell_count + min(i / TAIL_BLOCK, scene.tail_cells - 1u);
    }
    let c = vec3<u32>(cell_of(p.xyz));
    let g = scene.grid;
    return (c.z * g.y + c.y) * g.x + c.x;
}

// The search around r to radius + search_margin: the cells of the cube of that half-width,
// clamped to the grid, and for each row the cells its chord of the sphere crosses
// (`row_span`). The margin covers how far particles move after the grid was built in a step.
struct SearchBox {
    lo: vec3<i32>,
    hi: vec3<i32>,
    centre: vec3<f32>,
    reach: f32,
}

fn search_box(r: vec3<f32>, radius: f32) -> SearchBox {
    return search_box_within(r, radius + scene.search_margin);
}

// A search of the particles where the grid has them (step 3, right after the grid is
// built): no margin for motion, only a hundredth of the radius for rounding.
fn search_box_at_grid(r: vec3<f32>, radius: f32) -> SearchBox {
    return search_box_within(r, 1.01 * radius);
}

fn search_box_within(r: vec3<f32>, reach: f32) -> SearchBox {
    let last = vec3<i32>(scene.grid) - vec3<i32>(1);
    let lo = vec3<i32>(floor((r - reach - scene.grid_origin) / cell_extent()));
    let hi = vec3<i32>(floor((r + reach - scene.grid_origin) / cell_extent()));
    return SearchBox(clamp(lo, vec3<i32>(0), last), clamp(hi, vec3<i32>(0), last), r, reach);
}

// How far r lies from the slab of cells with index c along y or z, of n cells: a boundary
// slab reaches to infinity beyond the grid, since it holds the particles out there.
fn slab_distance(r: f32, origin: f32, c: i32, n: u32) -> f32 {
    let size = scene.cell_size;
    var below = origin + f32(c) * size - r;
    var above = r - (origin + f32(c + 1) * size);
    if c == 0 {
        below = -1.0;
    }
    if c == i32(n) - 1 {
        above = -1.0;
    }
    return max(max(below, above), 0.0);
}

// Particles of table 0 (moving) or 1 (walls) in row (y, z) of the box, within the chord of
// the search sphere through the row: one contiguous index range [first, last), since cells
// are numbered x fastest; empty if the row lies beyond the sphere.
fn row_span(b: SearchBox, y: i32, z: i32, table: u32) -> vec2<u32> {
    return row_range(y, z, row_cells(b, y, z), table);
}

// The cells [x0, x1] of row (y, z) that the chord of the search sphere through the row
// crosses; x0 > x1 if the row lies beyond the sphere.
fn row_cells(b: SearchBox, y: i32, z: i32) -> vec2<i32> {
    let dy = slab_distance(b.centre.y, scene.grid_origin.y, y, scene.grid.y);
    let dz = slab_distance(b.centre.z, scene.grid_origin.z, z, scene.grid.z);
    let left = b.reach * b.reach - dy * dy - dz * dz;
    if left < 0.0 {
        return vec2<i32>(1, 0);
    }
    let chord = sqrt(left);
    let x0 = clamp(i32(floor((b.centre.x - chord - scene.grid_origin.x) / scene.cell_size_x)), b.lo.x, b.hi.x);
    let x1 = clamp(i32(floor((b.centre.x + chord - scene.grid_origin.x) / scene.cell_size_x)), b.lo.x, b.hi.x);
    return vec2<i32>(x0, x1);
}

// Particles of table 0 or 1 in cells [x0, x1] of row (y, z); none if x0 > x1.
fn row_range(y: i32, z: i32, cells: vec2<i32>, table: u32) -> vec2<u32> {
    if cells.x > cells.y {
        return vec2<u32>(0u);
    }
    let row = u32((z * i32(scene.grid.y) + y) * i32(scene.grid.x));
    let base = select(0u, scene.wall_table, table == 1u);
    return vec2<u32>(cell_start[base + row + u32(cells.x)], cell_start[base + row + u32(cells.y) + 1u]);
}

// A run's marks (bit k: candidate first + k, steps 3 and 5 taking a row's candidates 32 at
// a time) without the particle i itself.
fn marks_of_others(marks: u32, i: u32, first: u32) -> u32 {
    if i - first < 32u {
        return marks & ~(1u << (i - first));
    }
    return marks;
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

// Eq. 8: the explicit pressure of number density n, negative values clamped to zero.
fn pressure_of(n: f32) -> f32 {
    let c2 = scene.sound_speed * scene.sound_speed;
    return max(0.0, c2 * scene.density / scene.n0_density * (n - scene.n0_density));
}

// Eq. 2: weight of the pressure gradient.
fn gradient_weight(r: f32) -> f32 {
    if r <= 0.0 || r >= scene.re_gradient {
        return 0.0;
    }
    return scene.re_gradient / r - 1.0;
}

// q = n / n0 = 1 + P / (rho0 c^2), eq. 8 read backwards (1 where P is clamped at zero).
fn density_ratio(pressure: f32) -> f32 {
    return 1.0 + max(pressure, 0.0) / (scene.density * scene.sound_speed * scene.sound_speed);
}

// What a particle of pressure P brings to a pair term of eq. 9: P, or with COMPRESSIBLE
// P / q^2 (`density_ratio`).
fn pair_pressure(pressure: f32) -> f32 {
    if !COMPRESSIBLE {
        return pressure;
    }
    let q = density_ratio(pressure);
    return pressure / (q * q);
}

// Eq. 4's n from the moving particles' sum and the walls' field n_w: their sum, or with
// COMPRESSIBLE the walls standing in for water as squeezed as the particle's, n_moving +
// q n_w with q = n_moving / (n0 - n_w) clamped to [1, WALL_SQUEEZE_MOST] (src/physics.rs,
// `density_with_walls`).
fn density_with_walls(moving: f32, walls: f32) -> f32 {
    if !COMPRESSIBLE {
        return moving + walls;
    }
    let share = max(scene.n0_density - walls, WALL_SHARE_GUARD * scene.n0_density);
    return moving + clamp(moving / share, 1.0, WALL_SQUEEZE_MOST) * walls;
}

// The walls' sums at a point: n_w, V = sum x_j / r^2 w_grad and H = sum (g . x_j) x_j /
// r^2 w_grad over the wall sites (x_j = r_j - r), as walls/field.rs defines them.
struct WallSums {
    density: f32,
    gradient: vec3<f32>,
    hydrostatic: vec3<f32>,
    side_moment: f32,
}

// walls/mod.rs `Fold::axis`: the middle of a long axis onto one period of the lattice, its
// far end `shift` nearer.
fn fold_axis(x: f32, n: f32, shift: f32) -> f32 {
    let k = scene.field_fold;
    let p = scene.lattice_side;
    if shift == 0.0 || x < k {
        return x;
    }
    if x > n - k {
        return x - shift;
    }
    return k - p + ((x - k) - p * floor((x - k) / p));
}

// The walls' sums at r (m), interpolated trilinearly (`WallField::sample`); zero off the
// field's grid. H and the side walls' moment only `with_hydrostatic`.
fn wall_sums(r: vec3<f32>, with_hydrostatic: bool) -> WallSums {
    var sums = WallSums(0.0, vec3<f32>(0.0), vec3<f32>(0.0), 0.0);
    let x = r * scene.inverse_spacing;
    let n = scene.tank_interior;
    let d = scene.field_shift;
    let folded = vec3<f32>(fold_axis(x.x, n.x, d.x), fold_axis(x.y, n.y, d.y), fold_axis(x.z, n.z, d.z));
    let u = (folded - scene.field_origin) * scene.field_samples;
    let base = floor(u);
    let t = u - base;
    let b = vec3<i32>(base);
    let dims = vec3<i32>(scene.field_dims);
    if any(b < vec3<i32>(0)) || any(b + vec3<i32>(1) >= dims) {
        return sums;
    }
    for (var corner = 0u; corner < 8u; corner++) {
        let o = vec3<u32>(corner & 1u, (corner >> 1u) & 1u, corner >> 2u);
        let f = vec3<f32>(o);
        let w = (f.x * t.x + (1.0 - f.x) * (1.0 - t.x)) * (f.y * t.y + (1.0 - f.y) * (1.0 - t.y))
            * (f.z * t.z + (1.0 - f.z) * (1.0 - t.z));
        let c = vec3<u32>(b) + o;
        let index = 2u * ((c.z * scene.field_dims.y + c.y) * scene.field_dims.x + c.x);
        let a = wall_field[index];
        sums.density += w * a.w;
        sums.gradient += w * a.xyz;
        if with_hydrostatic {
            let b = wall_field[index + 1u];
            sums.hydrostatic += w * b.xyz;
            sums.side_moment += w * b.w;
        }
    }
    return sums;
}

// Whether the lattice site at c (l0) is one of the walls' (walls/mod.rs `is_wall`).
fn is_wall_site(c: vec3<f32>) -> bool {
    let n = scene.tank_interior;
    let l = scene.wall_layers;
    let within = all(c >= vec3<f32>(-l)) && c.x < n.x + l && c.y < n.y && c.z < n.z + l;
    let inside = all(c >= vec3<f32>(0.0)) && c.x < n.x && c.z < n.z;
    return within && !inside;
}

// The inverse of a 3x3 matrix (its determinant nonzero).
fn inverse3(m: mat3x3<f32>) -> mat3x3<f32> {
    let rows = mat3x3<f32>(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1]));
    return transpose(rows) * (1.0 / dot(m[0], rows[0]));
}
