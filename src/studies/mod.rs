//! The studies: benchmarks, stability and validation. They run scenes through the public
//! API of the simulation (`sim::Stepper`) and the output module, and nothing in the product
//! imports them (`tests/structure.rs` checks both).

pub mod bench;
pub mod stability;
mod table;
pub mod validation;
