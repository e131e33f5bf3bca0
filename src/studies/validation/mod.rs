//! Validation cases (docs/ACCURACY.md): each runs one experiment or exact solution headless on
//! the GPU (through `sim::Stepper`) and returns its measurements and its cost.

pub mod dam_break;
pub mod damping;
pub mod hydrostatic;
pub mod precision;
mod run;
pub mod static_torque;
pub mod wheel;

pub use run::{Cost, Run};

/// `--set`-style overrides (`("physics.sound_speed", "20")`) on top of a case's own.
pub type Overrides = [(String, String)];

/// An override from a key and any displayable value.
pub fn set(key: &str, value: impl std::fmt::Display) -> (String, String) {
    (key.to_string(), value.to_string())
}
