//! The largest stable Courant numbers of a scene: bisection over a fixed simulated time, one
//! number raised while the other stays at its default.

use super::run::{run, Outcome};
use super::scene;
use crate::gpu::Gpu;
use crate::physics::Constants;
use crate::scenario::{InitialState, Scenario, Time};
use crate::sim::FramePlan;
use std::collections::HashMap;
use std::ops::ControlFlow;

/// Which Courant number of `sim::FramePlan` is searched.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Courant {
    /// dt |u|max / l0.
    Flow,
    /// dt c / l0.
    Acoustic,
}

impl Courant {
    pub fn name(self) -> &'static str {
        match self {
            Courant::Flow => "flow",
            Courant::Acoustic => "acoustic",
        }
    }

    /// The number's value in `time`.
    pub fn value_in(self, time: &Time) -> f64 {
        match self {
            Courant::Flow => time.courant_flow,
            Courant::Acoustic => time.courant_acoustic,
        }
    }

    /// The largest value searched. Flow: 1, the scenario check's largest (a particle moving
    /// l0 per step). Acoustic: 8, past the check's 2, which every scene here survives.
    pub fn ceiling(self) -> f64 {
        match self {
            Courant::Flow => 1.0,
            Courant::Acoustic => 8.0,
        }
    }

    /// Frames of the run in which this number set dt.
    pub fn limited(self, outcome: &Outcome) -> u32 {
        match self {
            Courant::Flow => outcome.flow_limited,
            Courant::Acoustic => outcome.acoustic_limited,
        }
    }
}

/// One scene and number to search.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitCase {
    pub scenario: String,
    /// Spacing as a multiple of the scenario's own (1.5: a coarser run).
    pub coarsening: f64,
    pub sound_speed: f64,
    pub courant: Courant,
}

/// How long each trial runs and when the search stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bisection {
    /// Simulated seconds per trial.
    pub duration: f64,
    /// Stop when the smallest unstable value is within this fraction of the largest stable.
    pub tolerance: f64,
}

/// One value tried.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    pub value: f64,
    pub stable: bool,
    /// False where the result was inferred: the number never set dt at a smaller stable
    /// value, so this run would have stepped exactly as that one did.
    pub ran: bool,
    pub outcome: Outcome,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Limit {
    pub case: LimitCase,
    /// The scenario's own value of the number, where the search starts.
    pub default: f64,
    pub spacing: f64,
    pub fluid: u32,
    pub criteria: Criteria,
    /// The largest value found stable (0 if even the smallest tried was not).
    pub stable: f64,
    /// The smallest value found unstable; None: stable up to the ceiling.
    pub unstable: Option<f64>,
    /// In the order tried.
    pub trials: Vec<Trial>,
}

impl Limit {
    pub fn default_trial(&self) -> &Trial {
        &self.trials[0]
    }

    /// How far the default may be raised and stay stable (largest stable / default).
    pub fn margin(&self) -> f64 {
        self.stable / self.default
    }

    /// The trial at the largest stable value.
    pub fn at_limit(&self) -> Option<&Trial> {
        self.trials
            .iter()
            .filter(|t| t.stable)
            .max_by(|a, b| a.value.total_cmp(&b.value))
    }

    /// The trial at the smallest unstable value.
    pub fn past_limit(&self) -> Option<&Trial> {
        self.trials
            .iter()
            .filter(|t| !t.stable)
            .min_by(|a, b| a.value.total_cmp(&b.value))
    }

    /// Wall-clock seconds of the trials run (a trial shared with another search counts in both).
    pub fn seconds(&self) -> f64 {
        self.trials
            .iter()
            .filter(|t| t.ran)
            .map(|t| t.outcome.seconds)
            .sum()
    }
}

/// What a trial must meet to count as stable, beyond the health check (whose speed bound,
/// ten times the sound speed, lets a still tank reach several m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Criteria {
    /// Escaped particles: a few splashes, not a burst (max(2, fluid / 500)).
    pub escaped: u32,
    /// Twice the largest fluid speed of the run at default settings: more means the time
    /// step, not the flow, sets the speeds.
    pub max_speed: f64,
}

impl Criteria {
    pub fn new(fluid: u32) -> Criteria {
        Criteria {
            escaped: (fluid / 500).max(2),
            max_speed: f64::INFINITY,
        }
    }

    /// Why the run is not stable, or None.
    pub fn failure(&self, o: &Outcome) -> Option<String> {
        if o.trouble.is_some() {
            Some(o.health())
        } else if o.escaped > self.escaped {
            Some(format!("{} escaped", o.escaped))
        } else if o.max_speed > self.max_speed {
            Some(format!("speed {:.2} m/s > 2x default", o.max_speed))
        } else {
            None
        }
    }

    fn exceeded(&self, stats: &crate::sim::FrameStats) -> bool {
        stats.escaped > self.escaped || stats.max_speed as f64 > self.max_speed
    }
}

/// Outcomes already run, by scene and settings: the flow and the acoustic search of a scene
/// share their first trial, which has both numbers at their defaults.
#[derive(Debug, Default)]
pub struct RunCache(HashMap<String, Outcome>);

