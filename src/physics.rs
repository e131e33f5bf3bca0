//! The method's constants and weight functions (seed eqs. 2-4, 8), shared by the GPU passes
//! and the f64 reference so that both use the same numbers.

use crate::scenario::{DensityWeight, GradientForm, Packing, Physics, WallWeight};
use glam::DVec3;

/// Space dimension d of eq. 9.
pub const DIMENSION: f64 = 3.0;

/// Every number a step needs, in SI units (radii in metres, not in l0).
#[derive(Debug, Clone, PartialEq)]
pub struct Constants {
    pub spacing: f64,
    pub gravity: DVec3,
    pub density: f64,
    /// m = rho0 l0^3 of a fluid (and wall) particle.
    pub fluid_mass: f64,
    pub sound_speed: f64,
    pub viscosity: f64,
    pub re_gradient: f64,
    pub re_density: f64,
    pub density_weight: DensityWeight,
    /// n0 of the number-density weight at re_density (eq. 4), normalising eq. 8.
    pub n0_density: f64,
    /// n0 of the gradient weight at re_gradient, normalising eq. 9.
    pub n0_gradient: f64,
    /// lambda0 = sum r^2 w / sum w of the Laplacian model (viscosity only).
    pub lambda0: f64,
    pub collision_distance: f64,
    pub restitution: f64,
    pub gradient: GradientForm,
    pub gradient_correction: bool,
    pub shifting: f64,
    pub artificial_viscosity: f64,
    pub viscosity_reconstruction: bool,
    /// The lattice the water starts on, whose number densities are n0.
    pub packing: Packing,
    pub wall_weight: WallWeight,
}

/// The least share of eq. 4's neighbourhood left to the water (`Constants::density_with_walls`).
pub const WALL_SHARE_GUARD: f64 = 0.05;

/// The most the walls' mirrored water is squeezed, n / n0 (`Constants::density_with_walls`):
/// ten times the 1 % that c = 12 m/s is meant to let the water's density vary by (set so
/// before the stress tests ran, not fitted to them).
pub const WALL_SQUEEZE_MOST: f64 = 1.1;

/// A particle whose moment matrix (d / n0 sum w r r^T / r^2 over its gradient neighbours,
/// the identity in a full lattice) has a determinant below this is at a surface or a wall:
/// its gradient is not corrected and it is not shifted.
pub const INTERIOR_DETERMINANT: f64 = 0.85;

/// A fluid particle whose fluid neighbours' moment matrix (as above, fluid only) has a
/// determinant below this has less water around it than a half space (1/8): its velocity
/// gradient is not reconstructed (`physics.viscosity_reconstruction`).
pub const RECONSTRUCTION_DETERMINANT: f64 = 0.1;

impl Constants {
    pub fn new(physics: &Physics, spacing: f64) -> Constants {
        let re_gradient = physics.re_gradient * spacing;
        let re_density = physics.re_density * spacing;
        let weight = physics.density_weight;
        let radius = physics.re_density.max(physics.re_gradient);
        let lattice = lattice_offsets(physics.packing, radius, spacing);
        let n0_density = lattice
            .iter()
            .map(|&r| density_weight(weight, r, re_density))
            .sum();
        let n0_gradient = lattice
            .iter()
            .map(|&r| gradient_weight(r, re_gradient))
            .sum();
        let weighted_r2: f64 = lattice
            .iter()
            .map(|&r| r * r * density_weight(weight, r, re_density))
            .sum();
        Constants {
            spacing,
            gravity: DVec3::from(physics.gravity),
            density: physics.density,
            fluid_mass: physics.density * spacing.powi(3),
            sound_speed: physics.sound_speed,
            viscosity: physics.viscosity,
            re_gradient,
            re_density,
            density_weight: weight,
            n0_density,
            n0_gradient,
            lambda0: weighted_r2 / n0_density,
            collision_distance: physics.collision_distance * spacing,
            restitution: physics.restitution,
            gradient: physics.gradient,
            gradient_correction: physics.gradient_correction,
            shifting: physics.shifting,
            artificial_viscosity: physics.artificial_viscosity,
            viscosity_reconstruction: physics.viscosity_reconstruction,
            packing: physics.packing,
            wall_weight: physics.wall_weight,
        }
    }

    pub fn density_weight(&self, r: f64) -> f64 {
        density_weight(self.density_weight, r, self.re_density)
    }

    pub fn gradient_weight(&self, r: f64) -> f64 {
        gradient_weight(r, self.re_gradient)
    }

    /// Explicit pressure of eq. 8, negative values clamped to zero.
    pub fn pressure(&self, number_density: f64) -> f64 {
        let c2 = self.sound_speed * self.sound_speed;
        (c2 * self.density / self.n0_density * (number_density - self.n0_density)).max(0.0)
    }

    /// q = n / n0 = 1 + P / (rho0 c^2): eq. 8 read backwards (1 where P is clamped at zero).
    pub fn density_ratio(&self, pressure: f64) -> f64 {
        1.0 + pressure.max(0.0) / (self.density * self.sound_speed * self.sound_speed)
    }

    /// What particle i of pressure P brings to a pair term of eq. 9: P itself, or with the
    /// compressible form P / q^2 (`density_ratio`).
    pub fn pair_pressure(&self, pressure: f64) -> f64 {
        if self.gradient != GradientForm::Compressible {
            return pressure;
        }
        let q = self.density_ratio(pressure);
        pressure / (q * q)
    }

