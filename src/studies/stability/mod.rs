//! Stress tests of the explicit scheme, which is only conditionally stable: the largest
//! stable Courant numbers of each shipped scene, long runs at default settings, hard cases,
//! and the run-time detection of unstable settings (docs/STABILITY.md).

pub mod chart;
pub mod detection;
pub mod hard_cases;
pub mod limits;
pub mod long_run;
pub mod run;
pub mod scene;
mod summary;

use crate::gpu::Gpu;
use detection::Detection;
use hard_cases::{HardCase, HardResult};
use limits::{Bisection, Courant, Limit, LimitCase, RunCache};
use long_run::LongRun;
use std::path::PathBuf;
use std::time::Instant;

/// The shipped scenarios whose stability limits are measured (`cross-drop` stands for the
/// cross wheel: the fed `cross` has no fixed amount of water to bisect over), and the four
/// wheel patterns of the long runs.
pub const SCENARIOS: [&str; 6] = [
    "cross-drop",
    "cross-stream",
    "x",
    "x-jet",
    "dam-break",
    "hydrostatic",
];
pub const WHEEL_PATTERNS: [&str; 4] = ["cross", "cross-stream", "x", "x-jet"];

#[derive(Debug, Clone, PartialEq)]
pub struct StabilityOptions {
    /// The full plan (a GPU); otherwise the reduced one (a CPU in under 15 minutes).
    pub full: bool,
    /// Folder for the CSVs, charts and `summary.md`; created if missing.
    pub out: PathBuf,
}

/// What is run.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    pub name: &'static str,
    pub limit_cases: Vec<LimitCase>,
    pub bisection: Bisection,
    /// Spacing of the long runs as a multiple of each scenario's own.
    pub long_run_coarsening: f64,
    pub long_run_frames: u32,
    pub hard_case_frames: u32,
    pub detection_frames: u32,
}

/// The coarser of the two resolutions of the limits.
pub const COARSE: f64 = 1.5;

fn cases(scenarios: &[&str], coarsening: f64, sound_speeds: &[f64], flow: bool) -> Vec<LimitCase> {
    let mut cases = Vec::new();
    for name in scenarios {
        for &sound_speed in sound_speeds {
            let mut courants = vec![Courant::Acoustic];
            if flow && sound_speed == 12.0 {
                courants.push(Courant::Flow);
            }
            for courant in courants {
                cases.push(LimitCase {
                    scenario: name.to_string(),
                    coarsening,
                    sound_speed,
                    courant,
                });
            }
        }
    }
    cases
}

impl Plan {
    /// Limits at 1.5 l0 for every scene at c = 12, at c = 40 for two of them, and at the
    /// hydrostatic tank's own spacing; long runs of 300 frames at 1.5 l0.
    pub fn reduced() -> Plan {
        let mut limit_cases = cases(&SCENARIOS, COARSE, &[12.0], true);
        limit_cases.extend(cases(
            &["cross-drop", "hydrostatic"],
            COARSE,
            &[40.0],
            false,
        ));
        limit_cases.extend(cases(&["hydrostatic"], 1.0, &[12.0], false));
        Plan {
            name: "reduced",
            limit_cases,
            bisection: Bisection {
                duration: 0.3,
                tolerance: 0.1,
            },
            long_run_coarsening: COARSE,
            long_run_frames: 300,
            hard_case_frames: 30,
            detection_frames: 20,
        }
    }

