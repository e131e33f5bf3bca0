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
    /// Where the walls are fields, their sites join the sum (not Pmin_i) at the water's
    /// pressure extrapolated to them, P_j = P~_i + f_i rho0 g . x_j: (P~_i - Pmin_i) V(r_i)
    /// + f_i rho0 H(r_i) (walls/field.rs, `water_pressure_around`).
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
                if let Some(walls) = &self.walls {
                    let s = walls.at(self.position[i], c.spacing);
                    let (base, head) = self.water_pressure_around(&grid, i);
                    sum += (base - p_min) * s.gradient + head * c.density * s.hydrostatic;
                }
                coefficient * sum
            })
            .collect()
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
