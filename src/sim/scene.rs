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

/// Where the water is dense, a frame's cells are this many times thinner along x: each row
/// of a search then trims its chord of the sphere more finely (for an interior particle 328
/// candidates instead of 374 for the number density, 36 instead of 47 for the collisions),
/// for twice the cells (docs/PERFORMANCE.md, "Stop 31").
pub const X_SPLIT: u32 = 2;

/// Active particles per cell of side `CELL_FRACTION` re from which a frame's grid is split
/// along x. In sparser water the grid's work per cell costs more than the candidates save:
/// `cross` (0.15 to 0.27 a cell) runs 22 % slower split, the dam break (0.29 once spread,
/// 2 at the start) and `x` (about 0.5) 5 to 9 % faster (docs/PERFORMANCE.md, "Stop 31").
pub const SPLIT_OCCUPANCY: f64 = 0.4;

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
    /// The cells' side along x (`Grid::size`); `cell_size` is the side along y and z.
    pub cell_size_x: f32,
    /// The inflow's lattice (`InflowBody`); `inflow_layer` 0 without an inflow.
    pub inflow_origin: [f32; 3],
    pub inflow_columns: u32,
    pub inflow_across: [f32; 3],
    pub inflow_layer: u32,
    pub inflow_along: [f32; 3],
    pub has_drain: u32,
    pub inflow_velocity: [f32; 3],
    pub inflow_rows: u32,
    pub drain_min: [f32; 3],
    pub _pad2: f32,
    pub drain_max: [f32; 3],
    pub _pad3: f32,
    /// The walls as fields (`walls::WallField`), in lattice units; unused with wall particles.
    pub field_origin: [f32; 3],
    pub field_fold: f32,
    pub field_dims: [u32; 3],
    pub wall_layers: f32,
    /// The tank's inner size (l0) and the walls' lattice: its period (the cube's side, l0)
    /// and how far each long axis's far end folds (`walls::Fold`).
    pub tank_interior: [f32; 3],
    pub inverse_spacing: f32,
    pub field_shift: [f32; 3],
    pub lattice_side: f32,
    /// The cell grid's first corner (m); the grid is `grid` cells of `cell_size`.
    pub grid_origin: [f32; 3],
    /// Tail cells after the `cell_count` real ones, for inactive particles by index.
    pub tail_cells: u32,
    /// Where the wall particles' part of `cell_start` begins.
    pub wall_table: u32,
    /// The lattice's first site from the inner corner, in cube sides (`Packing`).
    pub lattice_first: f32,
    pub _pad4: u32,
    /// The walls' field's samples per l0.
    pub field_samples: f32,
}

/// Tail cells for `dynamic` moving particles (at least one).
pub fn tail_cells(dynamic: u32) -> u32 {
    dynamic.div_ceil(TAIL_BLOCK).max(1)
}

