//! The uniform every pass reads: constants of the method, the domain and the grid.

use super::sizes::TAIL_BLOCK;
use crate::physics::Constants;
use crate::scenario::InitialState;
use bytemuck::{Pod, Zeroable};
use glam::DVec3;

/// Every neighbour search reaches this many l0 beyond its radius, so that it stays exact
/// while particles move after the grid was built in a step (by the collision and the
/// correction: a few tenths of l0 at most at the Courant limits).
pub const SEARCH_MARGIN: f64 = 0.25;

/// Cell size in units of the largest search radius: half of it, so that a search visits
/// cells close to its sphere (fewer candidates than 27 cells of the full radius).
pub const CELL_FRACTION: f64 = 0.5;

/// Mirrors `struct Scene` in `shaders/common.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct Scene {
    pub domain_min: [f32; 3],
    pub cell_size: f32,
    pub domain_max: [f32; 3],
    pub dt: f32,
    pub grid: [u32; 3],
    pub cell_count: u32,
    pub gravity: [f32; 3],
    pub dynamic_count: u32,
    pub wheel_centre: [f32; 3],
    pub wheel_first: u32,
    pub wheel_axis: [f32; 3],
    pub wheel_count: u32,
    pub wall_count: u32,
    pub re_density: f32,
    pub re_gradient: f32,
    pub n0_density: f32,
    pub n0_gradient: f32,
    pub sound_speed: f32,
    pub density: f32,
    pub collision_distance: f32,
    pub restitution: f32,
    pub fluid_mass: f32,
    pub wheel_mass: f32,
    pub viscosity: f32,
    pub lambda0: f32,
    pub wheel_inertia: f32,
    pub wheel_fixed: u32,
    pub search_margin: f32,
    pub wheel_friction: f32,
    pub wheel_load: f32,
    pub wheel_load_coefficient: f32,
    pub _pad: f32,
    /// The inflow's lattice (`InflowBody`); `inflow_layer` 0 without an inflow.
    pub inflow_origin: [f32; 3],
    pub inflow_columns: u32,
    pub inflow_across: [f32; 3],
    pub inflow_layer: u32,
    pub inflow_along: [f32; 3],
    pub has_drain: u32,
    pub inflow_velocity: [f32; 3],
    pub _pad1: f32,
    pub drain_min: [f32; 3],
    pub _pad2: f32,
    pub drain_max: [f32; 3],
    pub _pad3: f32,
    /// The walls as fields (`walls::WallField`), in lattice units; unused with wall particles.
    pub field_origin: [f32; 3],
    pub field_fold: f32,
    pub field_dims: [u32; 3],
    pub wall_layers: f32,
    pub tank_cells: [f32; 3],
    pub inverse_spacing: f32,
    /// The cell grid's first corner (m); the grid is `grid` cells of `cell_size`.
    pub grid_origin: [f32; 3],
    /// Tail cells after the `cell_count` real ones, for inactive particles by index.
    pub tail_cells: u32,
    /// Where the wall particles' part of `cell_start` begins.
    pub wall_table: u32,
    pub _pad4: [u32; 3],
}

/// Tail cells for `dynamic` moving particles (at least one).
pub fn tail_cells(dynamic: u32) -> u32 {
    dynamic.div_ceil(TAIL_BLOCK).max(1)
}

/// The uniform grid of cells over the domain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    pub origin: DVec3,
    pub cell_size: f64,
    pub dims: [u32; 3],
}

impl Grid {
    pub fn new(initial: &InitialState, constants: &Constants) -> Grid {
        let cell_size = CELL_FRACTION * constants.search_radius();
        let extent = initial.domain_max - initial.domain_min;
        let dims = [0, 1, 2].map(|a| ((extent[a] / cell_size).ceil() as u32).max(1));
        Grid {
            origin: initial.domain_min,
            cell_size,
            dims,
        }
    }

    pub fn cell_count(&self) -> u32 {
        self.dims.iter().product()
    }

    /// The cells of this grid that cover [lo, hi] grown by `margin` (at least one cell):
    /// the grid of a frame, on the lattice of the domain's grid (this one).
    pub fn covering(&self, lo: DVec3, hi: DVec3, margin: f64) -> Grid {
        if !lo.cmple(hi).all() {
            return Grid {
                dims: [1; 3],
                ..*self
            };
        }
        let last = DVec3::new(
            self.dims[0] as f64,
            self.dims[1] as f64,
            self.dims[2] as f64,
        ) - 1.0;
        let first = ((lo - margin - self.origin) / self.cell_size)
            .floor()
            .clamp(DVec3::ZERO, last);
        let end = ((hi + margin - self.origin) / self.cell_size)
            .floor()
            .clamp(first, last);
        let dims = end - first + 1.0;
        Grid {
            origin: self.origin + first * self.cell_size,
            cell_size: self.cell_size,
            dims: [dims.x as u32, dims.y as u32, dims.z as u32],
        }
    }

