//! Between steps 5 and 6, with `physics.viscosity_reconstruction`: each fluid particle's
//! velocity gradient, for the artificial viscosity's reconstruction in step 6.

use super::neighbours::Grid;
use super::Reference;
use crate::particle::Kind;
use crate::physics::{DIMENSION, RECONSTRUCTION_DETERMINANT};
use glam::DMat3;

impl Reference {
    /// G_i = (sum_j (u_j - u_i) x^T w_grad / r^2) (sum_j x x^T w_grad / r^2)^-1 over the
    /// fluid j within re_gradient (x = r_j - r_i), exact for a linear velocity field; zero
    /// for every other particle, and where the normalised moment d / n0_grad sum x x^T
    /// w_grad / r^2 has a determinant under RECONSTRUCTION_DETERMINANT (less water around i
    /// than a half space).
    pub(super) fn velocity_gradients(&self, grid: &Grid) -> Vec<DMat3> {
        let c = &self.constants;
        (0..self.len())
            .map(|i| {
                if self.kind[i] != Kind::Fluid {
                    return DMat3::ZERO;
                }
                let (mut change, mut moment) = (DMat3::ZERO, DMat3::ZERO);
                grid.for_each_neighbour(&self.position, i, c.re_gradient, |j, x, r| {
                    if self.kind[j] == Kind::Fluid && r > 0.0 {
                        let w = c.gradient_weight(r) / (r * r);
                        let du = self.velocity[j] - self.velocity[i];
                        change += DMat3::from_cols(du * x.x, du * x.y, du * x.z) * w;
                        moment += DMat3::from_cols(x * x.x, x * x.y, x * x.z) * w;
                    }
                });
                let normalised = (DIMENSION / c.n0_gradient * moment).determinant();
                if normalised > RECONSTRUCTION_DETERMINANT {
                    change * moment.inverse()
                } else {
                    DMat3::ZERO
                }
            })
            .collect()
    }
}
