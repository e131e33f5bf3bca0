//! Numerical trouble, caught when it happens: NaN or infinity, speeds far past any physical
//! one for the scene, crushed particles. Checked on every frame's statistics, before the
//! frame is drawn from that state.

use super::buffers::FrameStats;
use crate::physics::Constants;
use crate::scenario::{InitialState, Scenario};

/// Bounds that no healthy run of the scene crosses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// m/s.
    pub max_speed: f64,
    pub max_density_ratio: f64,
    /// Particles allowed to leave the domain (a splash over the rim is normal; many
    /// escaping through the walls is not).
    pub max_escaped: u32,
}

/// What failed, for a message that says what to change.
#[derive(Debug, Clone, PartialEq)]
pub struct Trouble {
    pub check: &'static str,
    pub detail: String,
    pub advice: &'static str,
}

impl Bounds {
    /// Speed: ten times the largest of the free-fall speed from the top of the domain, the
    /// initial water speeds and the wheel's initial tip speed. Not the virtual sound speed:
    /// no particle moves at c, and a bound of 10 c let unstable runs through
    /// (docs/STABILITY.md).
    /// Density: n/n0 above 2 means particles sit on top of each other. Escape: 2% of the
    /// fluid (at least 10 particles).
    pub fn for_scene(scenario: &Scenario, initial: &InitialState, constants: &Constants) -> Bounds {
        let height = initial.domain_max.y - initial.domain_min.y;
        let fall = (2.0 * constants.gravity.length() * height).sqrt();
        let water = scenario
            .water
            .iter()
            .map(|w| glam::DVec3::from(w.velocity).length())
            .chain(initial.inflow.map(|f| f.velocity.length()))
            .fold(0.0, f64::max);
        let tip = scenario
            .wheel
            .as_ref()
            .map_or(0.0, |w| (w.omega * w.radius).abs());
        // The inflow's pool counts: it is water the run will hold.
        let fluid = (initial.count(crate::particle::Kind::Fluid) + initial.pool()) as u32;
        Bounds {
            max_speed: 10.0 * fall.max(water).max(tip),
            max_density_ratio: 2.0,
            max_escaped: (fluid / 50).max(10),
        }
    }

    pub fn check(&self, stats: &FrameStats) -> Result<(), Trouble> {
        if stats.non_finite > 0 {
            return Err(Trouble {
                check: "NaN or infinite values",
                detail: format!("{} particles have a position or velocity that is not finite", stats.non_finite),
                advice: "lower time.courant_acoustic and time.courant_flow (e.g. halve them), or raise physics.sound_speed",
            });
        }
        if stats.max_speed as f64 > self.max_speed {
            return Err(Trouble {
                check: "speed bound",
                detail: format!(
                    "a particle moves at {:.3} m/s, past the bound of {:.1} m/s for this scene",
                    stats.max_speed, self.max_speed
                ),
                advice: "lower time.courant_flow and time.courant_acoustic, or start particles further apart",
            });
        }
        let escaped = stats.escaped;
        if escaped > self.max_escaped {
            return Err(Trouble {
                check: "escape bound",
                detail: format!(
                    "{escaped} particles have left the domain, more than the {} allowed",
                    self.max_escaped
                ),
                advice: "lower time.courant_flow and time.courant_acoustic, or give the tank more tank.headroom",
            });
        }
        if stats.max_density_ratio as f64 > self.max_density_ratio {
            return Err(Trouble {
                check: "density bound",
                detail: format!(
                    "a particle's number density is {:.2} n0, past {:.1} n0",
                    stats.max_density_ratio, self.max_density_ratio
                ),
                advice: "raise physics.sound_speed or lower time.courant_acoustic",
            });
        }
        Ok(())
    }
}
