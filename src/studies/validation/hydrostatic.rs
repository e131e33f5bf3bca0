//! A tank of water at rest (`scenarios/hydrostatic.toml`): after settling, the time-averaged
//! pressure must be P = rho g (h - y) with a flat free surface and no motion left.

use super::damping::{damp, FACTOR_PER_FRAME};
use super::{set, Cost, Overrides, Run};
use crate::gpu::Gpu;
use crate::particle::Kind;
use crate::sim::Snapshot;

/// Simulated seconds left to settle, then averaged over.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    pub settle: f64,
    pub average: f64,
    /// Of the settling time, the first seconds with velocities damped between frames
    /// (`damping.rs`); zero (the default) runs the method alone throughout.
    pub damped: f64,
}

impl Default for Window {
    fn default() -> Self {
        Window {
            settle: 1.0,
            average: 0.5,
            damped: 0.0,
        }
    }
}

#[derive(Debug, Clone)]
pub struct Hydrostatic {
    pub spacing: f64,
    /// h = fluid volume / floor area (m): the depth the water's weight stands for.
    pub depth: f64,
    /// rho0 |g| (Pa/m).
    pub weight_gradient: f64,
    /// Least-squares P = slope (h - y) + offset over the depth bins (Pa/m, Pa).
    pub slope: f64,
    pub offset: f64,
    /// RMS of the bins' mean pressure about the fit (Pa).
    pub fit_residual: f64,
    /// RMS over the depth bins (weighted by samples) of P - rho g (h - y), relative to
    /// rho g h: the whole profile against the exact one.
    pub profile_error: f64,
    /// (y, time-averaged P, samples) per layer of height l0.
    pub bins: Vec<(f64, f64, usize)>,
    /// The fit at the floor (y = 0), and its error relative to rho g h.
    pub bottom_pressure: f64,
    pub bottom_pressure_error: f64,
    /// Standard deviation over the l0 x l0 columns of the top particle's height (m),
    /// averaged over the window.
    pub surface_roughness: f64,
    /// Mean and largest |u| of the fluid, averaged over the window (m/s).
    pub mean_speed: f64,
    pub max_speed: f64,
    /// (t, mean |u|) at every frame from the start: whether the tank keeps moving.
    pub speed_history: Vec<(f64, f64)>,
    /// (t, mean height of the fluid particles (m)) from the initial state on, and (t, mean
    /// n/n0) at every frame: whether the water keeps its volume.
    pub height_history: Vec<(f64, f64)>,
    pub density_history: Vec<(f64, f64)>,
    pub cost: Cost,
}

/// The overrides of `hydrostatic.toml` that this case runs with.
pub fn case_overrides(spacing: f64) -> Vec<(String, String)> {
    vec![set("particles.spacing", spacing)]
}

/// Run the still tank at spacing l0 (m), unless `overrides` set another.
pub fn run(
    gpu: &Gpu,
    spacing: f64,
    window: Window,
    overrides: &Overrides,
) -> anyhow::Result<Hydrostatic> {
    let mut all = case_overrides(spacing);
    all.extend_from_slice(overrides);
    let mut run = Run::start(gpu, "hydrostatic", &all)?;
    // An override of the spacing wins over `spacing`: measure with the one that ran.
    let spacing = run.initial.spacing;
    let constants = run.simulation().constants.clone();
    let tank = run.initial.tank_size;
    let fluid = run.initial.count(Kind::Fluid);
    let depth = fluid as f64 * spacing.powi(3) / (tank.x * tank.z);
    let columns = [tank.x, tank.z].map(|s| (s / spacing).round() as usize);

    let mut speed_history = Vec::new();
    let mut height_history = vec![(0.0, mean_height(&run.snapshot(gpu)))];
    let mut density_history = Vec::new();
    let mut layers: Vec<(f64, f64, usize)> = Vec::new();
    let (mut roughness, mut mean_speed, mut max_speed, mut samples) = (0.0, 0.0, 0.0, 0);
    let end = window.settle + window.average;
    let half_frame = 0.5 * run.scenario.time.frame_interval;
    while run.simulation().time < end - half_frame {
        run.frame(gpu)?;
        if run.simulation().time < window.damped - half_frame {
            damp(gpu, run.simulation(), FACTOR_PER_FRAME);
        }
        let snapshot = run.snapshot(gpu);
        let (mean, max) = speeds(&snapshot);
        let time = run.simulation().time;
        speed_history.push((time, mean));
        height_history.push((time, mean_height(&snapshot)));
        density_history.push((time, mean_density_ratio(&snapshot, constants.n0_density)));
        if run.simulation().time < window.settle - half_frame {
            continue;
        }
        accumulate_layers(&snapshot, spacing, &mut layers);
        roughness += surface_roughness(&snapshot, spacing, columns);
        mean_speed += mean;
        max_speed += max;
        samples += 1;
    }
    let samples = samples.max(1) as f64;
    let bins: Vec<(f64, f64, usize)> = layers
        .into_iter()
        .filter(|&(_, _, n)| n > 0)
        .map(|(y, p, n)| (y / n as f64, p / n as f64, n))
        .collect();
    let (slope, intercept) = weighted_line(&bins);
    // P = -slope y + intercept, i.e. slope (h - y) + (intercept - slope h).
    let offset = intercept - slope * depth;
    let fit_residual = weighted_rms(&bins, |y| intercept - slope * y);
    let weight_gradient = constants.density * constants.gravity.length();
    let bottom_exact = weight_gradient * depth;
    let profile_error = weighted_rms(&bins, |y| weight_gradient * (depth - y)) / bottom_exact;
    Ok(Hydrostatic {
        spacing,
        depth,
        weight_gradient,
        slope,
        offset,
        fit_residual,
        profile_error,
        bins,
        bottom_pressure: intercept,
        bottom_pressure_error: (intercept - bottom_exact) / bottom_exact,
        surface_roughness: roughness / samples,
        mean_speed: mean_speed / samples,
        max_speed: max_speed / samples,
        speed_history,
        height_history,
        density_history,
        cost: run.cost(),
    })
}

