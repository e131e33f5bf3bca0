//! With `physics.wall_weight = "floor"`: each fluid particle's vertical support near the
//! side walls, for the fluid pairs' terms of step 6 (on the GPU step 5 gathers it over the
//! list it has just made, `vertical_support` in shaders/pressure.wgsl).

use super::neighbours::Grid;
use super::Reference;
use crate::particle::Kind;

impl Reference {
    /// s_i = (m_w + m_f) / max(m_f, (m_w + m_f) / 4), with m_f = sum_j (g^ . x)^2 w_grad / r^2
    /// over the moving j within re_gradient (x = r_j - r_i) and m_w the side walls' share of
    /// the same sum (walls/field.rs); 1 where m_w is zero and for every particle but the
    /// fluid.
    pub(super) fn vertical_supports(&self, grid: &Grid) -> Vec<f64> {
        let c = &self.constants;
        let down = c.gravity.normalize_or_zero();
        (0..self.len())
            .map(|i| {
                let wall = match &self.walls {
                    Some(walls) if self.kind[i] == Kind::Fluid => {
                        walls.at(self.position[i], c.spacing).side_moment
                    }
                    _ => 0.0,
                };
                if wall <= 0.0 {
                    return 1.0;
                }
                let mut own = 0.0;
                grid.for_each_neighbour(&self.position, i, c.re_gradient, |_, x, r| {
                    if r > 0.0 {
                        own += down.dot(x).powi(2) * c.gradient_weight(r) / (r * r);
                    }
                });
                let whole = wall + own;
                whole / own.max(0.25 * whole)
            })
            .collect()
    }
}
