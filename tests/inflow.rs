//! The inflow emits layers on its outlet's lattice at the rate its velocity sets, without
//! overlap (a free jet has no pressure); the drain returns water to the pool, and every
//! particle is accounted for; a run with both resumes bit-identically.

mod common;

use common::{gpu, scenario};
use mps_wheel::gpu::Gpu;
use mps_wheel::particle::Kind;
use mps_wheel::run::{run, RunOptions};
use mps_wheel::scenario::InitialState;
use mps_wheel::scenario::Scenario;
use mps_wheel::sim::{EachFrame, Frame, NoSink, Snapshot, Stepper};

const FEED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/scenarios/tiny-feed.toml"
);

/// A nozzle 4 x 5 particles across, 1 m/s down, high in an empty tank, and a drain.
fn jet(l0: f64) -> mps_wheel::scenario::Scenario {
    scenario(&format!(
        "[particles]\nspacing = {l0}\n[tank]\nsize = [0.3, 0.4, 0.05]\n\
         [inflow]\ncentre = [0.15, 0.35, 0.025]\nvelocity = [0.0, -1.0, 0.0]\n\
         size = [{}, {}]\npool = 2000\n\
         [drain]\nmin = [0.0, 0.0, 0.0]\nmax = [0.3, 0.05, 0.05]\n\
         [time]\nframe_interval = 0.02\n",
        4.0 * l0,
        5.0 * l0
    ))
}

/// Three frames of `s`, and how many layers were due by the last step's start (a layer
/// leaves at the first step that starts at or after its time).
fn three_frames(gpu: &Gpu, s: &Scenario, initial: &InitialState) -> (Stepper, u32) {
    let period = initial.inflow.unwrap().period;
    let mut stepper = Stepper::new(gpu, s, initial).unwrap();
    let mut dt = 0.0;
    for _ in 0..3 {
        dt = stepper.advance(gpu, &mut NoSink).unwrap().plan.dt;
    }
    let last_start = stepper.sim.time - dt;
    let due = (0u32..)
        .take_while(|&k| k as f64 * period <= last_start)
        .count() as u32;
    (stepper, due)
}

/// Fluid particles under pressure.
fn pressed(snapshot: &Snapshot) -> usize {
    (0..snapshot.kind.len())
        .filter(|&i| snapshot.kind[i] == Kind::Fluid && snapshot.pressure[i] > 0.0)
        .count()
}

#[test]
fn the_inflow_emits_at_its_rate_without_overlap() {
    let gpu = gpu();
    let s = jet(0.01);
    let initial = InitialState::build(&s);
    let body = initial.inflow.unwrap();
    assert_eq!(body.layer, 20);
    // A layer is due every l0 / v = 0.01 s from t = 0: 0.06 s in, the 6 or 7 due by the
    // last step's start.
    let (stepper, due) = three_frames(&gpu, &s, &initial);
    let (sim, stats) = (&stepper.sim, *stepper.stats());
    assert!((6..=7).contains(&due));
    assert_eq!(stats.emitted, due * body.layer, "emitted particles");
    assert_eq!(
        stats.fluid, stats.emitted,
        "every emitted particle is fluid"
    );
    // The jet has fallen 6 cm in 0.06 s: still free, so no particle may be pressed.
    let snapshot = sim.snapshot(&gpu);
    let jet: Vec<[f32; 3]> = (0..snapshot.kind.len())
        .filter(|&i| snapshot.kind[i] == Kind::Fluid)
        .map(|i| snapshot.position[i])
        .collect();
    assert_eq!(jet.len() as u32, stats.emitted);
    let mut closest = f64::MAX;
    for (a, p) in jet.iter().enumerate() {
        for q in &jet[a + 1..] {
            let d2: f32 = (0..3).map(|k| (p[k] - q[k]).powi(2)).sum();
            closest = closest.min((d2 as f64).sqrt());
        }
    }
    assert!(closest > 0.99 * 0.01, "emitted particles {closest} m apart");
    assert_eq!(
        pressed(&snapshot),
        0,
        "particles of a free jet under pressure"
    );
}