/// Mean and largest |u| over the fluid.
fn speeds(snapshot: &Snapshot) -> (f64, f64) {
    let (mut sum, mut max, mut count) = (0.0, 0.0f64, 0);
    for (u, _) in fluid(snapshot, &snapshot.velocity) {
        let speed = (u[0] as f64).hypot(u[1] as f64).hypot(u[2] as f64);
        sum += speed;
        max = max.max(speed);
        count += 1;
    }
    (sum / count.max(1) as f64, max)
}

/// The fluid particles' mean height (m).
fn mean_height(snapshot: &Snapshot) -> f64 {
    let (sum, count) = fluid(snapshot, &snapshot.position)
        .fold((0.0, 0), |(sum, n), (p, _)| (sum + p[1] as f64, n + 1));
    sum / count.max(1) as f64
}

/// The fluid particles' mean n/n0.
fn mean_density_ratio(snapshot: &Snapshot, n0: f64) -> f64 {
    let (sum, count) = fluid(snapshot, &snapshot.position).fold((0.0, 0), |(sum, n), (_, i)| {
        (sum + snapshot.number_density[i] as f64 / n0, n + 1)
    });
    sum / count.max(1) as f64
}

/// Add every fluid particle's (y, P, 1) to the layer of height l0 it lies in.
fn accumulate_layers(snapshot: &Snapshot, spacing: f64, layers: &mut Vec<(f64, f64, usize)>) {
    for (p, i) in fluid(snapshot, &snapshot.position) {
        let y = p[1] as f64;
        let layer = (y / spacing).floor().max(0.0) as usize;
        if layer >= layers.len() {
            layers.resize(layer + 1, (0.0, 0.0, 0));
        }
        let bin = &mut layers[layer];
        bin.0 += y;
        bin.1 += snapshot.pressure[i] as f64;
        bin.2 += 1;
    }
}

/// Standard deviation over the columns (l0 x l0 in x and z) of the highest fluid particle.
fn surface_roughness(snapshot: &Snapshot, spacing: f64, columns: [usize; 2]) -> f64 {
    let mut top = vec![f64::NEG_INFINITY; columns[0] * columns[1]];
    for (p, _) in fluid(snapshot, &snapshot.position) {
        let cell = |v: f32, n: usize| ((v as f64 / spacing).floor().max(0.0) as usize).min(n - 1);
        let c = cell(p[0], columns[0]) + columns[0] * cell(p[2], columns[1]);
        top[c] = top[c].max(p[1] as f64);
    }
    let heights: Vec<f64> = top.into_iter().filter(|h| h.is_finite()).collect();
    let n = heights.len().max(1) as f64;
    let mean = heights.iter().sum::<f64>() / n;
    (heights.iter().map(|h| (h - mean).powi(2)).sum::<f64>() / n).sqrt()
}

/// The fluid particles' entries of a per-particle array, with their indices.
fn fluid<'a>(
    snapshot: &'a Snapshot,
    values: &'a [[f32; 3]],
) -> impl Iterator<Item = ([f32; 3], usize)> + 'a {
    values
        .iter()
        .enumerate()
        .filter(|&(i, _)| snapshot.kind[i] == Kind::Fluid)
        .map(|(i, v)| (*v, i))
}

/// Least squares P = intercept - slope y through the bins (y, P, weight).
fn weighted_line(bins: &[(f64, f64, usize)]) -> (f64, f64) {
    let w: f64 = bins.iter().map(|b| b.2 as f64).sum();
    let mean = |f: &dyn Fn(&(f64, f64, usize)) -> f64| {
        bins.iter().map(|b| b.2 as f64 * f(b)).sum::<f64>() / w
    };
    let (y, p) = (mean(&|b| b.0), mean(&|b| b.1));
    let cov = mean(&|b| (b.0 - y) * (b.1 - p));
    let var = mean(&|b| (b.0 - y).powi(2));
    let slope = -cov / var;
    (slope, p + slope * y)
}

/// sqrt(sum n (P - model(y))^2 / sum n) over the bins (y, P, n).
fn weighted_rms(bins: &[(f64, f64, usize)], model: impl Fn(f64) -> f64) -> f64 {
    let total: usize = bins.iter().map(|b| b.2).sum();
    let square: f64 = bins
        .iter()
        .map(|&(y, p, n)| n as f64 * (p - model(y)).powi(2))
        .sum();
    (square / total.max(1) as f64).sqrt()
}
