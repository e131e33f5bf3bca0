//! Benchmarks: speed per scenario and per pass (`speed`, with the surface style's drawing by
//! pass from `drawing`), its scaling with the particle count (`scaling`), and run time
//! against error over settings of the method (`accuracy`).

pub mod accuracy;
pub mod coupling;
pub mod drawing;
pub mod grid;
pub mod power;
pub mod scaling;
pub mod speed;

pub use accuracy::{accuracy, AccuracyOptions, Record};
