//! What the walls give a fluid particle, as fields of its position, sampled once per scene
//! on a grid over the walls that passes through the lattice's sites (l0 / 4 on the cubic
//! lattice, `Packing::field_samples`) and interpolated trilinearly (`shaders/common.wgsl`
//! does the same on the GPU). For a particle at x and wall sites r_j, with x_j = r_j - x:
//!
//! - `density`: n_w(x) = sum_j w(|x_j|), the walls' share of the number density (eq. 4);
//! - `gradient`: V(x) = sum_j x_j / |x_j|^2 w_grad(|x_j|);
//! - `hydrostatic`: H(x) = sum_j (g . x_j) x_j / |x_j|^2 w_grad(|x_j|);
//! - `side_moment`: with `physics.wall_weight = "floor"`, H sums the floor's sites only
//!   and this is the side walls' share of the vertical moment, sum_j (g^ . x_j)^2 /
//!   |x_j|^2 w_grad(|x_j|) over their sites (g^ = g / |g|), which the water's own vertical
//!   gradient then stands in for (`shaders/pressure_gradient.wgsl`); zero otherwise.
//!
//! With the wall's pressure extrapolated from the water around the particle, P_j = P~_i +
//! f_i rho0 g . x_j (in the manner of Adami et al. 2012; `shaders/pressure_gradient.wgsl`
//! says how P~_i and the head fraction f_i come from the water), the walls' terms of eq. 9
//! are linear in those sums: sum_j (P_j - Pmin_i) x_j / r^2 w = (P~_i - Pmin_i) V +
//! f_i rho0 H. The long axes of the tank are folded (`TankLattice::folded`), so the grid
//! is the same size for any tank.

use super::{Fold, TankLattice};
use crate::physics::Constants;
use crate::scenario::{DensityWeight, WallWeight};
use glam::DVec3;

/// The walls' sums at one point, in lattice units (V in 1 / l0; n_w and H are scale-free).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WallSample {
    pub density: f64,
    pub gradient: DVec3,
    pub hydrostatic: DVec3,
    pub side_moment: f64,
}

impl WallSample {
    fn scaled_add(&mut self, other: &WallSample, weight: f64) {
        self.density += weight * other.density;
        self.gradient += weight * other.gradient;
        self.hydrostatic += weight * other.hydrostatic;
        self.side_moment += weight * other.side_moment;
    }
}

/// What a field depends on besides the tank: the weights' radii (in l0) and kind, and g.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Method {
    re_density: f64,
    re_gradient: f64,
    weight: DensityWeight,
    gravity: DVec3,
    wall_weight: WallWeight,
}

