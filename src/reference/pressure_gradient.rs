//! Step 6: the pressure gradient (eq. 9) and the fluid's velocity and position correction.

use super::Reference;
use crate::particle::Kind;
use crate::physics::{DIMENSION, INTERIOR_DETERMINANT};
use crate::scenario::GradientForm;
use glam::{DMat3, DVec3};

/// Eq. 9 at one fluid particle, and what the options make of it.
pub(super) struct Gradient {
    /// grad P_i, corrected where asked and interior.
    pub pressure: DVec3,
    /// The shift of its position (zero without shifting, or outside the interior).
    pub shift: DVec3,
    /// The artificial viscosity's share of grad P / rho0 (zero without it).
    pub closing: DVec3,
}

impl Reference {
    /// Fluid only: u' = -dt grad P_i / rho0; u += u', r += dt u' (+ the shift). Every
    /// gradient is taken at the positions before any particle is corrected.
    pub fn correct(&mut self, dt: f64) {
        let gradients = self.pressure_gradient();
        let density = self.constants.density;
        for (i, gradient) in gradients.into_iter().enumerate() {
            if self.kind[i] == Kind::Fluid {
                let correction = -dt * (gradient.pressure / density + gradient.closing);
                self.velocity[i] += correction;
                self.position[i] += dt * correction + gradient.shift;
            }
        }
    }

    /// Eq. 9 for every fluid i (zero for the others), with Pmin_i = min(P_i, min_j P_j):
    /// grad P_i = d / n0_grad sum_{j within re_g} (P_j - Pmin_i) (r_j - r_i) / r_ij^2 w_grad(r_ij).
    /// Where the walls are fields, their sites join the sum (not Pmin_i) at the water's
    /// pressure extrapolated to them, P_j = P~_i + f_i rho0 g . x_j, adding
    /// (P~_i - Pmin_i) V(r_i) + f_i rho0 H(r_i) (walls/field.rs, `water_pressure_around`).
    /// With `gradient = "symmetric"`, -P_i takes Pmin_i's place: the pair term P_i + P_j.
    /// With `"compressible"`, each side brings P / q^2 instead (`Constants::pair_pressure`),
    /// and the wall sites' pressures are scaled by i's 1 / q_i^2 (`Constants::wall_squeeze`).
    ///
    /// With `gradient_correction` or `shifting`, for interior i (det M_i over
    /// INTERIOR_DETERMINANT, M_i = d / n0_grad sum_j w_grad r r^T / r^2): grad P_i becomes
    /// M_i^-1 grad P_i, and the shift is -shifting l0^2 d / n0_grad sum_j (r_j - r_i) / r^2
    /// w_grad.
    ///
    /// With `artificial_viscosity` alpha, every fluid j (not a wall or the wheel, which would
    /// not feel the reaction) that approaches i adds
    /// Pi_ij = alpha c l0 max(0, -(u_j - u_i) . x) / r^2 to a sum of eq. 9's form, uncorrected;
    /// with `viscosity_reconstruction`, the closing speed of `closing_speed`.
    ///
    /// With `wall_weight = "floor"` (the symmetric form), the field's H holds the floor's
    /// sites only, and each fluid pair's vertical term takes the particles' vertical
    /// supports (`vertical_supports`): P_i s_i + P_j s_j in place of P_i + P_j along g; the
    /// walls' P_i V, which answers the pairs' P_i, takes P_i s_i along g too.
    pub(super) fn pressure_gradient(&self) -> Vec<Gradient> {
        let c = &self.constants;
        let grid = self.grid();
        let coefficient = DIMENSION / c.n0_gradient;
        let gradients = c
            .viscosity_reconstruction
            .then(|| self.velocity_gradients(&grid));
        let supports = c
            .floor_holds_weight()
            .then(|| self.vertical_supports(&grid));
        let down = c.gravity.normalize_or_zero();
        (0..self.len())
            .map(|i| {
                if self.kind[i] != Kind::Fluid {
                    return Gradient {
                        pressure: DVec3::ZERO,
                        shift: DVec3::ZERO,
                        closing: DVec3::ZERO,
                    };
                }
                let p_min = self.pressure_floor(&grid, i);
                let g_i = gradients.as_ref().map_or(DMat3::ZERO, |g| g[i]);
                let (mut sum, mut concentration, mut moment, mut closing) =
                    (DVec3::ZERO, DVec3::ZERO, DMat3::ZERO, DVec3::ZERO);
                let mut supported = 0.0;
                grid.for_each_neighbour(&self.position, i, c.re_gradient, |j, x, r| {
                    // w_grad(0) = 0: a coincident particle adds nothing (and no 0 / 0).
                    if r > 0.0 {
                        let term = x / (r * r) * c.gradient_weight(r);
                        sum += (c.pair_pressure(self.pressure[j]) - p_min) * term;
                        concentration += term;
                        moment += DMat3::from_cols(x * term.x, x * term.y, x * term.z);
                        if let (Some(s), Kind::Fluid) = (&supports, self.kind[j]) {
                            let p_i = c.pair_pressure(self.pressure[i]);
                            let p_j = c.pair_pressure(self.pressure[j]);
                            supported += (p_i * (s[i] - 1.0) + p_j * (s[j] - 1.0)) * down.dot(term);
                        }
                        if self.kind[j] == Kind::Fluid {
                            let du = self.velocity[j] - self.velocity[i];
                            let g_j = gradients.as_ref().map(|g| (g_i, g[j]));
                            closing += closing_speed(du, x, g_j) / (r * r) * term;
                        }
                    }
                });
                sum += self.wall_terms(&grid, i, p_min, supports.as_ref().map(|s| s[i]));
                if supports.is_some() {
                    sum += supported * down;
                }
                let moment = coefficient * moment;
                let interior = moment.determinant() > INTERIOR_DETERMINANT;
                let mut pressure = coefficient * sum;
                if c.gradient_correction && interior {
                    pressure = moment.inverse() * pressure;
                }
                let shift = if c.shifting > 0.0 && interior {
                    -c.shifting * c.spacing * c.spacing * coefficient * concentration
                } else {
                    DVec3::ZERO
                };
                let alpha = c.artificial_viscosity * c.sound_speed * c.spacing;
                let closing = alpha * coefficient * closing;
                Gradient {
                    pressure,
                    shift,
                    closing,
                }
            })
            .collect()
    }

