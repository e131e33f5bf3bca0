//! Prints every measurement of the validation cases at the shipped resolutions, for
//! docs/ACCURACY.md and docs/WHEEL.md: `cargo run --release --example validate --
//! [dam-break] [dam-break-series] [hydrostatic] [hydrostatic-long] [wheel] [wheel-with-gaps]
//! [precision] [torque]
//! [--set KEY=VALUE]...` (every case but the series without names; the overrides apply to
//! every case, e.g. `--set tank.boundary=particles` or `--set physics.gradient=symmetric`;
//! `torque` runs both boundaries itself, so give it no `tank.boundary`).

use mps_wheel::gpu::Gpu;
use mps_wheel::scenario::{Boundary, Coupling};
use mps_wheel::studies::validation::static_torque::{static_torque, Blade};
use mps_wheel::studies::validation::{dam_break, hydrostatic, precision, wheel, Overrides};

fn main() -> anyhow::Result<()> {
    mps_wheel::gpu::spread_software_threads();
    let gpu = Gpu::new()?;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut cases = Vec::new();
    let mut overrides = Vec::new();
    let mut words = args.iter();
    while let Some(word) = words.next() {
        if word == "--set" {
            let set = words.next().map_or("", String::as_str);
            let (key, value) = set
                .split_once('=')
                .ok_or_else(|| anyhow::anyhow!("--set takes KEY=VALUE, got `{set}`"))?;
            overrides.push((key.to_string(), value.to_string()));
        } else {
            cases.push(word.clone());
        }
    }
    if cases.is_empty() {
        cases = ["dam-break", "hydrostatic", "wheel", "precision", "torque"]
            .map(String::from)
            .to_vec();
    }
    for case in &cases {
        match case.as_str() {
            "dam-break" => print_dam_break(&gpu, 20, &overrides, true)?,
            "dam-break-series" => {
                // The resolutions issue 11 asks the error to fall over.
                for columns in [10, 14, 20, 28] {
                    print_dam_break(&gpu, columns, &overrides, false)?;
                }
            }
            "hydrostatic" => {
                for damped in [0.0, 0.5] {
                    let window = hydrostatic::Window {
                        damped,
                        ..Default::default()
                    };
                    print_hydrostatic(&gpu, window, &overrides)?;
                }
            }
            // Whether the still tank's motion keeps decaying: averaged over 3 to 3.5 s.
            "hydrostatic-long" => {
                let window = hydrostatic::Window {
                    settle: 3.0,
                    ..Default::default()
                };
                print_hydrostatic(&gpu, window, &overrides)?;
            }
            "wheel" => print_wheel(&gpu, &overrides)?,
            // Stops 23 to 25's scene, with the gaps beside the blade that do not converge.
            "wheel-with-gaps" => {
                let mut gaps = wheel::with_gaps();
                gaps.extend_from_slice(&overrides);
                print_wheel(&gpu, &gaps)?;
            }
            "torque" => print_static_torques(&gpu, &overrides)?,
            "precision" => {
                for d in precision::run(&gpu, 30, &overrides)? {
                    println!(
                        "step {:3}: positions {:.2e} l0 RMS, {:.2e} l0 max; pressure {:.2e} Pa RMS \
                         ({:.1e} of rho g h); wheel angle {:+.2e} rad, omega {:+.2e} rad/s",
                        d.step, d.position_rms, d.position_max, d.pressure_rms,
                        d.pressure_rms / d.pressure_scale, d.wheel_angle, d.wheel_omega
                    );
                }
            }
            other => {
                anyhow::bail!(
                    "unknown case {other}: dam-break, dam-break-series, hydrostatic, \
                     hydrostatic-long, wheel, wheel-with-gaps, torque or precision"
                )
            }
        }
    }
    Ok(())
}

/// The wheel's self-convergence over `wheel::SERIES`: omega(t) of each run, their
/// differences and the observed orders.
fn print_wheel(gpu: &Gpu, overrides: &Overrides) -> anyhow::Result<()> {
    let c = wheel::convergence(gpu, &wheel::SERIES, wheel::DURATION, overrides)?;
    for r in &c.runs {
        println!(
            "wheel, l0 = {:.5} m: RMS omega {:.3} rad/s; omega (t s: rad/s) {}",
            r.spacing,
            wheel::rms_omega(r),
            sampled(&r.omega, 5, 2)
        );
        println!("  {:?}", r.cost);
    }
    println!(
        "  RMS differences of successive resolutions {:?} rad/s",
        c.differences
    );
    println!("  observed order {:?}", c.observed_order);
    Ok(())
}

