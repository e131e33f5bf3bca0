//! Shared by the integration tests: the device, small random particle sets and the golden
//! image comparison. Each test binary uses a part of it.
#![allow(dead_code)]

pub mod golden;

use mps_wheel::gpu::Gpu;
use mps_wheel::particle::Kind;
use mps_wheel::scenario::{Boundary, InitialState, Physics, Scenario};

/// The test device: lavapipe on CI (VK_ICD_FILENAMES pins it in `.ci/run`).
pub fn gpu() -> Gpu {
    Gpu::new().unwrap_or_else(|e| panic!("{e}"))
}

/// The tiny wheel scenario of the fast end-to-end tests.
pub const TINY: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/scenarios/tiny-wheel.toml"
);

/// Options that render `frames` frames of the tiny scenario into `out`, quietly, no video.
pub fn tiny_options(out: &std::path::Path, frames: u32) -> mps_wheel::run::RunOptions {
    mps_wheel::run::RunOptions {
        scenario: TINY.into(),
        frames: Some(frames),
        out: Some(out.to_path_buf()),
        no_video: true,
        force: true,
        quiet: true,
        ..Default::default()
    }
}

/// A scenario from TOML text.
pub fn scenario(text: &str) -> Scenario {
    toml::from_str(text).unwrap_or_else(|e| panic!("{e}"))
}

/// xorshift64*: reproducible numbers in [0, 1) without a dependency.
pub struct Random(u64);

impl Random {
    pub fn new(seed: u64) -> Random {
        Random(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [-1, 1).
    pub fn signed(&mut self) -> f64 {
        2.0 * self.next() - 1.0
    }
}

/// Both ways the walls can act: as fields, and as the seed's particles.
pub const BOUNDARIES: [Boundary; 2] = [Boundary::Fields, Boundary::Particles];

/// About 1500 fluid particles on a jittered lattice (±0.15 l0) with random velocities
/// (±0.3 m/s) in a small tank, optionally around a wheel, its walls as `boundary`.
pub fn random_state(seed: u64, with_wheel: bool, boundary: Boundary) -> (InitialState, Physics) {
    let (initial, scenario) = random_scene(seed, with_wheel, boundary);
    (initial, scenario.physics)
}

/// The same with its scenario, for a run through the stepper.
pub fn random_scene(seed: u64, with_wheel: bool, boundary: Boundary) -> (InitialState, Scenario) {
    random_scene_in([0.24, 0.2, 0.12], seed, with_wheel, boundary)
}

/// The same water (a block 0.24 x 0.1 x 0.12 m in the corner) in a tank of `size` (m).
pub fn random_scene_in(
    size: [f64; 3],
    seed: u64,
    with_wheel: bool,
    boundary: Boundary,
) -> (InitialState, Scenario) {
    let wheel = if with_wheel {
        "[wheel]\nshape = \"cross\"\ncentre = [0.12, 0.1, 0.06]\nradius = 0.07\nblade_width = 10\nblade_thickness = 3\ndensity = 700.0\nomega = 2.0\ncoupling = \"impulse\"\n"
    } else {
        ""
    };
    let mut s = scenario(&format!(
        "[particles]\nspacing = 0.01\n[tank]\nsize = {size:?}\n\
         [[water]]\nmin = [0.0, 0.0, 0.0]\nmax = [0.24, 0.1, 0.12]\n{wheel}"
    ));
    s.tank.boundary = boundary;
    let mut initial = InitialState::build(&s);
    let mut random = Random::new(seed);
    let l0 = initial.spacing;
    for i in 0..initial.position.len() {
        if initial.kind[i] == Kind::Fluid {
            for a in 0..3 {
                initial.position[i][a] += 0.15 * l0 * random.signed();
                initial.velocity[i][a] = 0.3 * random.signed();
            }
        }
    }
    (initial, s)
}
