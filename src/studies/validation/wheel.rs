//! Self-convergence of the cross wheel: omega(t) of the same scene at successively finer
//! spacing. The scene is `scenarios/cross-drop.toml` scaled so that every length is a
//! multiple of 0.04 m, and so a whole number of spacings at
//! l0 = 0.02, 0.04/3, 0.01, 0.008, 0.04/6, 0.005: tank 0.48 x 0.40 x 0.08, axle at
//! (0.24, 0.16), blades 0.12 long (their solid, `wheel.tip = "face"`), 0.08 wide (the tank's
//! depth) and 0.04 thick, a block 0.12 x 0.08 x 0.08 that falls 0.16 onto the blade on the
//! +x side; under the pressure coupling, since the seed's impulses alone do not converge
//! (`study_scene`). `with_gaps` gives stop 23's scene, 0.12 deep, whose gaps beside the
//! blade do not converge (docs/ACCURACY.md, "Wheel: self-convergence").

use super::{set, Cost, Overrides, Run};
use crate::gpu::Gpu;

/// Frames (omega samples) are this far apart (s).
pub const FRAME_INTERVAL: f64 = 0.01;

/// Simulated time of one run (s): the fall (0.18 s) and the wheel's spin-up after impact.
pub const DURATION: f64 = 0.6;

/// The spacings of the self-convergence series (m), coarsest first: issue 11's four
/// resolutions and two finer ones (the coarsest's blades are only 2 particles thick, the
/// finest's 8), each a whole number of spacings in every length of `study_scene`.
pub const SERIES: [f64; 6] = [0.02, 0.04 / 3.0, 0.01, 0.008, 0.04 / 6.0, 0.005];

/// The blades' thickness (m): like every other length of the scene, the same at every
/// spacing of the series (2 to 8 particles), so that the wheel's shape, mass and
/// moment of inertia do not change with resolution (a blade of one particle, the scenario's
/// default, is l0 thick and weighs in proportion to l0).
pub const BLADE_THICKNESS: f64 = 0.04;

/// The overrides that turn `cross-drop.toml` into the scaled scene at spacing l0, 0.12 m
/// deep, with its own coupling, the seed's impulses (`precision.rs` uses it so).
pub fn scaled_cross(spacing: f64) -> Vec<(String, String)> {
    vec![
        set("particles.spacing", spacing),
        set("tank.size", "[0.48, 0.40, 0.12]"),
        set("water.0.min", "[0.28, 0.32, 0.0]"),
        set("water.0.max", "[0.40, 0.40, 0.12]"),
        set("wheel.centre", "[0.24, 0.16, 0.06]"),
        set("wheel.radius", 0.12),
        set("wheel.blade_width", (0.08 / spacing).round()),
        set("wheel.blade_thickness", (BLADE_THICKNESS / spacing).round()),
        set("time.frame_interval", FRAME_INTERVAL),
    ]
}

/// The series' scene: `scaled_cross` under the main job's (`cross`'s) coupling, the water's
/// pressure on the blades as well as the collisions (`wheel.coupling = "impulse"` in the
/// overrides gives the seed's, which does not converge), and, as in `cross`, no gaps
/// between the blades and the tank's front and back walls: the tank and the falling block
/// as deep as the blade is wide (0.08 m), the blades' solid ending at the radius.
pub fn study_scene(spacing: f64) -> Vec<(String, String)> {
    let mut overrides = scaled_cross(spacing);
    overrides.extend([
        set("wheel.coupling", "\"impulse+pressure\""),
        set("tank.size", "[0.48, 0.40, 0.08]"),
        set("water.0.max", "[0.40, 0.40, 0.08]"),
        set("wheel.centre", "[0.24, 0.16, 0.04]"),
        set("wheel.tip", "\"face\""),
    ]);
    overrides
}

/// Overrides that put back into `study_scene` the gaps of stops 23 to 25's scene: tank and
/// block 0.12 m deep, the blade 0.08 wide in the middle, its particles' centres at the
/// radius. A third of the block falls past the blade's edges through gaps 0.02 m wide,
/// 1 to 4 particles at 20 to 5 mm, and that flow is what does not converge
/// (docs/ACCURACY.md, "Wheel: self-convergence").
pub fn with_gaps() -> Vec<(String, String)> {
    vec![
        set("tank.size", "[0.48, 0.40, 0.12]"),
        set("water.0.max", "[0.40, 0.40, 0.12]"),
        set("wheel.centre", "[0.24, 0.16, 0.06]"),
        set("wheel.tip", "\"site\""),
    ]
}

#[derive(Debug, Clone)]
pub struct WheelRun {
    pub spacing: f64,
    /// (t, omega in rad/s) at every frame, t = 0 included.
    pub omega: Vec<(f64, f64)>,
    pub cost: Cost,
}

