//! The plain f64 CPU reference solver: exactly the steps of `docs/METHOD.md`, one pass per
//! file, in the same order and on the same particles as the GPU passes, to check them against.

mod collision;
mod neighbours;
mod predict;
mod pressure;
mod pressure_gradient;
#[cfg(test)]
mod tests;
mod velocity_gradient;
mod viscosity;
mod wall_support;
mod wheel;
mod wheel_pressure;

use crate::particle::Kind;
use crate::physics::Constants;
use crate::scenario::{Coupling, InitialState, Physics, Time};
use crate::sim::FramePlan;
use crate::walls::{TankLattice, WallField, WallSample};
use crate::wheel::WheelBody;
use glam::DVec3;
use neighbours::Grid;
use std::sync::Arc;

/// The whole particle state of one simulation, in f64.
#[derive(Debug, Clone)]
pub struct Reference {
    pub constants: Constants,
    pub position: Vec<DVec3>,
    pub velocity: Vec<DVec3>,
    pub kind: Vec<Kind>,
    pub number_density: Vec<f64>,
    pub pressure: Vec<f64>,
    /// The rigid wheel; its angle and omega advance in place.
    pub wheel: Option<WheelBody>,
    /// Sum of the wheel's angular impulse L (step 4) over the steps since the caller last
    /// set it to zero; accumulated also while the wheel is fixed.
    pub angular_impulse: f64,
    /// With pressure coupling: the angular impulse of the water's pressure on the wheel in
    /// the last step, which turns it in the next (docs/WHEEL.md).
    pub pressure_angular_impulse: f64,
    pub domain_min: DVec3,
    pub domain_max: DVec3,
    /// With `tank.boundary = "fields"`: the tank's walls as fields (`walls/`); otherwise the
    /// walls are particles of kind `Wall`.
    pub walls: Option<Walls>,
    pub time: f64,
    pub steps: u64,
}

/// The walls as functions of position: their sums (`WallField`) and their lattice, whose
/// sites within the collision distance collide as wall particles would.
#[derive(Debug, Clone)]
pub struct Walls {
    pub tank: TankLattice,
    pub field: Arc<WallField>,
}

impl Walls {
    /// The walls' sums at `p` (m), in SI: V in 1/m.
    pub(super) fn at(&self, p: DVec3, spacing: f64) -> WallSample {
        let mut s = self.field.sample(p / spacing);
        s.gradient /= spacing;
        s
    }
}

impl Reference {
    /// The state at time zero; number density and pressure start at zero.
    pub fn new(initial: &InitialState, physics: &Physics) -> Reference {
        let count = initial.position.len();
        let constants = Constants::new(physics, initial.spacing);
        let walls = initial.wall_field_for(&constants).map(|field| Walls {
            tank: initial.tank,
            field,
        });
        Reference {
            constants,
            position: initial.position.clone(),
            velocity: initial.velocity.clone(),
            kind: initial.kind.clone(),
            number_density: vec![0.0; count],
            pressure: vec![0.0; count],
            wheel: initial.wheel.clone(),
            angular_impulse: 0.0,
            pressure_angular_impulse: 0.0,
            domain_min: initial.domain_min,
            domain_max: initial.domain_max,
            walls,
            time: 0.0,
            steps: 0,
        }
    }

    /// One step of length dt: steps 1-6 of METHOD.md.
    pub fn step(&mut self, dt: f64) {
        let laplacian = (self.constants.viscosity > 0.0).then(|| self.viscosity_laplacian());
        self.predict(dt, laplacian.as_deref());
        let impulses = self.collide(dt);
        self.move_wheel(&impulses, dt);
        self.update_pressure();
        if self
            .wheel
            .as_ref()
            .is_some_and(|w| w.coupling == Coupling::ImpulsePressure)
        {
            self.press_wheel(dt);
        }
        self.correct(dt);
        self.time += dt;
        self.steps += 1;
    }

    /// |u|max over the fluid particles (zero without any).
    pub fn max_fluid_speed(&self) -> f64 {
        self.fluid()
            .map(|i| self.velocity[i].length())
            .fold(0.0, f64::max)
    }

    /// One frame planned by the stepper's rule (`sim::FramePlan`) from the current |u|max,
    /// then its steps.
    pub fn advance_frame(&mut self, time: &Time) -> FramePlan {
        let plan = FramePlan::new(time, &self.constants, self.max_fluid_speed());
        self.advance(&plan);
        plan
    }

    /// The steps of a frame planned elsewhere (by a GPU run's stepper).
    pub fn advance(&mut self, plan: &FramePlan) {
        for _ in 0..plan.substeps {
            self.step(plan.dt);
        }
    }

    fn len(&self) -> usize {
        self.position.len()
    }

    /// Indices of the fluid particles.
    fn fluid(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.len()).filter(|&i| self.kind[i] == Kind::Fluid)
    }

    /// m_w for a wheel particle, m_f = rho0 l0^3 for fluid and wall.
    fn mass(&self, i: usize) -> f64 {
        match (self.kind[i], &self.wheel) {
            (Kind::Wheel, Some(wheel)) => wheel.particle_mass,
            _ => self.constants.fluid_mass,
        }
    }

    /// A neighbour grid of the current positions, for any radius up to the largest.
    fn grid(&self) -> Grid {
        Grid::new(&self.position, &self.kind, self.constants.search_radius())
    }
}
