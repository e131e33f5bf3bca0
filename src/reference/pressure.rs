//! Step 5: number density (eq. 4) and explicit pressure (eq. 8).

use super::neighbours::Grid;
use super::Reference;
use crate::particle::Kind;

impl Reference {
    /// At the positions after steps 3-4, for every fluid and wheel particle and every wall
    /// particle with a fluid particle within re_n: n_i = sum_{j within re_n} w(r_ij) (eq. 4),
    /// with the walls' field n_w(r_i) where the walls are fields (`density_with_walls`), and
    /// P_i = max(0, c^2 rho0 / n0 (n_i - n0)) (eq. 8). Every other particle (inactive, or
    /// a wall that no fluid particle sees) gets n_i = 0 and P_i = 0.
    pub fn update_pressure(&mut self) {
        let grid = self.grid();
        let number_density: Vec<f64> = (0..self.len())
            .map(|i| self.number_density_at(&grid, i))
            .collect();
        self.pressure = number_density
            .iter()
            .map(|&n| self.constants.pressure(n))
            .collect();
        self.number_density = number_density;
    }

    fn number_density_at(&self, grid: &Grid, i: usize) -> f64 {
        if self.kind[i] == Kind::Inactive {
            return 0.0;
        }
        let c = &self.constants;
        let mut number_density = 0.0;
        let mut sees_fluid = false;
        grid.for_each_neighbour(&self.position, i, c.re_density, |j, _, r| {
            number_density += c.density_weight(r);
            sees_fluid |= self.kind[j] == Kind::Fluid;
        });
        if self.kind[i] == Kind::Wall && !sees_fluid {
            return 0.0;
        }
        match &self.walls {
            Some(walls) => {
                let n_w = walls.at(self.position[i], c.spacing).density;
                c.density_with_walls(number_density, n_w)
            }
            None => number_density,
        }
    }
}