/// The series' scene (`study_scene`) at spacing l0 for `duration` seconds.
pub fn run(
    gpu: &Gpu,
    spacing: f64,
    duration: f64,
    overrides: &Overrides,
) -> anyhow::Result<WheelRun> {
    let mut all = study_scene(spacing);
    all.extend_from_slice(overrides);
    let mut run = Run::start(gpu, "cross-drop", &all)?;
    let mut omega = vec![(0.0, run.stats.wheel_omega as f64)];
    while run.simulation().time < duration - 0.5 * FRAME_INTERVAL {
        let stats = run.frame(gpu)?;
        omega.push((run.simulation().time, stats.wheel_omega as f64));
    }
    Ok(WheelRun {
        spacing,
        omega,
        cost: run.cost(),
    })
}

/// RMS over the common frames of omega_a - omega_b (rad/s).
pub fn rms_difference(a: &WheelRun, b: &WheelRun) -> f64 {
    let n = a.omega.len().min(b.omega.len());
    let square: f64 = (0..n).map(|k| (a.omega[k].1 - b.omega[k].1).powi(2)).sum();
    (square / n.max(1) as f64).sqrt()
}

/// RMS of omega over a run's frames (rad/s): the scale that differences are compared with.
pub fn rms_omega(run: &WheelRun) -> f64 {
    let square: f64 = run.omega.iter().map(|w| w.1 * w.1).sum();
    (square / run.omega.len().max(1) as f64).sqrt()
}

#[derive(Debug, Clone)]
pub struct Convergence {
    /// Coarsest first.
    pub runs: Vec<WheelRun>,
    /// `rms_difference` of each run and the next finer one.
    pub differences: Vec<f64>,
    /// Observed order p of each three successive runs: e = C h^p fitted to two differences.
    pub observed_order: Vec<f64>,
}

/// Runs at each spacing (coarsest first) and the differences between neighbours.
pub fn convergence(
    gpu: &Gpu,
    spacings: &[f64],
    duration: f64,
    overrides: &Overrides,
) -> anyhow::Result<Convergence> {
    let runs = spacings
        .iter()
        .map(|&h| run(gpu, h, duration, overrides))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let differences: Vec<f64> = runs
        .windows(2)
        .map(|pair| rms_difference(&pair[0], &pair[1]))
        .collect();
    let observed_order = (0..differences.len().saturating_sub(1))
        .map(|k| {
            order(
                spacings[k..k + 3].try_into().unwrap(),
                differences[k] / differences[k + 1],
            )
        })
        .collect();
    Ok(Convergence {
        runs,
        differences,
        observed_order,
    })
}

/// p with (h1^p - h2^p) / (h2^p - h3^p) = ratio (the differences of omega = omega* + C h^p),
/// found by bisection on [-4, 8]; NaN where no such p lies there (no convergence seen).
fn order(h: [f64; 3], ratio: f64) -> f64 {
    let f = |p: f64| {
        if p.abs() < 1e-9 {
            (h[0] / h[1]).ln() / (h[1] / h[2]).ln() - ratio
        } else {
            (h[0].powf(p) - h[1].powf(p)) / (h[1].powf(p) - h[2].powf(p)) - ratio
        }
    };
    let (mut low, mut high) = (-4.0, 8.0);
    if f(low).signum() == f(high).signum() {
        return f64::NAN;
    }
    for _ in 0..100 {
        let mid = 0.5 * (low + high);
        if f(mid).signum() == f(low).signum() {
            low = mid;
        } else {
            high = mid;
        }
    }
    0.5 * (low + high)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{load, wheel_blocks};

    /// At every spacing of the series the blades span the tank's depth and the falling
    /// block lies over the blade, its solid ending at 0.12 m from the axle; with the gaps,
    /// the blade stands 0.02 m clear of the front and back walls.
    #[test]
    fn the_study_scene_has_blades_as_deep_as_the_tank() {
        for &l0 in &SERIES {
            let (scenario, _) = load("cross-drop", &study_scene(l0)).unwrap();
            let wheel = scenario.wheel.as_ref().unwrap();
            let depth = scenario.tank.size[2];
            assert!(
                (wheel.blade_width as f64 * l0 - depth).abs() < 1e-9,
                "l0 {l0}"
            );
            let block = &scenario.water[0];
            assert!(
                (block.max[2] - block.min[2] - depth).abs() < 1e-9,
                "l0 {l0}"
            );
            let reach = wheel_blocks(wheel, l0)
                .iter()
                .map(|b| b.centre.x + b.half_edges[0].x.abs())
                .fold(0.0, f64::max);
            assert!(
                (reach - 0.12).abs() < 1e-9,
                "l0 {l0}: the blade reaches {reach}"
            );
            let mut gaps = study_scene(l0);
            gaps.extend(with_gaps());
            let (scenario, _) = load("cross-drop", &gaps).unwrap();
            let wheel = scenario.wheel.as_ref().unwrap();
            let gap = 0.5 * (scenario.tank.size[2] - wheel.blade_width as f64 * l0);
            assert!((gap - 0.02).abs() < 1e-9, "l0 {l0}: gap {gap}");
            assert!(
                (wheel.centre[2] - 0.5 * scenario.tank.size[2]).abs() < 1e-9,
                "l0 {l0}"
            );
        }
    }
}
