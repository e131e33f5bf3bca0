//! The lattice the water starts on, and whose number density is n0 (eq. 4): the seed's
//! simple cubic, one site per cell of side l0, or face-centred cubic at the same number of
//! particles per volume. The cubic lattice is not a stable packing of particles that push
//! each other apart: at rest it jiggles and slowly packs denser (docs/ACCURACY.md), the fcc
//! lattice holds (`physics.packing`).

use glam::DVec3;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum Packing {
    /// One site at the centre of every cube of side l0 (the seed's).
    #[default]
    Cubic,
    /// Face-centred cubic: four sites in every cube of side 4^(1/3) l0, each with twelve
    /// nearest neighbours at 1.12 l0; layers 0.79 l0 apart along every axis.
    Fcc,
}

/// The fcc cube's sites, in fractions of its side.
const FCC_BASIS: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [0.5, 0.5, 0.0],
    [0.5, 0.0, 0.5],
    [0.0, 0.5, 0.5],
];

impl Packing {
    /// The cube's side (l0) and its sites (fractions of the side): one site per l0^3.
    fn cube(self) -> (f64, &'static [[f64; 3]]) {
        match self {
            Packing::Cubic => (1.0, &[[0.0; 3]]),
            Packing::Fcc => (4f64.cbrt(), &FCC_BASIS),
        }
    }

    /// How far the first layer of sites lies from a wall face (l0): half the spacing of
    /// the layers, so that the lattice continued through the face puts the walls' first
    /// layer as far beyond it.
    pub fn half_layer(self) -> f64 {
        match self {
            Packing::Cubic => 0.5,
            Packing::Fcc => 0.25 * 4f64.cbrt(),
        }
    }

    /// The tank's inner size (l0) for `size` (m): whole layers of the lattice along every
    /// axis, at least one (whole cells for the cubic lattice, as the seed's).
    pub fn interior(self, size: [f64; 3], l0: f64) -> DVec3 {
        let layer = 2.0 * self.half_layer();
        DVec3::from(size.map(|x| (x / l0 / layer).round().max(1.0) * layer))
    }

    /// Samples per l0 of the walls' fields (`walls::WallField`), so that every site is a
    /// sample: 4 per l0 on the cubic lattice, 6 per cube side (3.78 per l0) on fcc, whose
    /// sites lie half a side apart along each axis.
    pub fn field_samples(self) -> f64 {
        match self {
            Packing::Cubic => 4.0,
            Packing::Fcc => 6.0 / self.period(),
        }
    }

    /// Sites in each cube of the lattice.
    pub fn sites_per_cube(self) -> usize {
        self.cube().1.len()
    }

    /// The cube's side (l0): the lattice's period along each axis.
    pub fn period(self) -> f64 {
        self.cube().0
    }

    /// Calls `f(site)` for every site of the lattice within `radius` of `x` (l0), z
    /// slowest and x fastest, the sites of one cube together.
    pub fn for_each_site_near(self, x: DVec3, radius: f64, mut f: impl FnMut(DVec3)) {
        let (side, basis) = self.cube();
        let first = self.half_layer() / side;
        // The basis reaches half a cube past the cube's corner under fcc.
        let spread = if basis.len() > 1 { 0.5 } else { 0.0 };
        let lo = ((x - radius) / side - first - spread).ceil();
        let hi = ((x + radius) / side - first).floor();
        let reach2 = radius * radius;
        for k in lo.z as i64..=hi.z as i64 {
            for j in lo.y as i64..=hi.y as i64 {
                for i in lo.x as i64..=hi.x as i64 {
                    let cube = DVec3::new(i as f64, j as f64, k as f64) + first;
                    for &b in basis {
                        let site = (cube + DVec3::from(b)) * side;
                        if site.distance_squared(x) < reach2 {
                            f(site);
                        }
                    }
                }
            }
        }
    }

    /// The site of cube (i, j, k) and basis offset `b`, in l0, the tank's inner corner at
    /// the origin (for the cubic lattice, the centre of cell (i, j, k)).
    fn site(self, [i, j, k]: [i64; 3], b: [f64; 3]) -> DVec3 {
        let (side, _) = self.cube();
        let first = self.half_layer() / side;
        (DVec3::new(i as f64, j as f64, k as f64) + DVec3::from(b) + first) * side
    }

    /// Every site in [lo, hi) (l0), z slowest and x fastest, the sites of one cube
    /// together.
    pub fn sites_in(self, lo: DVec3, hi: DVec3) -> Vec<DVec3> {
        let (side, basis) = self.cube();
        let first = (lo / side).floor().as_i64vec3() - 1;
        let last = (hi / side).ceil().as_i64vec3();
        let mut sites = Vec::new();
        for k in first.z..=last.z {
            for j in first.y..=last.y {
                for i in first.x..=last.x {
                    for &b in basis {
                        let p = self.site([i, j, k], b);
                        if p.cmpge(lo).all() && p.cmplt(hi).all() {
                            sites.push(p);
                        }
                    }
                }
            }
        }
        sites
    }

