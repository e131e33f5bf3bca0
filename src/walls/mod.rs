//! The tank's walls: the lattice of wall sites the seed fills with three layers of
//! particles, and what those sites contribute to a fluid particle as functions of its
//! position alone (`field.rs`), so that a scene can leave the walls out of its particles
//! (`tank.boundary = "fields"`, docs/METHOD.md).
//!
//! Lengths here are in lattice units (multiples of l0) with the tank's inner corner at the
//! origin. The wall sites are the water's lattice (`Packing`) continued through the faces:
//! on the seed's cubic lattice, inner cell (i, j, k) spans [i, i + 1) x [j, j + 1) x
//! [k, k + 1) and its site, where a particle starts, is at its centre.

mod field;

pub use field::{WallField, WallSample};

use crate::scenario::Packing;
use glam::DVec3;

/// The walls of a box tank: `layers` spacings of sites on the floor and the four sides, up
/// to the rim (the top is open).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankLattice {
    pub packing: Packing,
    /// Inner size along x, y (up), z: whole layers of the packing.
    pub interior: DVec3,
    pub layers: i64,
}

impl TankLattice {
    /// The seed's cubic walls about `cells` inner cells.
    pub fn cubic(cells: [i64; 3], layers: i64) -> TankLattice {
        TankLattice {
            packing: Packing::Cubic,
            interior: DVec3::new(cells[0] as f64, cells[1] as f64, cells[2] as f64),
            layers,
        }
    }

    /// Whether the site at `c` is a wall site: outside the inner box, within `layers` of
    /// it, not above the rim.
    pub fn is_wall(&self, c: DVec3) -> bool {
        let n = self.interior;
        let l = self.layers as f64;
        let within = c.cmpge(DVec3::splat(-l)).all() && c.x < n.x + l && c.y < n.y && c.z < n.z + l;
        let inside = c.x >= 0.0 && c.x < n.x && c.y >= 0.0 && c.z >= 0.0 && c.z < n.z;
        within && !inside
    }

    /// Every wall site, z slowest and x fastest (the order of the seed's wall particles),
    /// the sites of one cube of the lattice together: the water's lattice continued through
    /// the faces, the wall particles that continue it.
    pub fn sites(&self) -> Vec<DVec3> {
        let (n, l) = (self.interior, self.layers as f64);
        let mut sites = self
            .packing
            .sites_in(DVec3::splat(-l), DVec3::new(n.x + l, n.y, n.z + l));
        sites.retain(|&c| self.is_wall(c));
        sites
    }

    /// Calls `f(centre)` for every wall site within `radius` of `x` (lattice units).
    pub fn for_each_site_near(&self, x: DVec3, radius: f64, mut f: impl FnMut(DVec3)) {
        self.packing.for_each_site_near(x, radius, |site| {
            if self.is_wall(site) {
                f(site);
            }
        });
    }

    /// The same tank with every long axis shortened to between `2 fold` and `2 fold` plus
    /// one period of the lattice, and the map from a position in this tank to the position
    /// in the short one where the walls look the same: for radii up to `fold` - period +
    /// half a layer, a sum over the wall sites near `x` equals the same sum in the short
    /// tank near `folded(x)`.
    pub fn folded(&self, fold: f64) -> (TankLattice, Fold) {
        let period = self.packing.period();
        let shift = self.interior.to_array().map(|n| {
            if n < 2.0 * fold + period {
                0.0
            } else {
                period * ((n - 2.0 * fold) / period).floor()
            }
        });
        let shift = DVec3::from(shift);
        (
            TankLattice {
                interior: self.interior - shift,
                ..*self
            },
            Fold {
                interior: self.interior,
                fold,
                period,
                shift,
            },
        )
    }
}

/// Folds the middle of each axis longer than `2 fold` plus a period onto one period of the
/// lattice, and its far end next to it, `shift` (whole periods) nearer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fold {
    pub interior: DVec3,
    pub fold: f64,
    pub period: f64,
    pub shift: DVec3,
}

impl Fold {
    pub fn apply(&self, x: DVec3) -> DVec3 {
        let mut u = x;
        for a in 0..3 {
            u[a] = self.axis(x[a], self.interior[a], self.shift[a]);
        }
        u
    }

