//! Benchmarks: run time against error over settings of the method (`accuracy`).

pub mod accuracy;
mod chart;
pub mod grid;

pub use accuracy::{accuracy, AccuracyOptions, Record};
