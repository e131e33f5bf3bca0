//! Scenes that stress the scheme where it is weakest: impacts on a moving wheel, a fast
//! wheel, particles started too close to a wall or to each other, a lone particle, and a
//! tank with no water. At default settings none may produce NaN or an unbounded speed.

use super::run::{run, Outcome};
use crate::gpu::Gpu;
use crate::particle::Kind;
use crate::physics::Constants;
use crate::scenario::{
    BladeTip, InitialState, Particles, Physics, Render, Scenario, Tank, Time, Video, WaterBlock,
    WheelShape, WheelSpec,
};
use std::ops::ControlFlow;

/// The spacing of every hard case (m).
const SPACING: f64 = 0.01;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HardCase {
    /// A block of water released at the top of the tank onto a wheel spinning at 5 rad/s.
    DropOntoSpinningWheel,
    /// A wheel started at a tip speed of half the sound speed in still water.
    FastWheelInStillWater,
    /// Still water whose layers along the floor and sides start 0.5 l0 from the walls.
    NearWalls,
    /// Still water with every other lattice column shifted so that pairs start 0.5 l0 apart.
    ClosePairs,
    /// One fluid particle falling alone in an empty tank.
    IsolatedParticle,
    /// A wheel spinning at 10 rad/s in a tank with no water.
    WheelOnly,
}

impl HardCase {
    pub const ALL: [HardCase; 6] = [
        HardCase::DropOntoSpinningWheel,
        HardCase::FastWheelInStillWater,
        HardCase::NearWalls,
        HardCase::ClosePairs,
        HardCase::IsolatedParticle,
        HardCase::WheelOnly,
    ];

    pub fn name(self) -> &'static str {
        match self {
            HardCase::DropOntoSpinningWheel => "drop onto spinning wheel",
            HardCase::FastWheelInStillWater => "fast wheel in still water",
            HardCase::NearWalls => "0.5 l0 from the walls",
            HardCase::ClosePairs => "pairs 0.5 l0 apart",
            HardCase::IsolatedParticle => "isolated particle",
            HardCase::WheelOnly => "wheel only, no water",
        }
    }

    /// The scene at default physics and time settings.
    pub fn build(self) -> (Scenario, InitialState) {
        let still_pool = |size: [f64; 3], depth: f64| WaterBlock {
            min: [0.0; 3],
            max: [size[0], depth, size[2]],
            velocity: [0.0; 3],
        };
        let wide = [0.24, 0.24, 0.1];
        let scenario = match self {
            HardCase::DropOntoSpinningWheel => {
                let size = [0.24, 0.32, 0.1];
                let block = WaterBlock {
                    min: [0.03, 0.26, 0.0],
                    max: [0.21, 0.32, 0.1],
                    velocity: [0.0; 3],
                };
                scene(size, vec![block], Some(wheel(5.0)))
            }
            HardCase::FastWheelInStillWater => {
                let tip_speed = 0.5 * Physics::default().sound_speed;
                let spec = wheel(tip_speed / WHEEL_RADIUS);
                scene(wide, vec![still_pool(wide, 0.12)], Some(spec))
            }
            HardCase::NearWalls | HardCase::ClosePairs => {
                // Tall enough that the jet the released pressure throws up stays inside.
                let size = [0.16, 0.24, 0.1];
                scene(size, vec![still_pool(size, 0.1)], None)
            }
            HardCase::IsolatedParticle => {
                // Holds exactly one lattice site, (7.5, 14.5, 4.5) l0.
                let speck = WaterBlock {
                    min: [0.07, 0.14, 0.04],
                    max: [0.08, 0.15, 0.05],
                    velocity: [0.0; 3],
                };
                scene([0.16, 0.2, 0.1], vec![speck], None)
            }
            HardCase::WheelOnly => scene(wide, Vec::new(), Some(wheel(10.0))),
        };
        let mut initial = InitialState::build(&scenario);
        let l0 = initial.spacing;
        let size = initial.tank_size;
        for i in 0..initial.position.len() {
            if initial.kind[i] != Kind::Fluid {
                continue;
            }
            let p = &mut initial.position[i];
            match self {
                HardCase::NearWalls => {
                    // The top is open: only the floor (y) and the four sides.
                    for a in 0..3 {
                        if p[a] < l0 {
                            p[a] -= 0.5 * l0;
                        } else if a != 1 && p[a] > size[a] - l0 {
                            p[a] += 0.5 * l0;
                        }
                    }
                }
                HardCase::ClosePairs if (p.x / l0).floor() as i64 % 2 == 0 => {
                    p.x += 0.5 * l0;
                }
                _ => {}
            }
        }
        (scenario, initial)
    }
}

const WHEEL_RADIUS: f64 = 0.08;

fn wheel(omega: f64) -> WheelSpec {
    WheelSpec {
        shape: WheelShape::Cross,
        axis: None,
        centre: [0.12, 0.11, 0.05],
        radius: WHEEL_RADIUS,
        tip: BladeTip::Site,
        blades: 4,
        blade_width: 8,
        blade_thickness: 1,
        lip: 0,
        density: 500.0,
        omega,
        fixed: false,
        coupling: crate::scenario::Coupling::Impulse,
        friction_torque: 0.0,
        load_torque: 0.0,
        load_coefficient: 0.0,
    }
}

pub(super) fn scene(size: [f64; 3], water: Vec<WaterBlock>, wheel: Option<WheelSpec>) -> Scenario {
    Scenario {
        particles: Particles { spacing: SPACING },
        tank: Tank {
            size,
            wall_layers: 3,
            headroom: None,
            boundary: Default::default(),
        },
        water,
        wheel,
        inflow: None,
        drain: None,
        physics: Physics::default(),
        time: Time::default(),
        render: Render::default(),
        video: Video::default(),
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct HardResult {
    pub case: HardCase,
    pub outcome: Outcome,
    /// The speed bound of `health::Bounds` for the scene (m/s).
    pub speed_bound: f64,
    /// The wheel's angular velocity at the start and the end (rad/s).
    pub wheel_omega: Option<(f64, f64)>,
}

/// Run the case for `frames` frames at default settings.
pub fn run_case(gpu: &Gpu, case: HardCase, frames: u32) -> anyhow::Result<HardResult> {
    let (scenario, initial) = case.build();
    let constants = Constants::new(&scenario.physics, initial.spacing);
    let speed_bound = crate::sim::Bounds::for_scene(&scenario, &initial, &constants).max_speed;
    let mut omega = None;
    let outcome = run(gpu, &scenario, &initial, frames, |f| {
        omega = Some(f.stats.wheel_omega as f64);
        ControlFlow::Continue(())
    })?;
    let wheel_omega = initial
        .wheel
        .as_ref()
        .map(|w| (w.omega, omega.unwrap_or(w.omega)));
    Ok(HardResult {
        case,
        outcome,
        speed_bound,
        wheel_omega,
    })
}