impl Method {
    fn of(c: &Constants) -> Method {
        Method {
            re_density: c.re_density / c.spacing,
            re_gradient: c.re_gradient / c.spacing,
            weight: c.density_weight,
            gravity: c.gravity,
            wall_weight: c.wall_weight,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct WallField {
    method: Method,
    pub fold: Fold,
    /// Samples per lattice unit (`Packing::field_samples`).
    pub samples_per_spacing: f64,
    /// The first sample's position (lattice units, in the folded tank).
    pub origin: DVec3,
    /// Samples along x, y, z; x fastest.
    pub dims: [usize; 3],
    pub samples: Vec<WallSample>,
}

/// The walls' sums at `x` by the sites themselves (what wall particles would give).
pub fn exact(tank: &TankLattice, constants: &Constants, x: DVec3) -> WallSample {
    let l0 = constants.spacing;
    let (re_n, re_g) = (constants.re_density / l0, constants.re_gradient / l0);
    let g = constants.gravity;
    let floor_only = constants.floor_holds_weight();
    let mut s = WallSample::default();
    tank.for_each_site_near(x, re_n.max(re_g), |site| {
        let offset = site - x;
        let r = offset.length();
        // Weights are scale-free: w(r l0; re l0) = w(r; re).
        s.density += crate::physics::density_weight(constants.density_weight, r, re_n);
        let w = crate::physics::gradient_weight(r, re_g);
        if w > 0.0 {
            s.gradient += offset * (w / (r * r));
            // The floor's sites lie below the tank's inner floor, y = 0.
            if !floor_only || site.y < 0.0 {
                s.hydrostatic += offset * (g.dot(offset) * w / (r * r));
            } else {
                s.side_moment += g.normalize_or_zero().dot(offset).powi(2) * w / (r * r);
            }
        }
    });
    s
}

impl WallField {
    /// Sample the walls of `tank` for a method with these constants.
    pub fn new(tank: &TankLattice, constants: &Constants) -> WallField {
        let l0 = constants.spacing;
        let reach = constants.re_density.max(constants.re_gradient) / l0;
        // Sums within `reach` of a point are the same in the folded tank (fold - period +
        // half a layer >= reach: 1/2 on the cubic lattice).
        let packing = tank.packing;
        let (short, fold) = tank.folded((reach + packing.period() - packing.half_layer()).ceil());
        let margin = short.layers as f64 + 1.0;
        // Samples on the lattice's sites, where the water starts (on the cubic lattice at
        // whole and half spacings from -margin).
        let samples_per_spacing = packing.field_samples();
        let step = 1.0 / samples_per_spacing;
        let half_layer = packing.half_layer();
        let origin = DVec3::splat(half_layer - step * ((margin + half_layer) / step).ceil());
        let n = short.interior;
        let top = DVec3::new(n.x + margin, n.y + reach.ceil() + 1.0, n.z + margin);
        let dims = [0, 1, 2].map(|a| ((top[a] - origin[a]) * samples_per_spacing) as usize + 1);
        let point = |n: usize| {
            let (x, y, z) = (n % dims[0], n / dims[0] % dims[1], n / (dims[0] * dims[1]));
            origin + DVec3::new(x as f64, y as f64, z as f64) / samples_per_spacing
        };
        let count = dims.iter().product::<usize>();
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        let chunk = count.div_ceil(threads);
        let mut samples = vec![WallSample::default(); count];
        std::thread::scope(|scope| {
            for (k, part) in samples.chunks_mut(chunk).enumerate() {
                scope.spawn(move || {
                    for (n, sample) in part.iter_mut().enumerate() {
                        *sample = exact(&short, constants, point(k * chunk + n));
                    }
                });
            }
        });
        WallField {
            method: Method::of(constants),
            fold,
            samples_per_spacing,
            origin,
            dims,
            samples,
        }
    }

    /// Whether the field holds for a method with these constants.
    pub fn built_for(&self, constants: &Constants) -> bool {
        self.method == Method::of(constants)
    }

    /// The sums at `x` (lattice units, in the real tank), interpolated; zero off the grid.
    pub fn sample(&self, x: DVec3) -> WallSample {
        let u = (self.fold.apply(x) - self.origin) * self.samples_per_spacing;
        let base = u.floor();
        let t = u - base;
        let mut s = WallSample::default();
        for corner in 0..8 {
            let offset = [corner & 1, (corner >> 1) & 1, corner >> 2];
            let mut weight = 1.0;
            let mut index = 0;
            let mut stride = 1;
            for a in 0..3 {
                let i = base[a] as i64 + offset[a] as i64;
                if i < 0 || i >= self.dims[a] as i64 {
                    return WallSample::default();
                }
                weight *= if offset[a] == 1 { t[a] } else { 1.0 - t[a] };
                index += i as usize * stride;
                stride *= self.dims[a];
            }
            s.scaled_add(&self.samples[index], weight);
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Physics;

    #[test]
    fn samples_at_grid_points_are_the_exact_sums() {
        let constants = Constants::new(&Physics::default(), 0.01);
        let tank = TankLattice::cubic([30, 20, 12], 3);
        let field = WallField::new(&tank, &constants);
        assert!(field.samples.len() < 300_000, "{:?}", field.dims);
        // Off the fold's cut, on grid points: exact up to rounding.
        for x in [
            DVec3::new(0.5, 0.5, 0.5),
            DVec3::new(1.25, 0.75, 6.0),
            DVec3::new(29.5, 19.75, 11.5),
        ] {
            let (a, b) = (field.sample(x), exact(&tank, &constants, x));
            assert!((a.density - b.density).abs() < 1e-9, "{x}: {a:?} vs {b:?}");
            assert!((a.gradient - b.gradient).length() < 1e-9, "{x}");
            assert!((a.hydrostatic - b.hydrostatic).length() < 1e-9, "{x}");
        }
        // A lattice site on the floor, away from the sides: the walls are the layers below
        // it, under half of its neighbourhood (measured 7.18 of n0 = 24.33).
        let floor = exact(&tank, &constants, DVec3::new(15.5, 0.5, 6.5));
        assert!(
            floor.density > 0.25 * constants.n0_density
                && floor.density < 0.5 * constants.n0_density,
            "{floor:?}"
        );
        assert!(floor.gradient.y < 0.0 && floor.gradient.x.abs() < 1e-12);
    }
}

#[cfg(test)]
mod floor_weight {
    use super::*;
    use crate::scenario::Physics;

    /// With `wall_weight = "floor"` H leaves out the side walls' sites, and what it leaves
    /// out along g is |g| times the side walls' vertical moment, which is zero where only
    /// the floor is in reach; n_w and V do not change.
    #[test]
    fn the_side_walls_vertical_share_moves_from_h_to_their_moment() {
        let shared = Constants::new(&Physics::default(), 0.01);
        let floor = Constants::new(
            &Physics {
                wall_weight: WallWeight::Floor,
                ..Physics::default()
            },
            0.01,
        );
        let tank = TankLattice::cubic([30, 20, 12], 3);
        let down = shared.gravity.normalize();
        let g = shared.gravity.length();
        for x in [
            DVec3::new(0.5, 8.5, 6.0),
            DVec3::new(15.2, 10.0, 0.7),
            DVec3::new(0.6, 0.5, 0.5),
            DVec3::new(29.4, 1.3, 6.0),
            DVec3::new(15.5, 0.5, 6.5),
        ] {
            let (a, b) = (exact(&tank, &shared, x), exact(&tank, &floor, x));
            assert_eq!((a.density, a.gradient), (b.density, b.gradient), "{x}");
            assert_eq!(a.side_moment, 0.0);
            let moved = (a.hydrostatic - b.hydrostatic).dot(down);
            assert!(
                (moved - g * b.side_moment).abs() < 1e-9,
                "{x}: {moved} vs {b:?}"
            );
        }
        // On the floor, away from the sides: only floor sites, so nothing moves.
        let middle = exact(&tank, &floor, DVec3::new(15.5, 0.5, 6.5));
        assert_eq!(middle.side_moment, 0.0);
        // Beside a side wall, far above the floor: the side wall's share is all of it.
        let side = exact(&tank, &floor, DVec3::new(0.5, 8.5, 6.0));
        // Its sites at one and two spacings out give 0.77 (a sixth of the whole, 3 / n0 of it).
        assert!(
            side.side_moment > 0.5 && side.hydrostatic.length() == 0.0,
            "{side:?}"
        );
        assert!(
            exact(&tank, &shared, DVec3::new(0.5, 8.5, 6.0))
                .hydrostatic
                .dot(down)
                > 1.0
        );
    }
}

#[cfg(test)]
mod interpolation {
    use super::*;
    use crate::scenario::Physics;

    /// Worst and RMS interpolation errors of density, V and H over random points of a box
    /// (lattice units) inside the tank, against the exact sums over the sites.
    fn errors(
        field: &WallField,
        tank: &TankLattice,
        c: &Constants,
        lo: DVec3,
        hi: DVec3,
    ) -> [(f64, f64); 3] {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut worst = [(0.0f64, 0.0f64); 3];
        let count = 4000;
        for _ in 0..count {
            let x = lo + (hi - lo) * DVec3::new(next(), next(), next());
            let (a, b) = (field.sample(x), exact(tank, c, x));
            let e = [
                (a.density - b.density).abs(),
                (a.gradient - b.gradient).length(),
                (a.hydrostatic - b.hydrostatic).length(),
            ];
            for k in 0..3 {
                worst[k].0 = worst[k].0.max(e[k]);
                worst[k].1 += e[k] * e[k] / count as f64;
            }
        }
        worst.map(|(m, s)| (m, s.sqrt()))
    }

    #[test]
    fn the_fcc_field_gives_the_fcc_walls_sums_to_interpolation_error() {
        let physics = Physics {
            packing: crate::scenario::Packing::Fcc,
            ..Physics::default()
        };
        let c = Constants::new(&physics, 0.01);
        let tank = TankLattice {
            packing: physics.packing,
            interior: physics.packing.interior([0.3, 0.2, 0.12], 0.01),
            layers: 3,
        };
        let field = WallField::new(&tank, &c);
        // Where fluid particles are, at least half a layer (0.4 l0) from the faces; the far
        // corner lies past the folds of x and z. Measured worst (RMS) errors at 3.78 samples
        // per l0, in n0: n_w 0.0053 (0.0017) at a flat floor, 0.0080 (0.0028) at an edge,
        // 0.0092 (0.0037) in the far corner, 0.0048 (0.0010) at the rim; V within 0.12 / l0,
        // H within 2.3 % of |g| n0 / 3. Bounds: a little above.
        let h_scale = c.gravity.length() * c.n0_gradient / 3.0;
        let n = tank.interior;
        for (place, lo, hi) in [
            (
                "flat floor",
                DVec3::new(8.0, 0.4, 5.0),
                DVec3::new(20.0, 3.0, 7.0),
            ),
            ("edge", DVec3::new(0.4, 0.4, 5.0), DVec3::new(3.0, 3.0, 7.0)),
            (
                "far corner",
                DVec3::new(n.x - 3.0, 0.4, n.z - 3.0),
                DVec3::new(n.x - 0.4, 3.0, n.z - 0.4),
            ),
            (
                "rim",
                DVec3::new(0.4, n.y - 2.0, 5.0),
                DVec3::new(3.0, n.y + 2.0, 7.0),
            ),
        ] {
            let [d, v, h] = errors(&field, &tank, &c, lo, hi);
            eprintln!("fcc {place}: n_w {d:?}, V {v:?}, H {h:?} (worst, RMS)");
            assert!(d.0 < 0.01 * c.n0_density, "{place}: n_w off by {d:?}");
            assert!(d.1 < 0.004 * c.n0_density, "{place}: n_w off by {d:?}");
            assert!(v.0 < 0.15, "{place}: V off by {v:?}");
            assert!(h.0 < 0.04 * h_scale, "{place}: H off by {h:?}");
        }
    }

    #[test]
    fn the_field_gives_the_wall_particles_sums_to_interpolation_error() {
        let c = Constants::new(&Physics::default(), 0.01);
        let tank = TankLattice::cubic([30, 20, 12], 3);
        let field = WallField::new(&tank, &c);
        // Where fluid particles are: inside the tank, at least half a spacing from its faces
        // (a spacing from the nearest wall site). Measured worst (RMS) errors at l0 / 4, in
        // n0: n_w 0.0039 (0.0014) at a flat floor, 0.0064 (0.0023) at an edge, 0.0076
        // (0.0030) in a corner, 0.0038 (0.0008) at the rim; V within 0.072 (2.6 % of its
        // largest, 2.7 / l0), H within 1.6 % of |g| n0 / 3. Bounds: a little above.
        let h_scale = c.gravity.length() * c.n0_gradient / 3.0;
        for (place, lo, hi, density) in [
            (
                "flat floor",
                DVec3::new(8.0, 0.5, 5.0),
                DVec3::new(20.0, 3.0, 7.0),
                0.005,
            ),
            (
                "edge",
                DVec3::new(0.5, 0.5, 5.0),
                DVec3::new(3.0, 3.0, 7.0),
                0.008,
            ),
            (
                "corner",
                DVec3::new(0.5, 0.5, 0.5),
                DVec3::new(3.0, 3.0, 3.0),
                0.009,
            ),
            (
                "rim",
                DVec3::new(0.5, 18.0, 5.0),
                DVec3::new(3.0, 22.0, 7.0),
                0.005,
            ),
        ] {
            let [n, v, h] = errors(&field, &tank, &c, lo, hi);
            eprintln!("{place}: n_w {n:?}, V {v:?}, H {h:?} (worst, RMS)");
            assert!(n.0 < density * c.n0_density, "{place}: n_w off by {n:?}");
            assert!(
                n.1 < 0.5 * density * c.n0_density,
                "{place}: n_w off by {n:?}"
            );
            assert!(v.0 < 0.04 * 2.8, "{place}: V off by {v:?}");
            assert!(h.0 < 0.04 * h_scale, "{place}: H off by {h:?}");
        }
    }
}

#[cfg(test)]
mod mirrored_density {
    use super::*;
    use crate::physics::WALL_SHARE_GUARD;
    use crate::scenario::{GradientForm, Packing, Physics};

    #[test]
    fn the_water_keeps_a_share_of_its_neighbourhood_well_above_the_guard_on_the_lattice() {
        // The compressible form's n_i = n_moving / (1 - n_w / n0) divides by the water's
        // share of the neighbourhood; its least on the lattice is at the site in a corner
        // of three walls. Measured: 0.33 on the cubic lattice, 0.25 on fcc; the guard
        // (0.05) is for a particle pressed into a wall. There, and anywhere on the lattice
        // at rest, the mirrored sum gives n0 as the plain one does.
        for packing in [Packing::Cubic, Packing::Fcc] {
            let physics = Physics {
                packing,
                gradient: GradientForm::Compressible,
                ..Physics::default()
            };
            let c = Constants::new(&physics, 0.01);
            let tank = TankLattice {
                packing,
                interior: packing.interior([0.2, 0.2, 0.2], 0.01),
                layers: 3,
            };
            let corner = DVec3::splat(packing.half_layer());
            let n_w = exact(&tank, &c, corner).density;
            let share = 1.0 - n_w / c.n0_density;
            assert!(share > 4.0 * WALL_SHARE_GUARD, "{packing:?}: share {share}");
            let moving = c.n0_density - n_w;
            let n = c.density_with_walls(moving, n_w);
            assert!((n / c.n0_density - 1.0).abs() < 1e-12, "{packing:?}: n {n}");
        }
    }
}