    /// Limits at both resolutions, c = 12, 20 and 40; long runs of 2000 frames at the
    /// scenarios' own spacing.
    pub fn full() -> Plan {
        let mut limit_cases = Vec::new();
        for coarsening in [1.0, COARSE] {
            limit_cases.extend(cases(&SCENARIOS, coarsening, &[12.0, 20.0, 40.0], true));
        }
        Plan {
            name: "full",
            limit_cases,
            bisection: Bisection {
                duration: 0.5,
                tolerance: 0.05,
            },
            long_run_coarsening: 1.0,
            long_run_frames: 2000,
            hard_case_frames: 300,
            detection_frames: 60,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct StabilityReport {
    pub plan: Plan,
    pub device: String,
    pub limits: Vec<Limit>,
    pub long_runs: Vec<LongRun>,
    pub hard_cases: Vec<HardResult>,
    pub detections: Vec<Detection>,
    /// `summary.md` in the output folder: every table of the report.
    pub summary: PathBuf,
    pub seconds: f64,
}

impl StabilityReport {
    /// Every result that breaks a rule: a default that is not stable, a hard case or long
    /// run that failed the health check, a detection that fired where it must not (or not
    /// where it must).
    pub fn problems(&self) -> Vec<String> {
        let mut problems = Vec::new();
        for l in &self.limits {
            let t = l.default_trial();
            if !t.stable {
                problems.push(format!(
                    "{} (l0 = {} m), c = {}: the default {} Courant number {} is unstable ({})",
                    l.case.scenario,
                    l.spacing,
                    l.case.sound_speed,
                    l.case.courant.name(),
                    t.value,
                    l.criteria.failure(&t.outcome).unwrap_or_default()
                ));
            }
        }
        for r in &self.long_runs {
            if let Some((frame, t)) = &r.outcome.trouble {
                problems.push(format!(
                    "long run {}: {} at frame {frame}: {}",
                    r.scenario, t.check, t.detail
                ));
            }
        }
        for h in &self.hard_cases {
            if let Some((frame, t)) = &h.outcome.trouble {
                problems.push(format!(
                    "hard case {}: {} at frame {frame}: {}",
                    h.case.name(),
                    t.check,
                    t.detail
                ));
            }
        }
        for d in &self.detections {
            if !d.as_expected() {
                problems.push(format!(
                    "detection at courant_acoustic = {}, c = {}: expected {}, got {}",
                    d.setting.courant_acoustic,
                    d.setting.sound_speed,
                    if d.setting.unstable {
                        "a health failure"
                    } else {
                        "none"
                    },
                    d.outcome.health()
                ));
            }
        }
        problems
    }
}

/// Run the plan (`options.full` or the reduced one) and write its results under
/// `options.out`. Needs the `scenarios/` folder in the working directory.
pub fn stability(options: &StabilityOptions) -> anyhow::Result<StabilityReport> {
    let started = Instant::now();
    let plan = if options.full {
        Plan::full()
    } else {
        Plan::reduced()
    };
    std::fs::create_dir_all(&options.out)?;
    let gpu = Gpu::new()?;
    let progress = |what: String| {
        eprintln!(
            "stability [{:>5.0} s] {what}",
            started.elapsed().as_secs_f64()
        )
    };

    let mut limits = Vec::new();
    let mut cache = RunCache::default();
    for case in &plan.limit_cases {
        let limit = limits::find_limit(&gpu, case, &plan.bisection, &mut cache)?;
        progress(format!(
            "{} x{} c = {} {}: stable to {:.3}, unstable at {}",
            case.scenario,
            case.coarsening,
            case.sound_speed,
            case.courant.name(),
            limit.stable,
            limit.unstable.map_or("-".into(), |u| format!("{u:.3}"))
        ));
        limits.push(limit);
    }
    let mut long_runs = Vec::new();
    for name in WHEEL_PATTERNS {
        let run = long_run::long_run(
            &gpu,
            name,
            plan.long_run_coarsening,
            plan.long_run_frames,
            &options.out,
        )?;
        progress(format!("long run {name}: {} frames", run.outcome.frames));
        long_runs.push(run);
    }
    let mut hard_cases = Vec::new();
    for case in HardCase::ALL {
        let result = hard_cases::run_case(&gpu, case, plan.hard_case_frames)?;
        progress(format!(
            "hard case {}: {}",
            case.name(),
            result.outcome.health()
        ));
        hard_cases.push(result);
    }
    let mut detections = Vec::new();
    for setting in &detection::SETTINGS {
        detections.push(detection::detect(&gpu, setting, plan.detection_frames)?);
    }
    let mut report = StabilityReport {
        plan,
        device: gpu.describe(),
        limits,
        long_runs,
        hard_cases,
        detections,
        summary: options.out.join("summary.md"),
        seconds: 0.0,
    };
    report.seconds = started.elapsed().as_secs_f64();
    summary::write(&report, &options.out)?;
    Ok(report)
}
