//! Fast versions of the validation cases (docs/ACCURACY.md) at coarse resolution. Each
//! tolerance is the figure measured on lavapipe plus a margin for other devices (f32 sums in
//! another order, then the flow's own sensitivity), and says what it guards against.

mod common;

use common::gpu;
use mps_wheel::studies::validation::{dam_break, hydrostatic, precision, wheel};

#[test]
fn dam_break_front_follows_the_experiment_at_ten_particles_across() {
    let gpu = gpu();
    let run = dam_break::run(&gpu, 10, &[]).unwrap();
    // Measured 0.031 under the default (the seed's scheme: 0.036; the simulated front
    // leads the experiment late in the run, as MPS does without the gate's opening time). A
    // front that does not move, runs away or is taken from splashes ends far above 0.10.
    assert!(
        run.rms_relative_error < 0.10,
        "RMS relative error {:.4}: {:?}",
        run.rms_relative_error,
        run.comparison
    );
    let (t, z, _) = run.comparison[run.comparison.len() - 1];
    assert!(
        z > 3.0 && z <= 4.05,
        "Z({t}) = {z}: the front must near the far wall at Z = 4"
    );
    // The gate correction takes each point GATE_DELAY earlier in T: a front that only
    // advances is behind the raw one at every point (to half a spacing, the front's step
    // as particles leave the floor). Its error, measured 0.072 at this resolution, is
    // mostly the early points' lag behind the gate's experiment (docs/ACCURACY.md).
    let slack = 0.5 * run.spacing / dam_break::COLUMN_WIDTH;
    for ((t, raw, _), (_, delayed, _)) in run.comparison.iter().zip(&run.gate_corrected) {
        assert!(
            *delayed <= raw + slack,
            "T = {t}: Z {delayed} delayed, {raw} raw"
        );
    }
    assert!(
        run.gate_corrected_error < 0.12,
        "gate-corrected RMS relative error {:.4}: {:?}",
        run.gate_corrected_error,
        run.gate_corrected
    );
}

#[test]
fn still_tank_carries_its_weight_at_four_centimetre_spacing() {
    let gpu = gpu();
    let h = hydrostatic::run(&gpu, 0.04, hydrostatic::Window::default(), &[]).unwrap();
    // Measured under the default: bottom pressure within 0.01 % of rho g h, slope 5.2 %
    // above rho g (the seed's scheme: -4.4 % and +0.2 %; at this spacing the surface layers,
    // short of neighbours, are a third of the depth). 5 % and 10 % catch a wrong pressure
    // scale (eq. 8), gradient (eq. 9) or wall.
    assert!(
        h.bottom_pressure_error.abs() < 0.05,
        "bottom pressure {:.1} Pa, {:+.4} of rho g h; bins {:?}",
        h.bottom_pressure,
        h.bottom_pressure_error,
        h.bins
    );
    let slope = h.slope / h.weight_gradient;
    assert!((slope - 1.0).abs() < 0.10, "dP/d(depth) = {slope:.4} rho g");
    // On the cubic lattice the tank keeps moving, less under the default: measured mean |u|
    // 0.028 m/s (the seed's scheme: 0.083, which fails the bound) and a surface 0.18 l0
    // rough. The bounds catch a tank that boils as the seed's does, or sloshes.
    assert!(h.mean_speed < 0.05, "mean |u| {:.4} m/s", h.mean_speed);
    assert!(
        h.surface_roughness < 0.5 * h.spacing,
        "surface roughness {:.4} m",
        h.surface_roughness
    );
}