    /// The offsets (l0) from a site to every site of the cubes (i, j, k) with |i|, |j|,
    /// |k| <= reach of it, its own offset zero included, i slowest and k fastest.
    pub fn offsets(self, reach: i64) -> Vec<DVec3> {
        let (side, basis) = self.cube();
        let mut offsets = Vec::new();
        for i in -reach..=reach {
            for j in -reach..=reach {
                for k in -reach..=reach {
                    for &b in basis {
                        let cube = DVec3::new(i as f64, j as f64, k as f64);
                        offsets.push((cube + DVec3::from(b)) * side);
                    }
                }
            }
        }
        offsets
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::walls::TankLattice;

    #[test]
    fn the_walls_continue_the_lattice_through_every_face() {
        // The seed's walls: every cell within three layers outside the inner box, not
        // above the rim, in the seed's order.
        let tank = TankLattice::cubic([6, 5, 4], 3);
        let mut seed = Vec::new();
        for k in -3..7 {
            for j in -3..5 {
                for i in -3..9 {
                    let centre = DVec3::new(i as f64, j as f64, k as f64) + 0.5;
                    if tank.is_wall(centre) {
                        seed.push(centre);
                    }
                }
            }
        }
        assert_eq!(tank.sites(), seed);
        // Under fcc, water and walls together are one lattice: every site within 3 l0 of
        // the interior's floor and sides is a wall site or an inner one.
        let fcc = Packing::Fcc;
        let interior = fcc.interior([6.0, 5.0, 4.0], 1.0);
        let tank = TankLattice {
            packing: fcc,
            interior,
            layers: 3,
        };
        let walls = tank.sites();
        let inner = fcc.sites_in(DVec3::ZERO, interior);
        let all = fcc.sites_in(
            DVec3::new(-3.0, -3.0, -3.0),
            interior + DVec3::new(3.0, 0.0, 3.0),
        );
        assert_eq!(walls.len() + inner.len(), all.len());
        assert!(walls.iter().all(|w| !inner.contains(w)));
        // The walls' search finds the same sites.
        let mut near = Vec::new();
        tank.for_each_site_near(0.5 * interior, 50.0, |c| near.push(c));
        assert_eq!(near.len(), walls.len());
        assert!(near.iter().all(|c| walls.contains(c)));
        // Whole layers: the last inner layer lies half a layer from the far faces.
        let last = inner.iter().fold(DVec3::MIN, |m, p| m.max(*p));
        let gap = interior - last;
        assert!((gap - fcc.half_layer()).abs().max_element() < 1e-9, "{gap}");
    }

    #[test]
    fn both_lattices_hold_one_site_per_spacing_cubed() {
        // 30 fcc layers (15 cubes) along each axis, or 24 cubic cells: l0^3 a site exactly.
        for (packing, size, sites) in [(Packing::Cubic, 24.0, 13_824), (Packing::Fcc, 24.0, 13_500)]
        {
            let interior = packing.interior([size; 3], 1.0);
            let inside = packing.sites_in(DVec3::ZERO, interior);
            assert_eq!(inside.len(), sites, "{packing:?}");
            let volume = interior.x * interior.y * interior.z;
            assert!(
                (volume / sites as f64 - 1.0).abs() < 1e-12,
                "{packing:?}: {volume}"
            );
        }
    }

    #[test]
    fn the_fcc_lattice_has_twelve_nearest_neighbours_at_1_12_spacings() {
        let offsets = Packing::Fcc.offsets(2);
        let mut distances: Vec<f64> = offsets.iter().map(|o| o.length()).collect();
        distances.sort_by(f64::total_cmp);
        assert_eq!(distances[0], 0.0);
        let nearest = 2f64.sqrt() / 2.0 * 4f64.cbrt();
        assert!((nearest - 1.1225).abs() < 1e-4);
        assert!(distances[1..13].iter().all(|d| (d - nearest).abs() < 1e-12));
        assert!(distances[13] > nearest + 0.1);
    }

    #[test]
    fn the_first_layer_lies_half_a_layer_from_the_faces() {
        for packing in [Packing::Cubic, Packing::Fcc] {
            let sites = packing.sites_in(DVec3::ZERO, DVec3::splat(6.0));
            let lowest = sites.iter().map(|p| p.y).fold(f64::MAX, f64::min);
            assert!((lowest - packing.half_layer()).abs() < 1e-12, "{packing:?}");
        }
        // The cubic sites are the cell centres, in the seed's order.
        assert_eq!(
            Packing::Cubic.interior([0.41, 0.2, 0.05], 0.1),
            DVec3::new(4.0, 2.0, 1.0)
        );
        let cubic = Packing::Cubic.sites_in(DVec3::ZERO, DVec3::new(2.0, 1.0, 1.0));
        assert_eq!(cubic, [DVec3::splat(0.5), DVec3::new(1.5, 0.5, 0.5)]);
    }
}
