//! The tank's walls: the lattice of wall sites the seed fills with three layers of
//! particles, and what those sites contribute to a fluid particle as functions of its
//! position alone (`field.rs`), so that a scene can leave the walls out of its particles
//! (`tank.boundary = "fields"`, docs/METHOD.md).
//!
//! Lengths here are in lattice units (multiples of l0) with the tank's inner corner at the
//! origin: inner cell (i, j, k) spans [i, i + 1) x [j, j + 1) x [k, k + 1) and its site, where a
//! particle starts, is at its centre.

mod field;

pub use field::{WallField, WallSample, SAMPLES_PER_SPACING};

use glam::DVec3;

/// The walls of a box tank: `layers` layers of sites on the floor and the four sides, up to
/// the rim (the top is open).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TankLattice {
    /// Inner cells along x, y (up), z.
    pub cells: [i64; 3],
    pub layers: i64,
}

impl TankLattice {
    /// Whether site (i, j, k) is a wall site: outside the inner box, within `layers` of it,
    /// not above the rim.
    pub fn is_wall(&self, [i, j, k]: [i64; 3]) -> bool {
        let [nx, ny, nz] = self.cells;
        let l = self.layers;
        let within =
            (-l..nx + l).contains(&i) && (-l..ny).contains(&j) && (-l..nz + l).contains(&k);
        let inside = (0..nx).contains(&i) && j >= 0 && (0..nz).contains(&k);
        within && !inside
    }

    /// Every wall site, z slowest and x fastest (the order of the seed's wall particles).
    pub fn sites(&self) -> Vec<[i64; 3]> {
        let [nx, ny, nz] = self.cells;
        let l = self.layers;
        let mut sites = Vec::new();
        for k in -l..nz + l {
            for j in -l..ny {
                for i in -l..nx + l {
                    if self.is_wall([i, j, k]) {
                        sites.push([i, j, k]);
                    }
                }
            }
        }
        sites
    }

    /// A site's centre, in lattice units.
    pub fn centre(site: [i64; 3]) -> DVec3 {
        DVec3::new(site[0] as f64, site[1] as f64, site[2] as f64) + 0.5
    }

    /// Calls `f(centre)` for every wall site within `radius` of `x` (lattice units).
    pub fn for_each_site_near(&self, x: DVec3, radius: f64, mut f: impl FnMut(DVec3)) {
        let lo = (x - radius - 0.5).ceil();
        let hi = (x + radius - 0.5).floor();
        for k in lo.z as i64..=hi.z as i64 {
            for j in lo.y as i64..=hi.y as i64 {
                for i in lo.x as i64..=hi.x as i64 {
                    let centre = TankLattice::centre([i, j, k]);
                    if self.is_wall([i, j, k]) && centre.distance_squared(x) < radius * radius {
                        f(centre);
                    }
                }
            }
        }
    }

    /// The same tank with every long axis shortened to `2 fold` cells (`fold` = K), and the
    /// map from a position in this tank to the position in the short one where the walls
    /// within `fold - 1/2` look the same: for radii up to `fold - 1/2`, a sum over the wall
    /// sites near `x` equals the same sum in the short tank near `folded(x)`.
    pub fn folded(&self, fold: i64) -> (TankLattice, Fold) {
        let short = self.cells.map(|n| n.min(2 * fold));
        (
            TankLattice {
                cells: short,
                layers: self.layers,
            },
            Fold {
                cells: self.cells,
                fold,
            },
        )
    }
}

/// Folds the middle of each axis longer than `2 fold` cells onto one cell (the lattice is
/// periodic there), and its far end next to it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fold {
    pub cells: [i64; 3],
    pub fold: i64,
}

impl Fold {
    pub fn apply(&self, x: DVec3) -> DVec3 {
        let mut u = x;
        for a in 0..3 {
            u[a] = fold_axis(x[a], self.cells[a] as f64, self.fold as f64);
        }
        u
    }
}

/// `shaders/common.wgsl`'s `fold_axis`, in f64.
fn fold_axis(x: f64, n: f64, k: f64) -> f64 {
    if n <= 2.0 * k || x < k {
        x
    } else if x > n - k {
        x - (n - 2.0 * k)
    } else {
        k - 1.0 + (x - x.floor())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TANK: TankLattice = TankLattice {
        cells: [20, 14, 9],
        layers: 3,
    };

    #[test]
    fn the_walls_are_the_shell_of_the_inner_box() {
        let sites = TANK.sites();
        let outer = (20 + 6) * (14 + 3) * (9 + 6);
        assert_eq!(sites.len() as i64, outer - 20 * 14 * 9);
        assert!(
            TANK.is_wall([-1, 5, 4]) && TANK.is_wall([19, -3, 8]) && TANK.is_wall([22, 13, 11])
        );
        assert!(
            !TANK.is_wall([0, 0, 0]) && !TANK.is_wall([-1, 14, 4]) && !TANK.is_wall([-4, 0, 0])
        );
    }

    #[test]
    fn sums_near_walls_are_the_same_in_the_folded_tank() {
        let (short, fold) = TANK.folded(4);
        assert_eq!(short.cells, [8, 8, 8]);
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
            let (a, b) = (sum(&TANK, x), sum(&short, u));
            assert!((a - b).abs() < 1e-12, "{x} -> {u}: {a} vs {b}");
        }
    }
}
