//! Step 3: pairwise inelastic collisions of particles closer than `collision_distance`.

use super::Reference;
use crate::particle::Kind;
use glam::DVec3;

impl Reference {
    /// For each approaching pair (v_n = (u_i - u_j) . x / |x| > 0, x = r_j - r_i) closer than
    /// the collision distance: du_i -= (1 + e) m_j / (m_i + m_j) v_n x / |x|, for fluid i
    /// against every active j (and every wall site, where the walls are fields) and for wheel
    /// i against fluid j. All du come from the velocities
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
            let u_i = self.velocity[i];
            let impulse = |x: DVec3, u_j: DVec3, m_j: f64| {
                let distance = x.length();
                // Coincident particles have no normal: they cannot collide.
                let v_n = if distance > 0.0 {
                    (u_i - u_j).dot(x) / distance
                } else {
                    0.0
                };
                if v_n > 0.0 {
                    -(1.0 + restitution) * m_j / (m_i + m_j) * v_n * x / distance
                } else {
                    DVec3::ZERO
                }
            };
            grid.for_each_neighbour(&self.position, i, reach, |j, x, _| {
                if kind == Kind::Fluid || self.kind[j] == Kind::Fluid {
                    *du += impulse(x, self.velocity[j], self.mass(j));
                }
            });
            if let (Some(walls), Kind::Fluid) = (&self.walls, kind) {
                // The wall sites within reach collide as wall particles at rest would.
                let l0 = self.constants.spacing;
                let p = self.position[i];
                walls.tank.for_each_site_near(p / l0, reach / l0, |site| {
                    *du += impulse(site * l0 - p, DVec3::ZERO, self.constants.fluid_mass);
                });
            }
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
