//! Step 4: the rigid wheel turned by the impulses of the collisions (seed eqs. 10-12).

use super::Reference;
use crate::wheel::resisting_impulses;
use glam::DVec3;

impl Reference {
    /// L = sum_i ((r_i - c) x J_i) . a over the wheel's particles (eq. 12 read as in
    /// METHOD.md), plus the last step's pressure impulse with pressure coupling;
    /// omega += L / I unless the wheel is fixed (I of eq. 11), then bearing friction and the
    /// load (`resisting_impulses`); angle += omega dt;
    /// each wheel particle goes to c + R(a, angle) rest_i with velocity omega a x (r_i - c)
    /// (eq. 10). L is added to `angular_impulse` in either case. No wheel: nothing happens.
    pub fn move_wheel(&mut self, impulses: &[DVec3], dt: f64) {
        let Some(wheel) = self.wheel.as_mut() else {
            return;
        };
        let particles = wheel.first..wheel.first + wheel.rest.len();
        let angular_impulse: f64 = particles
            .clone()
            .map(|i| {
                (self.position[i] - wheel.centre)
                    .cross(impulses[i])
                    .dot(wheel.axis)
            })
            .sum();
        let angular_impulse = angular_impulse + self.pressure_angular_impulse;
        if !wheel.fixed {
            let omega = wheel.omega + angular_impulse / wheel.inertia;
            let (friction, load) = resisting_impulses(wheel, omega, dt);
            wheel.omega = omega + (friction + load) / wheel.inertia;
        }
        wheel.angle += wheel.omega * dt;
        for (rest, i) in wheel.rest.iter().zip(particles) {
            let offset = wheel.rotate(*rest, wheel.angle);
            self.position[i] = wheel.centre + offset;
            self.velocity[i] = wheel.omega * wheel.axis.cross(offset);
        }
        self.angular_impulse += angular_impulse;
    }
}
