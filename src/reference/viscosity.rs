//! Step 1: the viscous Laplacian, at the positions and velocities at the start of the step.

use super::Reference;
use crate::particle::Kind;
use crate::physics::DIMENSION;
use glam::DVec3;

impl Reference {
    /// lap_i = 2 d / (lambda0 n0) sum_{j within re_n} (u_j - u_i) w(r_ij) for every fluid i
    /// (the Laplacian model of eq. 1's viscous term); zero for every other particle.
    pub fn viscosity_laplacian(&self) -> Vec<DVec3> {
        let c = &self.constants;
        let grid = self.grid();
        let coefficient = 2.0 * DIMENSION / (c.lambda0 * c.n0_density);
        (0..self.len())
            .map(|i| {
                if self.kind[i] != Kind::Fluid {
                    return DVec3::ZERO;
                }
                let mut sum = DVec3::ZERO;
                grid.for_each_neighbour(&self.position, i, c.re_density, |j, _, r| {
                    sum += (self.velocity[j] - self.velocity[i]) * c.density_weight(r);
                });
                if let Some(walls) = &self.walls {
                    // Walls at rest: sum over the sites of (0 - u_i) w = -u_i n_w.
                    sum -= self.velocity[i] * walls.at(self.position[i], c.spacing).density;
                }
                coefficient * sum
            })
            .collect()
    }
}