/// The fcc jet: the outlet's grid of half a cube's side (0.79 l0), each layer a
/// checkerboard of it (`InflowBody::checkerboard`), the next the other squares.
#[test]
fn the_fcc_inflow_emits_the_fcc_lattice_at_its_rate_without_overlap() {
    let gpu = gpu();
    let mut s = jet(0.01);
    s.physics.packing = mps_wheel::scenario::Packing::Fcc;
    // Whole fcc layers make the 5 cm deep tank 4.76 l0 inside, which brings its far wall's
    // sites within the collision distance of the nozzle's last row: a deeper tank.
    s.tank.size[2] = 0.1;
    s.inflow.as_mut().unwrap().centre[2] = 0.05;
    let initial = InitialState::build(&s);
    let body = initial.inflow.unwrap();
    // 4 and 5 l0 are 5 and 6 steps of 0.794 l0: 5 x 6 points, 15 to a layer.
    assert_eq!((body.columns, body.rows, body.layer), (5, 6, 15));
    let step = 0.5 * 4f64.cbrt() * 0.01;
    // A layer's volume, 15 l0^3, leaves every step / |v|: the outlet's 5 x 6 step^2 at |v|.
    let rate = body.layer as f64 * 1e-6 / body.period;
    assert!((rate - 30.0 * step * step).abs() < 1e-12, "{rate} m^3/s");
    let (stepper, due) = three_frames(&gpu, &s, &initial);
    let (sim, stats) = (&stepper.sim, *stepper.stats());
    assert_eq!(stats.emitted, due * body.layer, "emitted particles");
    let snapshot = sim.snapshot(&gpu);
    let jet: Vec<glam::DVec3> = (0..snapshot.kind.len())
        .filter(|&i| snapshot.kind[i] == Kind::Fluid)
        .map(|i| glam::DVec3::from(snapshot.position[i].map(f64::from)))
        .collect();
    // fcc's nearest neighbours lie sqrt(2) steps apart (1.12 l0); two layers on the same
    // squares would put particles one step (0.79 l0) apart.
    let nearest = 2f64.sqrt() * step;
    let mut closest = f64::MAX;
    for (a, p) in jet.iter().enumerate() {
        for q in &jet[a + 1..] {
            closest = closest.min(p.distance(*q));
        }
    }
    assert!(
        closest > 0.99 * nearest,
        "emitted particles {closest} m apart"
    );
    // The jet falls straight down, so each particle keeps its point of the outlet's grid:
    // the layers, each half of it, fill all 5 x 6 points between them.
    let mut points: Vec<[i64; 2]> = jet
        .iter()
        .map(|&p| {
            let d = (p - body.origin) / step;
            [d.x, d.z].map(|x| x.abs().round() as i64)
        })
        .collect();
    points.sort();
    points.dedup();
    assert_eq!(points.len(), 30, "points of the outlet's grid: {points:?}");
    assert_eq!(
        pressed(&snapshot),
        0,
        "particles of a free jet under pressure"
    );
}

#[test]
fn the_drain_returns_water_to_the_pool_and_every_particle_is_counted() {
    let gpu = gpu();
    let s = jet(0.01);
    let initial = InitialState::build(&s);
    let pool = initial.count(Kind::Inactive) as u32;
    let mut stepper = Stepper::new(&gpu, &s, &initial).unwrap();
    // The jet reaches the drain 0.3 m down after about 0.22 s.
    stepper.run(&gpu, 20, &mut NoSink).unwrap();
    let stats = *stepper.stats();
    assert!(stats.drained > 0, "nothing drained");
    assert_eq!(stats.escaped, 0);
    assert_eq!(stats.fluid, stats.emitted - stats.drained);
    assert_eq!(stats.inactive, pool - stats.fluid);
}

/// The frame statistics of 20 frames of the jet with `pool` particles held, `inactive`
/// (which counts the pool) left out.
fn jet_frames(pool: u32) -> Vec<mps_wheel::sim::FrameStats> {
    let gpu = gpu();
    let mut s = jet(0.01);
    s.inflow.as_mut().unwrap().pool = Some(pool);
    let initial = InitialState::build(&s);
    let mut stepper = Stepper::new(&gpu, &s, &initial).unwrap();
    let mut frames = Vec::new();
    let mut sink = EachFrame(|_: &_, _: &_, frame: &Frame| {
        frames.push(mps_wheel::sim::FrameStats {
            inactive: 0,
            ..frame.stats
        });
        Ok(std::ops::ControlFlow::Continue(()))
    });
    stepper.run(&gpu, 20, &mut sink).unwrap();
    frames
}