/// The still tank's measurements, its pressure profile and its mean |u| every 0.1 s.
fn print_hydrostatic(
    gpu: &Gpu,
    window: hydrostatic::Window,
    overrides: &Overrides,
) -> anyhow::Result<()> {
    let h = hydrostatic::run(gpu, 0.02, window, overrides)?;
    println!(
        "hydrostatic, l0 = {} m, damped for the first {} s, averaged from {} s: h = {:.4} m, \
         slope {:.4} rho g, offset {:.1} Pa, fit residual {:.1} Pa, bottom {:.1} Pa \
         ({:+.4} of rho g h), profile error {:.4}, surface roughness {:.3} l0, \
         mean |u| {:.4} m/s, max |u| {:.4} m/s",
        h.spacing,
        window.damped,
        window.settle,
        h.depth,
        h.slope / h.weight_gradient,
        h.offset,
        h.fit_residual,
        h.bottom_pressure,
        h.bottom_pressure_error,
        h.profile_error,
        h.surface_roughness / h.spacing,
        h.mean_speed,
        h.max_speed
    );
    for (y, p, _) in &h.bins {
        println!(
            "  y = {y:.4} m: P = {p:.1} Pa (rho g (h - y) = {:.1})",
            h.weight_gradient * (h.depth - y)
        );
    }
    println!("  mean |u| (t s: m/s) {}", sampled(&h.speed_history, 6, 4));
    let (first, last) = (
        h.height_history[0],
        h.height_history[h.height_history.len() - 1],
    );
    // Frame 10: the water has fallen into its first equilibrium.
    let (settled, end) = (
        h.density_history[9],
        h.density_history[h.density_history.len() - 1],
    );
    println!(
        "  volume: mean height of the fluid {:.2} mm at the start, {:.2} mm at {:.2} s ({:+.2} %); \
         mean n/n0 {:.4} at {:.2} s, {:.4} at {:.2} s",
        1e3 * first.1,
        1e3 * last.1,
        last.0,
        100.0 * (last.1 / first.1 - 1.0),
        settled.1,
        settled.0,
        end.1,
        end.0
    );
    println!(
        "  mean height (t s: mm) {}",
        sampled(&scaled(&h.height_history, 1e3), 30, 2)
    );
    println!("  mean n/n0 (t s) {}", sampled(&h.density_history, 30, 4));
    Ok(())
}

/// A series with its values times `factor`.
fn scaled(series: &[(f64, f64)], factor: f64) -> Vec<(f64, f64)> {
    series.iter().map(|&(t, v)| (t, v * factor)).collect()
}

/// Every `every`-th (t, value) of a series as "t:value", values to `digits` decimals.
fn sampled(series: &[(f64, f64)], every: usize, digits: usize) -> String {
    let points: Vec<String> = series
        .iter()
        .step_by(every)
        .map(|(t, v)| format!("{t:.2}:{v:.digits$}"))
        .collect();
    points.join(" ")
}

/// The dam break at `columns` particles across (20: the shipped scenarios/dam-break.toml,
/// l0 = 7.3 mm): the front's error raw and with the gate correction, the front at each of
/// the experiment's times both ways, and, `in_full`, the run's cost.
fn print_dam_break(
    gpu: &Gpu,
    columns: u32,
    overrides: &Overrides,
    in_full: bool,
) -> anyhow::Result<()> {
    let d = dam_break::run(gpu, columns, overrides)?;
    println!(
        "dam break, {columns} across, l0 = {:.5} m: RMS relative error {:.4} raw, {:.4} with the \
         gate correction (T - {}); {:.1} s",
        d.spacing,
        d.rms_relative_error,
        d.gate_corrected_error,
        dam_break::GATE_DELAY,
        d.cost.wall_seconds
    );
    for ((t, sim, exp), (_, delayed, _)) in d.comparison.iter().zip(&d.gate_corrected) {
        println!(
            "  T = {t:.3}: Z = {sim:.3}, at T - {} {delayed:.3} (experiment {exp:.3}; {:+.1} %, \
             {:+.1} %)",
            dam_break::GATE_DELAY,
            100.0 * (sim - exp) / exp,
            100.0 * (delayed - exp) / exp
        );
    }
    if in_full {
        println!("  {:?}", d.cost);
    }
    Ok(())
}

/// The static torque over rho g V x arm (the pressure coupling) at three spacings, thick
/// and thin blades, walls as fields and as particles: docs/WHEEL.md's table (fields only
/// with a `physics.wall_weight`, which wall particles do not take).
fn print_static_torques(gpu: &Gpu, overrides: &Overrides) -> anyhow::Result<()> {
    println!("| spacing l0 | blade | walls | expected (N m) | measured (N m) | ratio |");
    println!("|---|---|---|---|---|---|");
    let fields_only = overrides
        .iter()
        .any(|(key, _)| key == "physics.wall_weight");
    let boundaries = if fields_only {
        &[Boundary::Fields][..]
    } else {
        &[Boundary::Fields, Boundary::Particles][..]
    };
    for thickness in [3, 1] {
        for spacing in [0.01, 0.008, 0.005] {
            for &boundary in boundaries {
                let blade = Blade {
                    spacing,
                    thickness,
                    coupling: Coupling::ImpulsePressure,
                    boundary,
                };
                let t = static_torque(gpu, blade, overrides)?;
                println!(
                    "| {spacing:.3} m | {thickness} thick | {boundary:?} | {:.4} | {:.4} | {:.3} |",
                    t.expected,
                    t.measured,
                    t.ratio()
                );
            }
        }
    }
    Ok(())
}