    /// Pmin_i of eq. 9 (the least pressure within re_g), or minus i's share of a symmetric
    /// pair term.
    fn pressure_floor(&self, grid: &super::neighbours::Grid, i: usize) -> f64 {
        let p_i = self.pressure[i];
        match self.constants.gradient {
            GradientForm::Minimum => {
                let mut p_min = p_i;
                grid.for_each_neighbour(
                    &self.position,
                    i,
                    self.constants.re_gradient,
                    |j, _, _| {
                        p_min = p_min.min(self.pressure[j]);
                    },
                );
                p_min
            }
            GradientForm::Symmetric | GradientForm::Compressible => {
                -self.constants.pair_pressure(p_i)
            }
        }
    }

    /// The walls' terms of eq. 9 at fluid particle i where the walls are fields (none
    /// otherwise; `wall_terms` in `shaders/pressure_gradient.wgsl`): the sites at the
    /// water's pressure extrapolated to them, (P~_i - Pmin_i) V + f_i rho0 H. With the
    /// floor's vertical support s_i (`wall_weight = "floor"`), V's part along g, which
    /// answers the pairs' P_i, takes P_i s_i as the pairs bring it.
    fn wall_terms(
        &self,
        grid: &super::neighbours::Grid,
        i: usize,
        p_min: f64,
        support: Option<f64>,
    ) -> DVec3 {
        let c = &self.constants;
        let Some(walls) = &self.walls else {
            return DVec3::ZERO;
        };
        let s = walls.at(self.position[i], c.spacing);
        let (base, head) = self.water_pressure_around(grid, i);
        let squeeze = c.wall_squeeze(self.pressure[i]);
        let mut terms =
            (squeeze * base - p_min) * s.gradient + squeeze * head * c.density * s.hydrostatic;
        if let Some(support) = support {
            let down = c.gravity.normalize_or_zero();
            terms +=
                c.pair_pressure(self.pressure[i]) * (support - 1.0) * down.dot(s.gradient) * down;
        }
        terms
    }

    /// The water's pressure around fluid particle i, for the walls that are fields
    /// (`wall_terms` in `shaders/pressure_gradient.wgsl`): P~_i and f_i, with P-_i the
    /// mean pressure over i (counted as a neighbour at l0) and the moving j within re_g,
    /// weighted by w_grad; f_i = clamp(P-_i / (rho0 |g| re_g), 0, 1); P~_i = P-_i - f_i rho0
    /// g . x-_i, x-_i the mean offset.
    pub(super) fn water_pressure_around(
        &self,
        grid: &super::neighbours::Grid,
        i: usize,
    ) -> (f64, f64) {
        let c = &self.constants;
        let own = c.gradient_weight(c.spacing);
        let (mut pressure, mut offset, mut weights) = (own * self.pressure[i], DVec3::ZERO, own);
        grid.for_each_neighbour(&self.position, i, c.re_gradient, |j, x, r| {
            let w = c.gradient_weight(r);
            pressure += self.pressure[j] * w;
            offset += x * w;
            weights += w;
        });
        let mean = pressure / weights;
        let weight = c.density * c.gravity;
        let head = (mean / (weight.length() * c.re_gradient)).clamp(0.0, 1.0);
        (mean - head * weight.dot(offset) / weights, head)
    }
}

/// The closing speed -(u_j - u_i) . x of a fluid pair (x = r_j - r_i), at least zero, that the
/// artificial viscosity acts on. With the pair's velocity gradients (G_i, G_j), only what a
/// linear field leaves of it: each side's velocity carried to the midpoint along its own
/// gradient, u_i + phi G_i x / 2 and u_j - phi G_j x / 2, with van Leer's limiter phi =
/// 4 q / (1 + q)^2 of q = x.G_i x / x.G_j x (zero where the two disagree in sign), as in
/// CRKSPH (Frontiere, Raskin & Owen 2017); never more than the pair's own closing speed,
/// so the viscosity only ever opposes an approach.
pub(super) fn closing_speed(du: DVec3, x: DVec3, gradients: Option<(DMat3, DMat3)>) -> f64 {
    let closing = (-du.dot(x)).max(0.0);
    let Some((g_i, g_j)) = gradients else {
        return closing;
    };
    if closing == 0.0 {
        return 0.0;
    }
    let (a, b) = (x.dot(g_i * x), x.dot(g_j * x));
    let phi = if a * b > 0.0 {
        let q = a / b;
        4.0 * q / ((1.0 + q) * (1.0 + q))
    } else {
        0.0
    };
    let reconstructed = -(du - 0.5 * phi * (g_i + g_j) * x).dot(x);
    reconstructed.clamp(0.0, closing)
}