    /// `shaders/common.wgsl`'s `fold_axis`, in f64.
    fn axis(&self, x: f64, n: f64, shift: f64) -> f64 {
        let (k, p) = (self.fold, self.period);
        if shift == 0.0 || x < k {
            x
        } else if x > n - k {
            x - shift
        } else {
            k - p + ((x - k) - p * ((x - k) / p).floor())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tank() -> TankLattice {
        TankLattice::cubic([20, 14, 9], 3)
    }

    #[test]
    fn the_walls_are_the_shell_of_the_inner_box() {
        let tank = tank();
        let sites = tank.sites();
        let outer = (20 + 6) * (14 + 3) * (9 + 6);
        assert_eq!(sites.len() as i64, outer - 20 * 14 * 9);
        let wall = |i: f64, j: f64, k: f64| tank.is_wall(DVec3::new(i, j, k) + 0.5);
        assert!(wall(-1.0, 5.0, 4.0) && wall(19.0, -3.0, 8.0) && wall(22.0, 13.0, 11.0));
        assert!(!wall(0.0, 0.0, 0.0) && !wall(-1.0, 14.0, 4.0) && !wall(-4.0, 0.0, 0.0));
    }

    #[test]
    fn sums_near_walls_are_the_same_in_the_folded_tank() {
        let tank = tank();
        let (short, fold) = tank.folded(4.0);
        assert_eq!(short.interior, DVec3::splat(8.0));
        let sum = |tank: &TankLattice, x: DVec3| {
            let mut s = 0.0;
            tank.for_each_site_near(x, 3.5, |c| s += 1.0 / (1.0 + c.distance_squared(x)));
            s
        };
        for x in [
            DVec3::new(0.3, 0.6, 0.5),
            DVec3::new(9.7, 0.2, 4.5),
            DVec3::new(19.6, 13.8, 8.9),
            DVec3::new(10.25, 7.75, 4.5),
            DVec3::new(5.5, 12.9, -0.4),
            DVec3::new(15.1, 16.0, 2.0),
        ] {
            let u = fold.apply(x);
            let (a, b) = (sum(&tank, x), sum(&short, u));
            assert!((a - b).abs() < 1e-12, "{x} -> {u}: {a} vs {b}");
        }
    }

    #[test]
    fn fcc_sums_near_walls_are_the_same_in_the_folded_tank() {
        // Whole fcc layers, an odd count along z: each long axis folds by whole periods
        // (cubes of 4^(1/3) l0), so its far wall keeps its place in the lattice.
        let tank = TankLattice {
            packing: Packing::Fcc,
            interior: Packing::Fcc.interior([20.0, 14.0, 9.0], 1.0),
            layers: 3,
        };
        let radius = 3.5;
        let fold = (radius + tank.packing.period() - tank.packing.half_layer()).ceil();
        let (short, folding) = tank.folded(fold);
        let period = tank.packing.period();
        for a in 0..3 {
            let (n, m) = (tank.interior[a], short.interior[a]);
            let periods = (n - m) / period;
            assert!((periods - periods.round()).abs() < 1e-9 && m < 2.0 * fold + period);
        }
        let sum = |tank: &TankLattice, x: DVec3| {
            let (mut s, mut count) = (0.0, 0);
            tank.for_each_site_near(x, radius, |c| {
                s += 1.0 / (1.0 + c.distance_squared(x));
                count += 1;
            });
            (s, count)
        };
        let n = tank.interior;
        let mut near_walls = 0;
        for x in [
            DVec3::new(0.3, 0.6, 0.5),
            DVec3::new(9.7, 0.2, 4.5),
            n - DVec3::new(0.4, 0.2, 0.1),
            DVec3::new(10.25, 7.75, 4.5),
            DVec3::new(5.5, n.y - 1.1, -0.4),
            DVec3::new(15.1, 16.0, 2.0),
            DVec3::new(n.x + 1.0, 3.3, n.z - 2.0),
        ] {
            let u = folding.apply(x);
            let (a, b) = (sum(&tank, x), sum(&short, u));
            assert!((a.0 - b.0).abs() < 1e-12, "{x} -> {u}: {a:?} vs {b:?}");
            near_walls += usize::from(a.1 > 0);
        }
        assert_eq!(near_walls, 6);
    }
}
