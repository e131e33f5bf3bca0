//! Explicit MPS (Moving Particle Semi-implicit) simulation of water turning a water wheel,
//! on one wgpu device, rendered off-screen as point sprites.

pub mod gpu;
pub mod output;
pub mod particle;
pub mod physics;
pub mod reference;
pub mod render;
pub mod run;
pub mod scenario;
pub mod sim;
pub mod studies;
pub mod sweep;
pub mod walls;
pub mod wheel;
