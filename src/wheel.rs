//! The rigid wheel: its body and its dynamics.

use glam::DVec3;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq, Eq)]
pub enum Coupling {
    /// Collision impulses only (seed sec. 4).
    #[serde(rename = "impulse")]
    Impulse,
    /// Collision impulses and the force of the water's pressure on the wheel (docs/WHEEL.md).
    #[default]
    #[serde(rename = "impulse+pressure")]
    ImpulsePressure,
}

/// The rigid wheel: its axle, state and the rest positions of its particles (seed sec. 4).
#[derive(Debug, Clone, PartialEq)]
pub struct WheelBody {
    /// A point on the axle.
    pub centre: DVec3,
    /// Unit vector along the axle.
    pub axis: DVec3,
    pub angle: f64,
    pub omega: f64,
    pub fixed: bool,
    /// Mass of one wheel particle, density * l0^3.
    pub particle_mass: f64,
    /// I = sum m r^2 about the axle (eq. 11).
    pub inertia: f64,
    /// Offsets of the wheel's particles from `centre` at angle 0, in particle order.
    pub rest: Vec<DVec3>,
    /// Index of the first wheel particle in the particle arrays.
    pub first: usize,
    pub coupling: Coupling,
    /// N m, opposing the rotation.
    pub friction_torque: f64,
    /// N m, opposing the rotation.
    pub load_torque: f64,
    /// N m s: a load torque of -load_coefficient omega.
    pub load_coefficient: f64,
}

/// Angular impulses (N m s) of a step that resist the rotation: (friction, load).
/// `omega` is the angular velocity the driving impulses gave; the resisting ones may stop
/// the wheel but never turn it backwards.
pub fn resisting_impulses(body: &WheelBody, omega: f64, dt: f64) -> (f64, f64) {
    let sign = if omega > 0.0 {
        1.0
    } else if omega < 0.0 {
        -1.0
    } else {
        0.0
    };
    let friction = -body.friction_torque * sign * dt;
    let load = -(body.load_torque * sign + body.load_coefficient * omega) * dt;
    let stopping = body.inertia * omega.abs();
    let total = (friction + load).abs();
    if total > stopping {
        let scale = stopping / total;
        (friction * scale, load * scale)
    } else {
        (friction, load)
    }
}

impl WheelBody {
    /// The largest distance of a wheel particle from the axle (m): the tip radius.
    pub fn reach(&self) -> f64 {
        self.rest
            .iter()
            .map(|r| (*r - self.axis * self.axis.dot(*r)).length())
            .fold(0.0, f64::max)
    }

    /// The offset of rest position `r` turned by `angle` about the axle (Rodrigues).
    pub fn rotate(&self, r: DVec3, angle: f64) -> DVec3 {
        let (s, c) = angle.sin_cos();
        let k = self.axis;
        r * c + k.cross(r) * s + k * k.dot(r) * (1.0 - c)
    }
}
