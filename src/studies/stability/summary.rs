//! The report on disk: `limits.csv`, `trials.csv` and `summary.md`, whose tables are the
//! ones docs/STABILITY.md quotes.

use super::chart::Scale;
use super::limits::Limit;
use super::{write_table, StabilityReport};
use std::fmt::Write;
use std::path::Path;

fn limit_text(l: &Limit) -> (String, String) {
    let governed = l
        .at_limit()
        .is_some_and(|t| l.case.courant.limited(&t.outcome) == 0);
    let stable = match l.at_limit() {
        Some(_) if l.stable > 0.0 => format!("{:.3}{}", l.stable, if governed { "*" } else { "" }),
        _ => "none".into(),
    };
    let unstable = l
        .unstable
        .map_or(format!("none <= {}", l.case.courant.ceiling()), |u| {
            format!("{u:.3}")
        });
    (stable, unstable)
}

/// "min..max, step" with as many decimals as the step needs.
fn scale_text(s: &Scale) -> String {
    let decimals = (-s.step.log10().floor()).max(0.0) as usize;
    format!(
        "{:.*}..{:.*}, {:.*}",
        decimals, s.min, decimals, s.max, decimals, s.step
    )
}

pub fn write(report: &StabilityReport, out: &Path) -> anyhow::Result<()> {
    write_table(
        &out.join("limits.csv"),
        "scenario,spacing_m,fluid,sound_speed_m_s,courant,default,default_stable,largest_stable,\
         smallest_unstable,margin,acoustic_number_at_limit,flow_number_at_limit,failure_past_limit,trials_run,seconds",
        report.limits.iter().map(|l| {
            let at = l.at_limit().map(|t| &t.outcome);
            let past = l.past_limit().map_or("-".into(), |t| l.criteria.failure(&t.outcome).unwrap_or_default());
            format!(
                "{},{},{},{},{},{},{},{:.4},{},{:.3},{:.4},{:.4},{},{},{:.1}",
                l.case.scenario,
                l.spacing,
                l.fluid,
                l.case.sound_speed,
                l.case.courant.name(),
                l.case.courant.default_value(),
                l.default_trial().stable,
                l.stable,
                l.unstable.map_or("".into(), |u| format!("{u:.4}")),
                l.margin(),
                at.map_or(0.0, |o| o.acoustic_number),
                at.map_or(0.0, |o| o.flow_number),
                past,
                l.trials.iter().filter(|t| t.ran).count(),
                l.seconds()
            )
        }),
    )?;
    write_table(
        &out.join("trials.csv"),
        "scenario,spacing_m,sound_speed_m_s,courant,value,ran,stable,failure,frames,steps,escaped,\
         max_speed_m_s,max_density_ratio,acoustic_number,flow_number,acoustic_limited_frames,flow_limited_frames,seconds",
        report.limits.iter().flat_map(|l| {
            l.trials.iter().map(move |t| {
                let o = &t.outcome;
                format!(
                    "{},{},{},{},{:.4},{},{},{},{},{},{},{:.4},{:.4},{:.4},{:.4},{},{},{:.1}",
                    l.case.scenario,
                    l.spacing,
                    l.case.sound_speed,
                    l.case.courant.name(),
                    t.value,
                    t.ran,
                    t.stable,
                    l.criteria.failure(o).unwrap_or("-".into()),
                    o.frames,
                    o.steps,
                    o.escaped,
                    o.max_speed,
                    o.max_density_ratio,
                    o.acoustic_number,
                    o.flow_number,
                    o.acoustic_limited,
                    o.flow_limited,
                    o.seconds
                )
            })
        }),
    )?;

    let mut md = String::new();
    let plan = &report.plan;
    writeln!(
        md,
        "# Stability report ({} plan)\n\nDevice: {}. Wall time: {:.0} s. Limits: {} s simulated \
         per trial, bisection to {}.\n",
        plan.name, report.device, report.seconds, plan.bisection.duration, plan.bisection.tolerance
    )?;
    writeln!(md, "## Largest stable Courant numbers\n")?;
    writeln!(
        md,
        "Stable: no health failure, at most max(2, fluid/500) escaped particles and no fluid \
         speed past twice the largest of the run at default settings. The other \
         number stays at its default. \"at limit\": the largest dt c / l0 and dt |u|max / l0 the \
         run at the largest stable value actually stepped at, and the frames whose dt each \
         number set (the rest: both gave the same sub-steps). *: at that value this number set \
         no frame's dt, the other one did, so the search learned nothing past it.\n"
    )?;
    writeln!(
        md,
        "| scenario | l0 (m) | fluid | c (m/s) | number | default | largest stable | smallest unstable | margin | at limit: c dt/l0, u dt/l0; frames set by acoustic, flow | past the limit |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|")?;
    for l in &report.limits {
        let (stable, unstable) = limit_text(l);
        let default = l.default_trial();
        let default = format!(
            "{}{}",
            default.value,
            if default.stable { "" } else { " (unstable)" }
        );
        let at = l.at_limit().map_or("-".into(), |t| {
            let o = &t.outcome;
            format!(
                "{:.2}, {:.2}; {}, {} of {}",
                o.acoustic_number, o.flow_number, o.acoustic_limited, o.flow_limited, o.frames
            )
        });
        let past = l.past_limit().map_or("-".into(), |t| {
            l.criteria.failure(&t.outcome).unwrap_or_default()
        });
        writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {}{:.2} | {} | {} |",
            l.case.scenario,
            l.spacing,
            l.fluid,
            l.case.sound_speed,
            l.case.courant.name(),
            default,
            stable,
            unstable,
            if l.unstable.is_none() { ">= " } else { "" },
            l.margin(),
            at,
            past
        )?;
    }

    writeln!(md, "\n## Long runs at default settings\n")?;
    writeln!(
        md,
        "Chart panels, top to bottom: max fluid speed (m/s), mean n/n0, escaped particles, wheel \
         kinetic energy 0.5 I omega^2 (J); time (s) across. Scales are min..max, gridline step.\n"
    )?;
    writeln!(
        md,
        "| scenario | l0 (m) | frames | health | max speed (m/s) | mean n/n0 first, last | max n/n0 | escaped | peak wheel energy (J) | final omega (rad/s) | chart scales | time scale |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|")?;
    for r in &report.long_runs {
        let o = &r.outcome;
        let (first, last) = r.density_drift();
        let scales: Vec<String> = r.scales.iter().map(scale_text).collect();
        writeln!(
            md,
            "| {} | {} | {} of {} | {} | {:.3} | {:.4}, {:.4} | {:.3} | {} | {:.4e} | {:.3} | {} | {} |",
            r.scenario,
            r.spacing,
            o.frames,
            r.frames_asked,
            o.health(),
            o.max_speed,
            first,
            last,
            o.max_density_ratio,
            o.escaped,
            r.peak_wheel_energy(),
            r.samples.last().map_or(0.0, |s| s.wheel_omega),
            scales.join("; "),
            scale_text(&r.time_scale)
        )?;
    }

    writeln!(md, "\n## Hard cases at default settings\n")?;
    writeln!(
        md,
        "| case | fluid | frames | health | max speed (m/s) | speed bound | max n/n0 | escaped | wheel omega start, end (rad/s) |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|---|")?;
    for h in &report.hard_cases {
        let o = &h.outcome;
        let omega = h
            .wheel_omega
            .map_or("-".into(), |(a, b)| format!("{a:.3}, {b:.3}"));
        writeln!(
            md,
            "| {} | {} | {} | {} | {:.3} | {:.0} | {:.3} | {} | {} |",
            h.case.name(),
            o.fluid,
            o.frames,
            o.health(),
            o.max_speed,
            h.speed_bound,
            o.max_density_ratio,
            o.escaped,
            omega
        )?;
    }

    writeln!(
        md,
        "\n## Detection of unstable settings (small dam break)\n"
    )?;
    writeln!(md, "| courant_acoustic | c (m/s) | expected | health check | frames | max speed (m/s) | max n/n0 | escaped |")?;
    writeln!(md, "|---|---|---|---|---|---|---|---|")?;
    for d in &report.detections {
        let o = &d.outcome;
        let detail = o.trouble.as_ref().map_or("-".into(), |(frame, t)| {
            format!("{} at frame {frame}: {}", t.check, t.detail)
        });
        writeln!(
            md,
            "| {} | {} | {} | {} | {} | {:.3} | {:.3} | {} |",
            d.setting.courant_acoustic,
            d.setting.sound_speed,
            if d.setting.unstable {
                "fires"
            } else {
                "silent"
            },
            detail,
            o.frames,
            o.max_speed,
            o.max_density_ratio,
            o.escaped
        )?;
    }
    let problems = report.problems();
    writeln!(md, "\n## Problems\n")?;
    if problems.is_empty() {
        writeln!(md, "None.")?;
    }
    for p in problems {
        writeln!(md, "- {p}")?;
    }
    crate::output::write_atomic(&report.summary, md.as_bytes())?;
    Ok(())
}
