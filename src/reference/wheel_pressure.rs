//! Beyond the seed: the water's pressure on the wheel (`shaders/wheel_pressure.wgsl`).

use super::Reference;
use crate::particle::Kind;
use crate::physics::DIMENSION;
use glam::DVec3;

impl Reference {
    /// The water's pressure on the wheel: wheel particle i takes from each fluid j within re
    /// J_i = dt V d / n0 sum_j (P_i + P_j) (r_i - r_j) / r^2 w(r), the symmetric form of
    /// eq. 9, with P_i extrapolated from the water: sum_j (P_j + rho g . (r_i - r_j)) w /
    /// sum_j w, at least 0, which is also the pressure the fluid then feels from it (eq. 9).
    /// With the compressible gradient each side brings P / q^2 (`Constants::pair_pressure`).
    /// Sets that pressure and the angular impulse about the axle.
    pub fn press_wheel(&mut self, dt: f64) {
        let Some(wheel) = &self.wheel else {
            return;
        };
        let first = wheel.first;
        let c = &self.constants;
        let grid = self.grid();
        let coefficient = dt * c.fluid_mass / c.density * DIMENSION / c.n0_gradient;
        let (pressures, angular_impulses): (Vec<f64>, Vec<f64>) = (wheel.first
            ..wheel.first + wheel.rest.len())
            .map(|i| {
                let (mut weighted, mut weighted_pressure) = (DVec3::ZERO, DVec3::ZERO);
                let (mut extrapolated, mut weights) = (0.0, 0.0);
                grid.for_each_neighbour(&self.position, i, c.re_gradient, |j, x, r| {
                    if self.kind[j] == Kind::Fluid && r > 0.0 {
                        // x = r_j - r_i: the wheel is pushed away from the fluid.
                        let w = c.gradient_weight(r);
                        weighted -= x * w / (r * r);
                        weighted_pressure -= c.pair_pressure(self.pressure[j]) * x * w / (r * r);
                        extrapolated += (self.pressure[j] - c.density * c.gravity.dot(x)) * w;
                        weights += w;
                    }
                });
                let pressure = if weights > 0.0 {
                    (extrapolated / weights).max(0.0)
                } else {
                    0.0
                };
                let impulse = c.pair_pressure(pressure) * weighted + weighted_pressure;
                let angular = (self.position[i] - wheel.centre)
                    .cross(coefficient * impulse)
                    .dot(wheel.axis);
                (pressure, angular)
            })
            .unzip();
        self.pressure_angular_impulse = angular_impulses.iter().sum();
        self.pressure[first..first + pressures.len()].copy_from_slice(&pressures);
    }
}