    /// What the walls' terms of particle i's eq. 9 are scaled by, where the walls are
    /// fields: 1, or with the compressible form 1 / q_i. The sites stand in for water as
    /// squeezed as i's: q_i times as many of them (`density_with_walls`), each bringing
    /// P / q_i^2 (a field's sum cannot take each site's own q).
    pub fn wall_squeeze(&self, pressure: f64) -> f64 {
        if self.gradient != GradientForm::Compressible {
            return 1.0;
        }
        1.0 / self.density_ratio(pressure)
    }

    /// Eq. 4's n_i from the moving particles' sum and the walls' field n_w: their sum, or
    /// with the compressible form the walls standing in for water as squeezed as i's,
    /// n_i = n_moving + q_i n_w with q_i = n_i / n0, i.e. q_i = n_moving / (n0 - n_w). Both
    /// give n0 on the lattice at rest. q_i is clamped to [1, WALL_SQUEEZE_MOST]: water
    /// squeezed more than that is a particle pressed into a wall, and mirroring it would
    /// push back without bound (`density_with_walls` unclamped blew up the stress tests'
    /// water 0.5 l0 from the walls: n/n0 2.7, 32 particles out). The water's share n0 - n_w
    /// is at least WALL_SHARE_GUARD n0 (at a corner site of three walls it is 0.33 n0 on
    /// the cubic lattice and 0.25 n0 on fcc).
    pub fn density_with_walls(&self, moving: f64, walls: f64) -> f64 {
        if self.gradient != GradientForm::Compressible {
            return moving + walls;
        }
        let share = (self.n0_density - walls).max(WALL_SHARE_GUARD * self.n0_density);
        moving + (moving / share).clamp(1.0, WALL_SQUEEZE_MOST) * walls
    }

    /// Whether eq. 9's pair term is symmetric (P_i + P_j, or its compressible form).
    pub fn symmetric_gradient(&self) -> bool {
        self.gradient != GradientForm::Minimum
    }

    /// (dn / n0) / eps for the lattice squeezed by 1 - eps along one axis: how much a
    /// squeeze in height raises the number density (1 in the continuum limit).
    pub fn squeeze_stiffness(&self) -> f64 {
        let eps = 1e-6;
        let reach = (self.re_density / self.spacing).ceil() as i64 + 1;
        let squeeze = DVec3::new(1.0, 1.0 - eps, 1.0);
        let mut squeezed = 0.0;
        for x in self.packing.offsets(reach) {
            squeezed += self.density_weight((x * squeeze).length() * self.spacing);
        }
        (squeezed - self.n0_density) / (self.n0_density * eps)
    }

    /// Whether the floor alone holds the water's weight (`physics.wall_weight = "floor"`):
    /// the field's H over the floor's sites, the vertical supports of step 6.
    pub fn floor_holds_weight(&self) -> bool {
        self.wall_weight == WallWeight::Floor
    }

    /// The largest radius any pass searches.
    pub fn search_radius(&self) -> f64 {
        self.re_density.max(self.re_gradient)
    }
}

/// Number density weight: eq. 3 (smooth) or eq. 2's form (standard), zero at and beyond re.
pub fn density_weight(kind: DensityWeight, r: f64, re: f64) -> f64 {
    if r <= 0.0 || r >= re {
        return 0.0;
    }
    match kind {
        DensityWeight::Smooth => re / r + r / re - 2.0,
        DensityWeight::Standard => re / r - 1.0,
    }
}

/// Pressure gradient weight, eq. 2: (re - r) / r.
pub fn gradient_weight(r: f64, re: f64) -> f64 {
    if r <= 0.0 || r >= re {
        0.0
    } else {
        re / r - 1.0
    }
}

/// Distances from a site of the lattice to its neighbours within `radius` spacings.
fn lattice_offsets(packing: Packing, radius: f64, spacing: f64) -> Vec<f64> {
    let reach = radius.ceil() as i64;
    packing
        .offsets(reach)
        .into_iter()
        .map(|x| x.length())
        .filter(|&r| r > 0.0 && r < radius)
        .map(|r| r * spacing)
        .collect()
}

/// Hydraulic power (W) of a mass flow (kg/s) falling through `head` (m) and arriving at
/// `speed` (m/s): mdot (g H + v^2 / 2).
pub fn hydraulic_power(mass_flow: f64, head: f64, speed: f64, gravity: f64) -> f64 {
    mass_flow * (gravity * head + 0.5 * speed * speed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_number_densities_match_the_seed_radii() {
        let c = Constants::new(&Physics::default(), 0.01);
        // 122 neighbours inside 3.1 l0 and 32 inside 2.1 l0 on a simple cubic lattice.
        assert_eq!(lattice_offsets(Packing::Cubic, 3.1, 1.0).len(), 122);
        assert_eq!(lattice_offsets(Packing::Cubic, 2.1, 1.0).len(), 32);
        assert!((c.n0_density - 24.3281).abs() < 1e-4, "{}", c.n0_density);
        assert!((c.n0_gradient - 14.4186).abs() < 1e-4, "{}", c.n0_gradient);
    }

    #[test]
    fn pressure_is_zero_at_rest_density_and_clamped_below() {
        let c = Constants::new(&Physics::default(), 0.01);
        assert_eq!(c.pressure(c.n0_density), 0.0);
        assert_eq!(c.pressure(0.5 * c.n0_density), 0.0);
        let p = c.pressure(1.01 * c.n0_density);
        assert!((p - 144.0 * 1000.0 * 0.01).abs() < 1e-9, "{p}");
    }
}
