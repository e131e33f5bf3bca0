//! Step 6: the pressure gradient (eq. 9) and the fluid's velocity and position correction.

use super::Reference;
use crate::particle::Kind;
use crate::physics::DIMENSION;
use glam::DVec3;

impl Reference {
    /// Fluid only: u' = -dt grad P_i / rho0; u += u', r += dt u'. Every gradient is taken at
    /// the positions before any particle is corrected.
    pub fn correct(&mut self, dt: f64) {
        let gradient = self.pressure_gradient();
        let density = self.constants.density;
        for (i, gradient) in gradient.into_iter().enumerate() {
            if self.kind[i] == Kind::Fluid {
                let correction = -dt * gradient / density;
                self.velocity[i] += correction;
                self.position[i] += dt * correction;
            }
        }
    }

    /// Eq. 9 for every fluid i (zero for the others), with Pmin_i = min(P_i, min_j P_j):
    /// grad P_i = d / n0_grad sum_{j within re_g} (P_j - Pmin_i) (r_j - r_i) / r_ij^2 w_grad(r_ij).
    pub(super) fn pressure_gradient(&self) -> Vec<DVec3> {
        let c = &self.constants;
        let grid = self.grid();
        let coefficient = DIMENSION / c.n0_gradient;
        (0..self.len())
            .map(|i| {
                if self.kind[i] != Kind::Fluid {
                    return DVec3::ZERO;
                }
                let mut p_min = self.pressure[i];
                grid.for_each_neighbour(&self.position, i, c.re_gradient, |j, _, _| {
                    p_min = p_min.min(self.pressure[j]);
                });
                let mut sum = DVec3::ZERO;
                grid.for_each_neighbour(&self.position, i, c.re_gradient, |j, x, r| {
                    // w_grad(0) = 0: a coincident particle adds nothing (and no 0 / 0).
                    if r > 0.0 {
                        sum += (self.pressure[j] - p_min) * x / (r * r) * c.gradient_weight(r);
                    }
                });
                coefficient * sum
            })
            .collect()
    }
}