/// `--set` overrides from (key, TOML value) pairs.
fn overrides(pairs: &[(&str, &str)]) -> Vec<(String, String)> {
    pairs
        .iter()
        .map(|&(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

#[test]
fn still_water_on_the_fcc_lattice_comes_to_rest_at_four_centimetre_spacing() {
    let gpu = gpu();
    // The walls as fields of the fcc lattice (the default boundary).
    let stabilized_fcc = overrides(&[
        ("physics.method", "\"stabilized\""),
        ("physics.packing", "\"fcc\""),
    ]);
    let window = hydrostatic::Window::default();
    let h = hydrostatic::run(&gpu, 0.04, window, &stabilized_fcc).unwrap();
    // Measured from 1 to 1.5 s: mean |u| 0.0017 m/s, max 0.0073 m/s (with wall particles
    // 0.0046 and 0.028). The same tank on the cubic lattice (packing = "cubic", the rest
    // alike) moves at 0.031 and 0.110 m/s: it fails both bounds, which say that the water
    // is nearly still.
    assert!(h.mean_speed < 0.01, "mean |u| {:.4} m/s", h.mean_speed);
    assert!(h.max_speed < 0.05, "max |u| {:.4} m/s", h.max_speed);
    // It still carries its weight (measured: slope 0.975 rho g at this spacing).
    let slope = h.slope / h.weight_gradient;
    assert!((slope - 1.0).abs() < 0.15, "dP/d(depth) = {slope:.4} rho g");
}

#[test]
fn the_compressible_gradient_gives_the_fcc_tank_its_weight_at_four_centimetre_spacing() {
    // The symmetric form's background term over water squeezed by its weight holds up part
    // of it (docs/ACCURACY.md, "The compressible gradient"): on fcc with the walls as fields
    // the bottom reads 4.0 % low at this spacing, slope 0.975 rho g (the test above). With
    // the compressible form (the walls standing in for squeezed water too), measured:
    // bottom +2.4 %, slope 1.052 rho g (1.009 at 20 mm, 1.000 at 14.3), mean |u| 0.0014
    // m/s. The 3 % bound fails the symmetric form.
    let gpu = gpu();
    let compressible = overrides(&[
        ("physics.method", "\"stabilized\""),
        ("physics.packing", "\"fcc\""),
        ("physics.gradient", "\"compressible\""),
    ]);
    let h = hydrostatic::run(&gpu, 0.04, hydrostatic::Window::default(), &compressible).unwrap();
    assert!(
        h.bottom_pressure_error.abs() < 0.03,
        "bottom {:+.4} of rho g h; bins {:?}",
        h.bottom_pressure_error,
        h.bins
    );
    let slope = h.slope / h.weight_gradient;
    assert!(
        (slope - 1.0).abs() < 0.075,
        "dP/d(depth) = {slope:.4} rho g"
    );
    assert!(h.mean_speed < 0.01, "mean |u| {:.4} m/s", h.mean_speed);
}

#[test]
fn gpu_f32_follows_the_f64_reference_for_fifty_steps() {
    let gpu = gpu();
    let checkpoints = precision::run(&gpu, 5, &[]).unwrap();
    assert_eq!(checkpoints.len(), 5);
    for d in &checkpoints {
        // Measured at 50 steps: positions 3.6e-6 l0 RMS, 2.1e-5 l0 at most; pressure 3.9e-5
        // of rho g h; wheel angle 9.3e-8 rad. f32 rounding explains 1e-6..1e-5; any difference
        // in a pass's algorithm moves particles by far more than 1e-4 l0 in 50 steps.
        assert!(d.position_rms < 2e-5, "{d:?}");
        assert!(d.position_max < 1e-4, "{d:?}");
        assert!(d.pressure_rms < 2e-4 * d.pressure_scale, "{d:?}");
        assert!(d.wheel_angle.abs() < 1e-6, "{d:?}");
    }
}

#[test]
fn falling_block_turns_the_wheel_alike_at_two_coarse_resolutions() {
    let gpu = gpu();
    // Under the main job's (`cross`'s) coupling, the water's pressure on the blades as well
    // as the collisions, in a tank as deep as the blades are wide (`wheel::study_scene`).
    let c = wheel::convergence(&gpu, &[0.04 / 3.0, 0.01], wheel::DURATION, &[]).unwrap();
    let [coarse, fine] = [&c.runs[0], &c.runs[1]].map(|r| r.omega.last().unwrap().1);
    // Measured: omega ends at -9.08 and -8.92 rad/s (clockwise from +z: the block falls on
    // the +x blade), RMS difference 0.022 of RMS omega (0.166 rad/s). The bounds catch a
    // wheel that turns the wrong way, misses the impulse or depends on resolution four
    // times more than now (the 20 mm run, 2 particles a blade, differs by 0.11).
    assert!(
        coarse < -5.0 && fine < -5.0,
        "final omega {coarse}, {fine} rad/s"
    );
    let relative = c.differences[0] / wheel::rms_omega(&c.runs[1]);
    assert!(relative < 0.1, "RMS difference {relative:.3} of RMS omega");
}