#[test]
fn the_pools_size_changes_nothing_of_the_run() {
    // The steps sort and visit only the slots up to the active particles and the layer
    // just emitted (Flow::sorted), so the particles held beyond them take no part: a run
    // with a pool of 2000 is the run with 700 (enough for the jet's ~440 in flight).
    let (small, large) = (jet_frames(700), jet_frames(2000));
    assert!(small.last().unwrap().drained > 0, "nothing drained");
    for (k, (a, b)) in small.iter().zip(&large).enumerate() {
        assert_eq!(
            bytemuck::bytes_of(a),
            bytemuck::bytes_of(b),
            "frame {k}: {a:?} against {b:?}"
        );
    }
}

fn feed_options(out: &std::path::Path, frames: u32) -> RunOptions {
    RunOptions {
        scenario: FEED.into(),
        frames: Some(frames),
        out: Some(out.to_path_buf()),
        no_video: true,
        quiet: true,
        ..Default::default()
    }
}

#[test]
fn a_fed_run_resumes_bit_identically() {
    let dir = |name: &str| {
        let d = std::env::temp_dir().join(format!("mps-wheel-feed-{name}-{}", std::process::id()));
        std::fs::remove_dir_all(&d).ok();
        d
    };
    let (whole, broken) = (dir("whole"), dir("broken"));
    run(&feed_options(&whole, 10)).unwrap_or_else(|e| panic!("{e:#}"));
    let mut first = feed_options(&broken, 7);
    first.checkpoint_every = Some(4);
    run(&first).unwrap_or_else(|e| panic!("{e:#}"));
    let mut resumed = feed_options(&broken, 10);
    resumed.resume = true;
    run(&resumed).unwrap_or_else(|e| panic!("{e:#}"));
    for file in ["stats.csv", "wheel.csv", "frames/frame_00009.png"] {
        let (a, b) = (
            std::fs::read(whole.join(file)),
            std::fs::read(broken.join(file)),
        );
        assert!(
            a.is_ok() && a.ok() == b.ok(),
            "{file} differs or is missing"
        );
    }
    let stats = std::fs::read_to_string(whole.join("stats.csv")).unwrap();
    let last: Vec<&str> = stats.lines().last().unwrap().split(',').collect();
    assert!(
        last[10].parse::<u32>().unwrap() > 0,
        "the feed emitted nothing"
    );
}

#[test]
fn a_power_sweep_never_delivers_more_than_the_inflow() {
    use mps_wheel::studies::bench::power::{power, PowerOptions};
    let out = std::env::temp_dir().join(format!("mps-wheel-power-{}", std::process::id()));
    let points = power(&PowerOptions {
        scenario: FEED.into(),
        overrides: Vec::new(),
        loads: vec![0.0, 0.01],
        frames: 14,
        settle: 6,
        out: out.clone(),
    })
    .unwrap_or_else(|e| panic!("{e:#}"));
    assert_eq!(points.len(), 2);
    // No load, no shaft power; a load on a turning wheel draws some, and never more than
    // the water brings (energy conservation).
    assert_eq!(points[0].shaft_power, 0.0);
    assert!(
        points[1].omega < 0.0,
        "the fed wheel turns clockwise: {:?}",
        points[1]
    );
    assert!(points[1].shaft_power > 0.0, "{:?}", points[1]);
    for p in &points {
        assert!(p.inflow_power > 0.0 && p.efficiency < 1.0, "{p:?}");
        assert_eq!(p.health, "-");
    }
    let csv = std::fs::read_to_string(out.join("power.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3);
    // Redrawn from its CSV, the sweep's derived columns come out the same.
    let again = mps_wheel::studies::bench::power::replot(
        &PowerOptions {
            scenario: FEED.into(),
            overrides: Vec::new(),
            loads: Vec::new(),
            frames: 14,
            settle: 6,
            out: out.join("again"),
        },
        &out.join("power.csv"),
    )
    .unwrap();
    for (a, b) in points.iter().zip(&again) {
        assert!(
            (a.tip_speed_ratio - b.tip_speed_ratio).abs() < 1e-5,
            "{a:?} {b:?}"
        );
        assert!((a.efficiency - b.efficiency).abs() < 1e-5, "{a:?} {b:?}");
    }
    let chart = image::open(out.join("power.png")).unwrap();
    assert_eq!((chart.width(), chart.height()), (1200, 520));
    std::fs::remove_dir_all(&out).unwrap();
}