/// Search the largest stable value of the case's number: the default first, then the
/// ceiling, then bisect (geometrically) between the largest stable and smallest unstable
/// value. Assumes stability is lost once and for all as the number grows.
pub fn find_limit(
    gpu: &Gpu,
    case: &LimitCase,
    bisection: &Bisection,
    cache: &mut RunCache,
) -> anyhow::Result<Limit> {
    let courant = case.courant;
    let mut search = Search::new(gpu, case, bisection, cache)?;
    let mut limit = search.limit();
    let default = limit.default;
    let default_stable = search.trial(default, &mut limit)?;
    limit.criteria.max_speed = 2.0 * limit.trials[0].outcome.max_speed;
    let (mut lo, mut hi) = if default_stable {
        if search.trial(courant.ceiling(), &mut limit)? {
            return Ok(limit);
        }
        (default, courant.ceiling())
    } else {
        (0.0, default)
    };
    // Where even the default fails, give up below a sixteenth of it.
    while hi > lo * (1.0 + bisection.tolerance) && hi > default / 16.0 {
        let Some(mid) = search.between(lo, hi) else {
            break;
        };
        if search.trial(mid, &mut limit)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(limit)
}

/// One case's search: its scene at the case's sound speed, and the runs it makes.
struct Search<'a> {
    gpu: &'a Gpu,
    case: &'a LimitCase,
    base: Scenario,
    initial: InitialState,
    /// Frames per trial.
    frames: u32,
    cache: &'a mut RunCache,
}

impl<'a> Search<'a> {
    fn new(
        gpu: &'a Gpu,
        case: &'a LimitCase,
        bisection: &Bisection,
        cache: &'a mut RunCache,
    ) -> anyhow::Result<Search<'a>> {
        let base = scene::load(
            &case.scenario,
            case.coarsening,
            &[("physics.sound_speed".into(), case.sound_speed.to_string())],
        )?;
        let initial = InitialState::build(&base);
        let frames = (bisection.duration / base.time.frame_interval).ceil() as u32;
        Ok(Search {
            gpu,
            case,
            base,
            initial,
            frames,
            cache,
        })
    }

    /// The limit before any trial.
    fn limit(&self) -> Limit {
        let fluid = self.initial.count(crate::particle::Kind::Fluid) as u32;
        Limit {
            case: self.case.clone(),
            default: self.case.courant.value_in(&self.base.time),
            spacing: self.initial.spacing,
            fluid,
            criteria: Criteria::new(fluid),
            stable: 0.0,
            unstable: None,
            trials: Vec::new(),
        }
    }

    /// Try `value` and add the trial to `limit`; whether it was stable.
    fn trial(&mut self, value: f64, limit: &mut Limit) -> anyhow::Result<bool> {
        let courant = self.case.courant;
        let unchanged = limit
            .trials
            .iter()
            .find(|t| t.stable && t.value <= value && courant.limited(&t.outcome) == 0);
        let trial = match unchanged {
            Some(t) => Trial {
                value,
                ran: false,
                ..t.clone()
            },
            None => {
                let outcome = self.outcome(value, limit.criteria)?;
                Trial {
                    value,
                    stable: limit.criteria.failure(&outcome).is_none(),
                    ran: true,
                    outcome,
                }
            }
        };
        let stable = trial.stable;
        if stable {
            limit.stable = limit.stable.max(value);
        } else {
            limit.unstable = Some(limit.unstable.map_or(value, |u: f64| u.min(value)));
        }
        limit.trials.push(trial);
        Ok(stable)
    }

    /// The run at `value`, from the cache or run now (stopped once past `criteria`).
    fn outcome(&mut self, value: f64, criteria: Criteria) -> anyhow::Result<Outcome> {
        let mut scenario = self.base.clone();
        match self.case.courant {
            Courant::Flow => scenario.time.courant_flow = value,
            Courant::Acoustic => scenario.time.courant_acoustic = value,
        }
        let t = &scenario.time;
        let key = format!(
            "{} {} {} {} {} {}",
            self.case.scenario,
            self.case.coarsening,
            self.case.sound_speed,
            t.courant_flow,
            t.courant_acoustic,
            self.frames
        );
        if let Some(outcome) = self.cache.0.get(&key) {
            return Ok(outcome.clone());
        }
        let outcome = run(self.gpu, &scenario, &self.initial, self.frames, |f| {
            if criteria.exceeded(f.stats) {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })?;
        self.cache.0.insert(key, outcome.clone());
        Ok(outcome)
    }

    /// Sub-steps per frame at an acoustic number of `value`.
    fn acoustic_substeps(&self, value: f64) -> f64 {
        let constants = Constants::new(&self.base.physics, self.initial.spacing);
        let time = Time {
            courant_flow: f64::INFINITY,
            courant_acoustic: value,
            ..self.base.time.clone()
        };
        FramePlan::new(&time, &constants, 0.0).substeps as f64
    }

    /// The next value to try between `lo` (stable) and `hi` (unstable), or None where none
    /// would step differently from both.
    fn between(&self, lo: f64, hi: f64) -> Option<f64> {
        let mid = if lo > 0.0 { (lo * hi).sqrt() } else { 0.5 * hi };
        if self.case.courant == Courant::Flow {
            return Some(mid);
        }
        // Acoustic values step alike within each interval that gives the same n sub-steps
        // per frame, so only K / n (K = T c / l0) is tried, a hair above so that n is exact.
        let k = self.base.time.frame_interval * self.case.sound_speed / self.initial.spacing;
        let fewest = self.acoustic_substeps(hi) + 1.0;
        let most = if lo > 0.0 {
            self.acoustic_substeps(lo) - 1.0
        } else {
            f64::INFINITY
        };
        (fewest <= most).then(|| k / (k / mid).round().clamp(fewest, most) * (1.0 + 1e-9))
    }
}