    /// The linear cell index of a point (x fastest), as `cell_count.wgsl` computes it in f32.
    pub fn cell_of(&self, p: DVec3) -> Option<u32> {
        let origin = self.origin.as_vec3();
        let size = self.cell_size as f32;
        let c = ((p.as_vec3() - origin) / size).floor();
        let inside = (0..3).all(|a| c[a] >= 0.0 && (c[a] as u32) < self.dims[a]);
        inside.then(|| {
            let [nx, ny, _] = self.dims;
            (c.z as u32 * ny + c.y as u32) * nx + c.x as u32
        })
    }
}

impl Scene {
    /// Cells of `grid` from now on (the tail cells and the walls' table stay).
    pub fn set_grid(&mut self, grid: &Grid) {
        self.grid_origin = grid.origin.as_vec3().to_array();
        self.grid = grid.dims;
        self.cell_count = grid.cell_count();
    }

    pub fn new(
        initial: &InitialState,
        constants: &Constants,
        grid: &Grid,
        dynamic_count: u32,
        wall_count: u32,
    ) -> Scene {
        let v = |d: DVec3| d.as_vec3().to_array();
        let wheel = initial.wheel.as_ref();
        let inflow = initial.inflow.as_ref();
        let field = initial.wall_field.as_deref();
        Scene {
            domain_min: v(initial.domain_min),
            cell_size: grid.cell_size as f32,
            domain_max: v(initial.domain_max),
            dt: 0.0,
            grid: grid.dims,
            cell_count: grid.cell_count(),
            gravity: v(constants.gravity),
            dynamic_count,
            wheel_centre: wheel.map_or([0.0; 3], |w| v(w.centre)),
            wheel_first: wheel.map_or(0, |w| w.first as u32),
            wheel_axis: wheel.map_or([0.0; 3], |w| v(w.axis)),
            wheel_count: wheel.map_or(0, |w| w.rest.len() as u32),
            wall_count,
            re_density: constants.re_density as f32,
            re_gradient: constants.re_gradient as f32,
            n0_density: constants.n0_density as f32,
            n0_gradient: constants.n0_gradient as f32,
            sound_speed: constants.sound_speed as f32,
            density: constants.density as f32,
            collision_distance: constants.collision_distance as f32,
            restitution: constants.restitution as f32,
            fluid_mass: constants.fluid_mass as f32,
            wheel_mass: wheel.map_or(0.0, |w| w.particle_mass as f32),
            viscosity: constants.viscosity as f32,
            lambda0: constants.lambda0 as f32,
            wheel_inertia: wheel.map_or(1.0, |w| w.inertia as f32),
            wheel_fixed: wheel.is_some_and(|w| w.fixed) as u32,
            search_margin: (SEARCH_MARGIN * constants.spacing) as f32,
            wheel_friction: wheel.map_or(0.0, |w| w.friction_torque as f32),
            wheel_load: wheel.map_or(0.0, |w| w.load_torque as f32),
            wheel_load_coefficient: wheel.map_or(0.0, |w| w.load_coefficient as f32),
            _pad: 0.0,
            inflow_origin: inflow.map_or([0.0; 3], |f| v(f.origin)),
            inflow_columns: inflow.map_or(1, |f| f.columns),
            inflow_across: inflow.map_or([0.0; 3], |f| v(f.across)),
            inflow_layer: inflow.map_or(0, |f| f.layer),
            inflow_along: inflow.map_or([0.0; 3], |f| v(f.along)),
            has_drain: initial.drain.is_some() as u32,
            inflow_velocity: inflow.map_or([0.0; 3], |f| v(f.velocity)),
            _pad1: 0.0,
            drain_min: initial.drain.map_or([0.0; 3], |d| v(d.0)),
            _pad2: 0.0,
            drain_max: initial.drain.map_or([0.0; 3], |d| v(d.1)),
            _pad3: 0.0,
            field_origin: field.map_or([0.0; 3], |f| v(f.origin)),
            field_fold: field.map_or(0.0, |f| f.fold.fold as f32),
            field_dims: field.map_or([0; 3], |f| f.dims.map(|d| d as u32)),
            wall_layers: initial.tank.layers as f32,
            tank_cells: initial.tank.cells.map(|n| n as f32),
            inverse_spacing: (1.0 / constants.spacing) as f32,
            grid_origin: v(grid.origin),
            tail_cells: tail_cells(dynamic_count),
            wall_table: grid.cell_count() + tail_cells(dynamic_count) + 1,
            _pad4: [0; 3],
        }
    }
}
