//! The report on disk: `limits.csv`, `trials.csv` and `summary.md`, whose tables are the
//! ones docs/STABILITY.md quotes.

use super::chart::Scale;
use super::detection::Detection;
use super::hard_cases::HardResult;
use super::limits::{Limit, Trial};
use super::long_run::LongRun;
use super::StabilityReport;
use crate::output::csv::{number, text};
use crate::studies::table::{Column, Table};
use std::path::Path;

pub fn write(report: &StabilityReport, out: &Path) -> anyhow::Result<()> {
    limits_csv(&report.limits).write_csv(&out.join("limits.csv"))?;
    trials_csv(&report.limits).write_csv(&out.join("trials.csv"))?;
    let md = [
        heading(report),
        limits_section(&report.limits),
        long_runs_section(&report.long_runs),
        hard_cases_section(&report.hard_cases),
        detections_section(&report.detections),
        problems_section(report),
    ]
    .join("\n");
    crate::output::write_atomic(&report.summary, md.as_bytes())?;
    Ok(())
}

/// Why the search failed just past the limit, or "-".
fn failure_past(l: &Limit) -> String {
    l.past_limit().map_or("-".into(), |t| {
        l.criteria.failure(&t.outcome).unwrap_or_default()
    })
}

/// `limits.csv`: one row per searched number.
fn limits_csv(limits: &[Limit]) -> Table {
    let columns: [Column<Limit>; 15] = [
        ("scenario", |l| text(&l.case.scenario)),
        ("spacing_m", |l| number(l.spacing)),
        ("fluid", |l| l.fluid.to_string()),
        ("sound_speed_m_s", |l| number(l.case.sound_speed)),
        ("courant", |l| text(l.case.courant.name())),
        ("default", |l| number(l.default)),
        ("default_stable", |l| l.default_trial().stable.to_string()),
        ("largest_stable", |l| number(l.stable)),
        ("smallest_unstable", |l| {
            l.unstable.map_or(String::new(), number)
        }),
        ("margin", |l| number(l.margin())),
        ("acoustic_number_at_limit", |l| {
            number(l.at_limit().map_or(0.0, |t| t.outcome.acoustic_number))
        }),
        ("flow_number_at_limit", |l| {
            number(l.at_limit().map_or(0.0, |t| t.outcome.flow_number))
        }),
        ("failure_past_limit", |l| text(&failure_past(l))),
        ("trials_run", |l| {
            l.trials.iter().filter(|t| t.ran).count().to_string()
        }),
        ("seconds", |l| number(l.seconds())),
    ];
    Table::of(&columns, limits)
}

/// `trials.csv`: one row per value tried.
fn trials_csv(limits: &[Limit]) -> Table {
    let trials: Vec<(&Limit, &Trial)> = limits
        .iter()
        .flat_map(|l| l.trials.iter().map(move |t| (l, t)))
        .collect();
    let columns: [Column<(&Limit, &Trial)>; 18] = [
        ("scenario", |(l, _)| text(&l.case.scenario)),
        ("spacing_m", |(l, _)| number(l.spacing)),
        ("sound_speed_m_s", |(l, _)| number(l.case.sound_speed)),
        ("courant", |(l, _)| text(l.case.courant.name())),
        ("value", |(_, t)| number(t.value)),
        ("ran", |(_, t)| t.ran.to_string()),
        ("stable", |(_, t)| t.stable.to_string()),
        ("failure", |(l, t)| {
            text(&l.criteria.failure(&t.outcome).unwrap_or("-".into()))
        }),
        ("frames", |(_, t)| t.outcome.frames.to_string()),
        ("steps", |(_, t)| t.outcome.steps.to_string()),
        ("escaped", |(_, t)| t.outcome.escaped.to_string()),
        ("max_speed_m_s", |(_, t)| number(t.outcome.max_speed)),
        ("max_density_ratio", |(_, t)| {
            number(t.outcome.max_density_ratio)
        }),
        ("acoustic_number", |(_, t)| {
            number(t.outcome.acoustic_number)
        }),
        ("flow_number", |(_, t)| number(t.outcome.flow_number)),
        ("acoustic_limited_frames", |(_, t)| {
            t.outcome.acoustic_limited.to_string()
        }),
        ("flow_limited_frames", |(_, t)| {
            t.outcome.flow_limited.to_string()
        }),
        ("seconds", |(_, t)| number(t.outcome.seconds)),
    ];
    Table::of(&columns, &trials)
}

fn heading(report: &StabilityReport) -> String {
    let plan = &report.plan;
    format!(
        "# Stability report ({} plan)\n\nDevice: {}. Wall time: {:.0} s. Limits: {} s simulated \
         per trial, bisection to {}.\n",
        plan.name, report.device, report.seconds, plan.bisection.duration, plan.bisection.tolerance
    )
}

/// The largest stable value, starred where the other number set every frame's dt there.
fn largest_stable(l: &Limit) -> String {
    let governed = l
        .at_limit()
        .is_some_and(|t| l.case.courant.limited(&t.outcome) == 0);
    match l.at_limit() {
        Some(_) if l.stable > 0.0 => format!("{:.3}{}", l.stable, if governed { "*" } else { "" }),
        _ => "none".into(),
    }
}

