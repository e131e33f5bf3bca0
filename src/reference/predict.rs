//! Step 2: the explicit prediction of the fluid (eq. 1 without pressure), and escape.

use super::Reference;
use crate::particle::Kind;
use glam::DVec3;

impl Reference {
    /// Fluid only: u* = u + dt (g + nu lap_i), r* = r + dt u*. A fluid particle whose r*
    /// lies outside the domain box becomes inactive with velocity zero (it keeps r*).
    /// Walls and the wheel do not move here.
    pub fn predict(&mut self, dt: f64, laplacian: Option<&[DVec3]>) {
        let gravity = self.constants.gravity;
        let viscosity = self.constants.viscosity;
        for i in 0..self.len() {
            if self.kind[i] != Kind::Fluid {
                continue;
            }
            let acceleration = match laplacian {
                Some(laplacian) => gravity + viscosity * laplacian[i],
                None => gravity,
            };
            self.velocity[i] += dt * acceleration;
            self.position[i] += dt * self.velocity[i];
            let p = self.position[i];
            if !(p.cmpge(self.domain_min).all() && p.cmple(self.domain_max).all()) {
                self.kind[i] = Kind::Inactive;
                self.velocity[i] = DVec3::ZERO;
            }
        }
    }
}
