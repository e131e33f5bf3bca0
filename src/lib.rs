//! Explicit MPS (Moving Particle Semi-implicit) simulation of water turning a water wheel,
//! on one wgpu device, rendered off-screen as point sprites.

pub mod gpu;
pub mod particle;
pub mod scenario;
pub mod physics;
pub mod render;