fn limits_section(limits: &[Limit]) -> String {
    let columns: [Column<Limit>; 11] = [
        ("scenario", |l| l.case.scenario.clone()),
        ("l0 (m)", |l| l.spacing.to_string()),
        ("fluid", |l| l.fluid.to_string()),
        ("c (m/s)", |l| l.case.sound_speed.to_string()),
        ("number", |l| l.case.courant.name().into()),
        ("default", |l| {
            let t = l.default_trial();
            format!("{}{}", t.value, if t.stable { "" } else { " (unstable)" })
        }),
        ("largest stable", largest_stable),
        ("smallest unstable", |l| {
            l.unstable
                .map_or(format!("none <= {}", l.case.courant.ceiling()), |u| {
                    format!("{u:.3}")
                })
        }),
        ("margin", |l| {
            let bound = if l.unstable.is_none() { ">= " } else { "" };
            format!("{bound}{:.2}", l.margin())
        }),
        (
            "at limit: c dt/l0, u dt/l0; frames set by acoustic, flow",
            |l| {
                l.at_limit().map_or("-".into(), |t| {
                    let o = &t.outcome;
                    format!(
                        "{:.2}, {:.2}; {}, {} of {}",
                        o.acoustic_number,
                        o.flow_number,
                        o.acoustic_limited,
                        o.flow_limited,
                        o.frames
                    )
                })
            },
        ),
        ("past the limit", failure_past),
    ];
    format!(
        "## Largest stable Courant numbers\n\n\
         Stable: no health failure, at most max(2, fluid/500) escaped particles and no fluid \
         speed past twice the largest of the run at default settings. The other \
         number stays at its default. \"at limit\": the largest dt c / l0 and dt |u|max / l0 the \
         run at the largest stable value actually stepped at, and the frames whose dt each \
         number set (the rest: both gave the same sub-steps). *: at that value this number set \
         no frame's dt, the other one did, so the search learned nothing past it.\n\n{}",
        Table::of(&columns, limits)
    )
}

/// "min..max, step" with as many decimals as the step needs.
fn scale_text(s: &Scale) -> String {
    let decimals = (-s.step.log10().floor()).max(0.0) as usize;
    format!(
        "{:.*}..{:.*}, {:.*}",
        decimals, s.min, decimals, s.max, decimals, s.step
    )
}

fn long_runs_section(runs: &[LongRun]) -> String {
    let columns: [Column<LongRun>; 12] = [
        ("scenario", |r| r.scenario.clone()),
        ("l0 (m)", |r| r.spacing.to_string()),
        ("frames", |r| {
            format!("{} of {}", r.outcome.frames, r.frames_asked)
        }),
        ("health", |r| r.outcome.health()),
        ("max speed (m/s)", |r| format!("{:.3}", r.outcome.max_speed)),
        ("mean n/n0 first, last", |r| {
            let (first, last) = r.density_drift();
            format!("{first:.4}, {last:.4}")
        }),
        ("max n/n0", |r| {
            format!("{:.3}", r.outcome.max_density_ratio)
        }),
        ("escaped", |r| r.outcome.escaped.to_string()),
        ("peak wheel energy (J)", |r| {
            format!("{:.4e}", r.peak_wheel_energy())
        }),
        ("final omega (rad/s)", |r| {
            format!("{:.3}", r.samples.last().map_or(0.0, |s| s.wheel_omega))
        }),
        ("chart scales", |r| {
            let scales: Vec<String> = r.scales.iter().map(scale_text).collect();
            scales.join("; ")
        }),
        ("time scale", |r| scale_text(&r.time_scale)),
    ];
    format!(
        "## Long runs at default settings\n\n\
         Chart panels, top to bottom: max fluid speed (m/s), mean n/n0, escaped particles, wheel \
         kinetic energy 0.5 I omega^2 (J); time (s) across. Scales are min..max, gridline step.\n\n{}",
        Table::of(&columns, runs)
    )
}

fn hard_cases_section(cases: &[HardResult]) -> String {
    let columns: [Column<HardResult>; 9] = [
        ("case", |h| h.case.name().into()),
        ("fluid", |h| h.outcome.fluid.to_string()),
        ("frames", |h| h.outcome.frames.to_string()),
        ("health", |h| h.outcome.health()),
        ("max speed (m/s)", |h| format!("{:.3}", h.outcome.max_speed)),
        ("speed bound", |h| format!("{:.0}", h.speed_bound)),
        ("max n/n0", |h| {
            format!("{:.3}", h.outcome.max_density_ratio)
        }),
        ("escaped", |h| h.outcome.escaped.to_string()),
        ("wheel omega start, end (rad/s)", |h| {
            h.wheel_omega
                .map_or("-".into(), |(a, b)| format!("{a:.3}, {b:.3}"))
        }),
    ];
    format!(
        "## Hard cases at default settings\n\n{}",
        Table::of(&columns, cases)
    )
}

fn detections_section(detections: &[Detection]) -> String {
    let columns: [Column<Detection>; 8] = [
        ("courant_acoustic", |d| {
            d.setting.courant_acoustic.to_string()
        }),
        ("c (m/s)", |d| d.setting.sound_speed.to_string()),
        ("expected", |d| {
            if d.setting.unstable {
                "fires"
            } else {
                "silent"
            }
            .into()
        }),
        ("health check", |d| {
            d.outcome.trouble.as_ref().map_or("-".into(), |(frame, t)| {
                format!("{} at frame {frame}: {}", t.check, t.detail)
            })
        }),
        ("frames", |d| d.outcome.frames.to_string()),
        ("max speed (m/s)", |d| format!("{:.3}", d.outcome.max_speed)),
        ("max n/n0", |d| {
            format!("{:.3}", d.outcome.max_density_ratio)
        }),
        ("escaped", |d| d.outcome.escaped.to_string()),
    ];
    format!(
        "## Detection of unstable settings (small dam break)\n\n{}",
        Table::of(&columns, detections)
    )
}

fn problems_section(report: &StabilityReport) -> String {
    let problems = report.problems();
    let list = if problems.is_empty() {
        "None.\n".to_string()
    } else {
        problems.iter().map(|p| format!("- {p}\n")).collect()
    };
    format!("## Problems\n\n{list}")
}
