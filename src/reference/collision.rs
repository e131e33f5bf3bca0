//! Step 3: pairwise inelastic collisions of particles closer than `collision_distance`.

use super::Reference;
use crate::particle::Kind;
use glam::DVec3;

impl Reference {
    /// For each approaching pair (v_n = (u_i - u_j) . x / |x| > 0, x = r_j - r_i) closer than
    /// the collision distance: du_i -= (1 + e) m_j / (m_i + m_j) v_n x / |x|, for fluid i
    /// against every active j and for wheel i against fluid j. All du come from the velocities
    /// before the pass; then fluid takes u += du, r += dt du, and each wheel particle keeps
    /// its impulse J_i = m_w du_i, returned (zero for every other particle), without moving.
    pub fn collide(&mut self, dt: f64) -> Vec<DVec3> {
        let grid = self.grid();
        let reach = self.constants.collision_distance;
        let restitution = self.constants.restitution;
        let mut change = vec![DVec3::ZERO; self.len()];
        for (i, du) in change.iter_mut().enumerate() {
            let kind = self.kind[i];
            if kind != Kind::Fluid && kind != Kind::Wheel {
                continue;
            }
            let m_i = self.mass(i);
            grid.for_each_neighbour(&self.position, i, reach, |j, x, distance| {
                if kind == Kind::Wheel && self.kind[j] != Kind::Fluid {
                    return;
                }
                // Coincident particles have no normal: they cannot collide.
                if distance == 0.0 {
                    return;
                }
                let v_n = (self.velocity[i] - self.velocity[j]).dot(x) / distance;
                if v_n > 0.0 {
                    let m_j = self.mass(j);
                    *du -= (1.0 + restitution) * m_j / (m_i + m_j) * v_n * x / distance;
                }
            });
        }
        let mut impulse = vec![DVec3::ZERO; self.len()];
        for (i, du) in change.into_iter().enumerate() {
            match self.kind[i] {
                Kind::Fluid => {
                    self.velocity[i] += du;
                    self.position[i] += dt * du;
                }
                Kind::Wheel => impulse[i] = self.mass(i) * du,
                Kind::Wall | Kind::Inactive => {}
            }
        }
        impulse
    }
}