/// The uniform grid of cells over the domain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    pub origin: DVec3,
    /// The cells' side along y and z, and along x times `split`.
    pub cell_size: f64,
    /// 1, or `X_SPLIT` where the frame's water is dense (`Grid::fitted`).
    pub split: u32,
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
            split: 1,
            dims,
        }
    }

    /// The cells' sides.
    pub fn size(&self) -> DVec3 {
        DVec3::new(
            self.cell_size / f64::from(self.split),
            self.cell_size,
            self.cell_size,
        )
    }

    pub fn cell_count(&self) -> u32 {
        self.dims.iter().product()
    }

    /// The most cells a frame's grid over this domain's grid holds: split where the grid is
    /// fitted (walls as fields), the domain's own with wall particles.
    pub fn most_cells(&self, walls_are_fields: bool) -> u32 {
        self.cell_count() * if walls_are_fields { X_SPLIT } else { 1 }
    }

    /// The cells of this grid, each split in `split` along x, that cover [lo, hi] grown by
    /// `margin` (at least one cell): the grid of a frame, on the lattice of the domain's
    /// grid (this one, unsplit).
    pub fn covering(&self, lo: DVec3, hi: DVec3, margin: f64, split: u32) -> Grid {
        let lattice = Grid {
            split,
            dims: [self.dims[0] * split, self.dims[1], self.dims[2]],
            ..*self
        };
        if !lo.cmple(hi).all() {
            return Grid {
                dims: [1; 3],
                ..lattice
            };
        }
        let last = DVec3::from(lattice.dims.map(f64::from)) - 1.0;
        let size = lattice.size();
        let first = ((lo - margin - self.origin) / size)
            .floor()
            .clamp(DVec3::ZERO, last);
        let end = ((hi + margin - self.origin) / size)
            .floor()
            .clamp(first, last);
        let dims = end - first + 1.0;
        Grid {
            origin: self.origin + first * size,
            dims: [dims.x as u32, dims.y as u32, dims.z as u32],
            ..lattice
        }
    }

    /// The frame's grid over [lo, hi] grown by `margin` for `active` particles: split along
    /// x where they hold at least `SPLIT_OCCUPANCY` a cell of the unsplit grid.
    pub fn fitted(&self, lo: DVec3, hi: DVec3, margin: f64, active: u32) -> Grid {
        let unsplit = self.covering(lo, hi, margin, 1);
        let dense = f64::from(active) >= SPLIT_OCCUPANCY * f64::from(unsplit.cell_count());
        if dense {
            self.covering(lo, hi, margin, X_SPLIT)
        } else {
            unsplit
        }
    }

    /// The linear cell index of a point (x fastest), as `cell_count.wgsl` computes it in f32.
    pub fn cell_of(&self, p: DVec3) -> Option<u32> {
        let origin = self.origin.as_vec3();
        let c = ((p.as_vec3() - origin) / self.size().as_vec3()).floor();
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
        self.cell_size_x = grid.size().x as f32;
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
        let packing = initial.tank.packing;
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
            cell_size_x: grid.size().x as f32,
            inflow_origin: inflow.map_or([0.0; 3], |f| v(f.origin)),
            inflow_columns: inflow.map_or(1, |f| f.columns),
            inflow_across: inflow.map_or([0.0; 3], |f| v(f.across)),
            inflow_layer: inflow.map_or(0, |f| f.layer),
            inflow_along: inflow.map_or([0.0; 3], |f| v(f.along)),
            has_drain: initial.drain.is_some() as u32,
            inflow_velocity: inflow.map_or([0.0; 3], |f| v(f.velocity)),
            inflow_rows: inflow.map_or(1, |f| f.rows),
            drain_min: initial.drain.map_or([0.0; 3], |d| v(d.0)),
            _pad2: 0.0,
            drain_max: initial.drain.map_or([0.0; 3], |d| v(d.1)),
            _pad3: 0.0,
            field_origin: field.map_or([0.0; 3], |f| v(f.origin)),
            field_fold: field.map_or(0.0, |f| f.fold.fold as f32),
            field_dims: field.map_or([0; 3], |f| f.dims.map(|d| d as u32)),
            wall_layers: initial.tank.layers as f32,
            tank_interior: v(initial.tank.interior),
            inverse_spacing: (1.0 / constants.spacing) as f32,
            field_shift: field.map_or([0.0; 3], |f| v(f.fold.shift)),
            lattice_side: packing.period() as f32,
            grid_origin: v(grid.origin),
            tail_cells: tail_cells(dynamic_count),
            wall_table: grid.most_cells(field.is_some()) + tail_cells(dynamic_count) + 1,
            lattice_first: (packing.half_layer() / packing.period()) as f32,
            _pad4: 0,
            field_samples: field.map_or(0.0, |f| f.samples_per_spacing as f32),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn domain() -> Grid {
        Grid {
            origin: DVec3::new(-0.03, -0.03, -0.03),
            cell_size: 0.031,
            split: 1,
            dims: [20, 12, 8],
        }
    }

    #[test]
    fn a_split_grid_refines_the_unsplit_cells_along_x() {
        // Over the whole domain: the same rows, each x cell in X_SPLIT.
        let (lo, hi) = (DVec3::splat(-1.0), DVec3::splat(1.0));
        let unsplit = domain().covering(lo, hi, 0.0, 1);
        let split = domain().covering(lo, hi, 0.0, X_SPLIT);
        assert_eq!(unsplit, domain());
        assert_eq!(split.origin, unsplit.origin);
        let [nx, ny, nz] = unsplit.dims;
        assert_eq!(split.dims, [nx * X_SPLIT, ny, nz]);
        for k in 0..500 {
            let t = DVec3::new(k as f64 / 499.0, (k % 7) as f64 / 6.5, (k % 5) as f64 / 4.5);
            let p = domain().origin + t * DVec3::new(0.62, 0.372, 0.248) * 0.999;
            let (a, b) = (unsplit.cell_of(p).unwrap(), split.cell_of(p).unwrap());
            assert_eq!(a / nx, b / (nx * X_SPLIT), "row of {p}");
            assert_eq!(a % nx, (b % (nx * X_SPLIT)) / X_SPLIT, "x cell of {p}");
        }
        // Fitted to a box: on that lattice, and covering the box.
        let (lo, hi) = (DVec3::new(0.05, 0.0, 0.01), DVec3::new(0.3, 0.1, 0.12));
        let fitted = domain().covering(lo, hi, 0.02, X_SPLIT);
        let cells = (fitted.origin - domain().origin) / fitted.size();
        assert!(
            (cells - cells.round()).abs().max_element() < 1e-9,
            "{cells}"
        );
        let end = fitted.origin + fitted.size() * DVec3::from(fitted.dims.map(f64::from));
        assert!(fitted.origin.cmple(lo - 0.02).all() && end.cmpge(hi + 0.02).all());
    }

    #[test]
    fn only_dense_water_gets_the_split_grid() {
        let (lo, hi) = (DVec3::ZERO, DVec3::splat(0.1));
        let cells = domain().covering(lo, hi, 0.0, 1).cell_count();
        let at = |occupancy: f64| {
            let active = (occupancy * f64::from(cells)).ceil() as u32;
            domain().fitted(lo, hi, 0.0, active).split
        };
        assert_eq!(at(SPLIT_OCCUPANCY * 0.9), 1);
        assert_eq!(at(SPLIT_OCCUPANCY), X_SPLIT);
    }
}
