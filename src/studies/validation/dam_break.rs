//! Dam break against Koshizuka & Oka (1996), the experiment MPS was first validated on: a
//! water column L wide and 2L high collapses in a tank 4L long (`scenarios/dam-break.toml`).
//! Measured: the surge front Z = x/L along the floor against T = t sqrt(2g/L).

use super::{set, Cost, Overrides, Run};
use crate::gpu::Gpu;
use crate::particle::Kind;
use crate::sim::Snapshot;

/// Width L of the water column (m).
pub const COLUMN_WIDTH: f64 = 0.146;

/// The experiment's (T, Z): `../shared/data/koshizuka_oka_1996.csv`, as digitised in PySPH's
/// examples (`db_exp_data.py`).
pub const EXPERIMENT: [(f64, f64); 9] = [
    (0.000, 1.000),
    (0.381, 1.111),
    (0.769, 1.252),
    (1.153, 1.505),
    (1.537, 1.892),
    (1.935, 2.241),
    (2.323, 2.615),
    (2.719, 3.003),
    (3.096, 3.624),
];

/// The experiment's gate took time to lift: converged solvers are compared with it after
/// delaying the simulation by this much in T (the Lethe and OpenFOAM dam-break examples).
pub const GATE_DELAY: f64 = 0.175;

/// Frames are this far apart (s); the front is interpolated linearly between them.
pub const FRAME_INTERVAL: f64 = 0.005;

/// A particle touches the floor when its centre is below this many l0 above the floor.
pub const CONTACT_HEIGHT: f64 = 2.0;

#[derive(Debug, Clone)]
pub struct DamBreak {
    pub spacing: f64,
    /// (t, Z) at every frame.
    pub front: Vec<(f64, f64)>,
    /// (T, Z simulated, Z measured) at the experiment's T > 0.
    pub comparison: Vec<(f64, f64, f64)>,
    /// The same with Z simulated at T - GATE_DELAY.
    pub gate_corrected: Vec<(f64, f64, f64)>,
    /// sqrt(mean(((Z_sim - Z_exp) / Z_exp)^2)) over `comparison`.
    pub rms_relative_error: f64,
    /// The same with Z_sim taken at T - GATE_DELAY (the gate correction).
    pub gate_corrected_error: f64,
    pub cost: Cost,
}

/// Run the dam break with `columns` particles across the column's width (l0 = L / columns;
/// an even number keeps the tank's depth L/2 a whole number of spacings).
pub fn run(gpu: &Gpu, columns: u32, overrides: &Overrides) -> anyhow::Result<DamBreak> {
    let spacing = COLUMN_WIDTH / columns as f64;
    let mut all = case_overrides(columns);
    all.extend_from_slice(overrides);
    let mut run = Run::start(gpu, "dam-break", &all)?;
    let g = run.simulation().constants.gravity.length();
    let time_scale = (2.0 * g / COLUMN_WIDTH).sqrt();
    let end = EXPERIMENT[EXPERIMENT.len() - 1].0 / time_scale;
    let depth_layers = (run.initial.tank_size.z / spacing).round() as usize;
    // Half a row of particles across the depth: one splashing particle is not the front.
    let min_count = depth_layers.div_ceil(2).max(2);
    let front_at = |run: &Run| {
        let x = surge_front(&run.snapshot(gpu), spacing, min_count);
        (run.simulation().time, x / COLUMN_WIDTH)
    };
    let mut front = vec![front_at(&run)];
    while run.simulation().time < end {
        run.frame(gpu)?;
        front.push(front_at(&run));
    }
    let compare = |delay: f64| -> Vec<(f64, f64, f64)> {
        EXPERIMENT
            .iter()
            .filter(|&&(t, _)| t > 0.0)
            .map(|&(t, z)| (t, interpolate(&front, (t - delay) / time_scale), z))
            .collect()
    };
    let comparison = compare(0.0);
    let gate_corrected = compare(GATE_DELAY);
    Ok(DamBreak {
        spacing,
        rms_relative_error: rms_relative(&comparison),
        gate_corrected_error: rms_relative(&gate_corrected),
        front,
        comparison,
        gate_corrected,
        cost: run.cost(),
    })
}

/// sqrt(mean(((Z_sim - Z_exp) / Z_exp)^2)) over (T, Z_sim, Z_exp).
fn rms_relative(comparison: &[(f64, f64, f64)]) -> f64 {
    let mean_square = comparison
        .iter()
        .map(|&(_, sim, exp)| ((sim - exp) / exp).powi(2))
        .sum::<f64>()
        / comparison.len() as f64;
    mean_square.sqrt()
}

/// The overrides of `dam-break.toml` that this case runs with.
pub fn case_overrides(columns: u32) -> Vec<(String, String)> {
    vec![
        set("particles.spacing", COLUMN_WIDTH / columns as f64),
        set("time.frame_interval", FRAME_INTERVAL),
    ]
}

/// The leading edge (m from the back wall at x = 0) of the fluid touching the floor: the
/// largest x of a floor-contact particle with at least `min_count` contact particles in
/// [x - l0, x], plus half a spacing (a particle stands for a cube l0 wide, so the column's
/// initial front is at L exactly).
pub fn surge_front(snapshot: &Snapshot, spacing: f64, min_count: usize) -> f64 {
    let mut x: Vec<f64> = snapshot
        .position
        .iter()
        .zip(&snapshot.kind)
        .filter(|&(p, &k)| k == Kind::Fluid && (p[1] as f64) < CONTACT_HEIGHT * spacing)
        .map(|(p, _)| p[0] as f64)
        .collect();
    x.sort_by(|a, b| b.total_cmp(a));
    let leading = (0..x.len()).find(|&i| {
        let within = x[i..]
            .iter()
            .take_while(|&&xj| xj >= x[i] - spacing)
            .count();
        // x[i] itself and the particles just behind it; ties ahead of i count too.
        let ahead = x[..i].iter().rev().take_while(|&&xj| xj <= x[i]).count();
        within + ahead >= min_count
    });
    leading.map_or(0.0, |i| x[i] + 0.5 * spacing)
}

/// Linear interpolation in a series sorted by its first element, clamped at the ends.
fn interpolate(series: &[(f64, f64)], t: f64) -> f64 {
    let after = series.partition_point(|&(ti, _)| ti < t);
    if after == 0 {
        return series[0].1;
    }
    if after == series.len() {
        return series[after - 1].1;
    }
    let (t0, z0) = series[after - 1];
    let (t1, z1) = series[after];
    z0 + (z1 - z0) * (t - t0) / (t1 - t0)
}
