//! Settings that cannot be stable must be caught at run time: a small dam break run at
//! deliberately unstable settings, and at the defaults as the control, with the frame on
//! which `health::Bounds` fired.

use super::hard_cases::scene;
use super::run::{run, Outcome};
use crate::gpu::Gpu;
use crate::scenario::{InitialState, Scenario, WaterBlock};
use std::ops::ControlFlow;

/// A time step and sound speed to try, and whether the health check must fire.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setting {
    pub courant_acoustic: f64,
    pub sound_speed: f64,
    pub unstable: bool,
}

/// The defaults: the control, where the check must stay silent.
pub const DEFAULTS: Setting = Setting {
    courant_acoustic: 0.5,
    sound_speed: 12.0,
    unstable: false,
};

/// An acoustic number past the limit (beyond the scenario check's 2, set directly).
pub const PAST_ACOUSTIC_LIMIT: Setting = Setting {
    courant_acoustic: 4.0,
    sound_speed: 12.0,
    unstable: true,
};

/// A sound speed so low that the water compresses past 2 n0.
pub const LOW_SOUND_SPEED: Setting = Setting {
    courant_acoustic: 0.5,
    sound_speed: 0.5,
    unstable: true,
};

/// Past the acoustic limit at c = 40, where the speed bound (ten times c) is loose.
pub const PAST_ACOUSTIC_LIMIT_AT_C40: Setting = Setting {
    courant_acoustic: 4.0,
    sound_speed: 40.0,
    unstable: true,
};

pub const SETTINGS: [Setting; 4] = [
    DEFAULTS,
    PAST_ACOUSTIC_LIMIT,
    LOW_SOUND_SPEED,
    PAST_ACOUSTIC_LIMIT_AT_C40,
];

/// A column 8 x 14 x 6 l0 collapsing in a tank 24 x 24 x 6 l0.
pub fn small_dam_break(setting: &Setting) -> (Scenario, InitialState) {
    let column = WaterBlock {
        min: [0.0; 3],
        max: [0.08, 0.14, 0.06],
        velocity: [0.0; 3],
    };
    let mut scenario = scene([0.24, 0.24, 0.06], vec![column], None);
    scenario.time.courant_acoustic = setting.courant_acoustic;
    scenario.physics.sound_speed = setting.sound_speed;
    let initial = InitialState::build(&scenario);
    (scenario, initial)
}

#[derive(Debug, Clone, PartialEq)]
pub struct Detection {
    pub setting: Setting,
    pub outcome: Outcome,
}

impl Detection {
    /// The check fired exactly where the setting is unstable.
    pub fn as_expected(&self) -> bool {
        self.outcome.trouble.is_some() == self.setting.unstable
    }
}

pub fn detect(gpu: &Gpu, setting: &Setting, frames: u32) -> anyhow::Result<Detection> {
    let (scenario, initial) = small_dam_break(setting);
    let outcome = run(gpu, &scenario, &initial, frames, |_| {
        ControlFlow::Continue(())
    })?;
    Ok(Detection {
        setting: *setting,
        outcome,
    })
}
