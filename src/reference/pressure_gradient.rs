//! Step 6: the pressure gradient (eq. 9) and the fluid's velocity and position correction.

use super::Reference;
use crate::particle::Kind;
use crate::physics::DIMENSION;
use crate::scenario::Coupling;
use glam::DVec3;

impl Reference {
    /// Fluid only: u' = -dt grad P_i / rho0; u += u', r += dt u'. Every gradient is taken at
    /// the positions before any particle is corrected.
    pub fn correct(&mut self, dt: f64) {
        let (gradient, minimum) = self.pressure_gradient();
        if self
            .wheel
            .as_ref()
            .is_some_and(|w| w.coupling == Coupling::ImpulsePressure)
        {
            self.pressure_angular_impulse = self.wheel_pressure_impulse(&minimum, dt);
        }
        let density = self.constants.density;
        for (i, gradient) in gradient.into_iter().enumerate() {
            if self.kind[i] == Kind::Fluid {
                let correction = -dt * gradient / density;
                self.velocity[i] += correction;
                self.position[i] += dt * correction;
            }
        }
    }

    /// The reaction on the wheel to the gradient the fluid feels from its particles: each
    /// fluid j near wheel particle i is pushed by du_j = -dt / rho d / n0 (P_i - Pmin_j)
    /// (r_i - r_j) / r^2 w(r) (eq. 9); the wheel takes -m du_j. Returns the angular impulse
    /// about the axle.
    fn wheel_pressure_impulse(&self, minimum: &[f64], dt: f64) -> f64 {
        let Some(wheel) = &self.wheel else {
            return 0.0;
        };
        let c = &self.constants;
        let grid = self.grid();
        let coefficient = dt * c.fluid_mass / c.density * DIMENSION / c.n0_gradient;
        (wheel.first..wheel.first + wheel.rest.len())
            .map(|i| {
                let mut impulse = DVec3::ZERO;
                grid.for_each_neighbour(&self.position, i, c.re_gradient, |j, x, r| {
                    if self.kind[j] == Kind::Fluid && r > 0.0 {
                        // x = r_j - r_i: the wheel is pushed away from the fluid.
                        impulse -=
                            (self.pressure[i] - minimum[j]) * x / (r * r) * c.gradient_weight(r);
                    }
                });
                (self.position[i] - wheel.centre)
                    .cross(coefficient * impulse)
                    .dot(wheel.axis)
            })
            .sum()
    }

    /// Eq. 9 for every fluid i (zero for the others), with Pmin_i = min(P_i, min_j P_j):
    /// grad P_i = d / n0_grad sum_{j within re_g} (P_j - Pmin_i) (r_j - r_i) / r_ij^2 w_grad(r_ij).
    /// Also returns Pmin_i.
    pub(super) fn pressure_gradient(&self) -> (Vec<DVec3>, Vec<f64>) {
        let c = &self.constants;
        let grid = self.grid();
        let coefficient = DIMENSION / c.n0_gradient;
        (0..self.len())
            .map(|i| {
                if self.kind[i] != Kind::Fluid {
                    return (DVec3::ZERO, self.pressure[i]);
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
                (coefficient * sum, p_min)
            })
            .unzip()
    }
}
