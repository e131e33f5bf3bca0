//! Fast versions of the stress tests (src/stability/, docs/STABILITY.md): the hard cases at
//! small size for a few frames, the run-time detection of unstable settings, a bisection and
//! a long run on tiny scenes. Each bound says what it guards against.

mod common;

use common::gpu;
use mps_wheel::physics::Constants;
use mps_wheel::studies::stability::detection::{
    self, DEFAULTS, LOW_SOUND_SPEED, PAST_ACOUSTIC_LIMIT, PAST_ACOUSTIC_LIMIT_AT_C40,
};
use mps_wheel::studies::stability::hard_cases::{run_case, HardCase, HardResult};
use mps_wheel::studies::stability::limits::{find_limit, Bisection, Courant, LimitCase, RunCache};
use mps_wheel::studies::stability::long_run::{from_output, from_record, long_run};

const G: f64 = 9.8;

/// Run a case and require the health check to pass on every frame (no NaN, no speed past the
/// scene's bound, no crushed particles).
fn healthy(case: HardCase, frames: u32) -> HardResult {
    let result = run_case(&gpu(), case, frames).unwrap();
    let o = &result.outcome;
    assert!(o.trouble.is_none(), "{}: {:?}", case.name(), o.trouble);
    assert_eq!(o.frames, frames, "{}: stopped early", case.name());
    result
}

#[test]
fn water_dropped_onto_a_spinning_wheel_stays_bounded() {
    // 12 frames: the block's lower face reaches the blade tips after about 7.
    let r = healthy(HardCase::DropOntoSpinningWheel, 12);
    let (scenario, _) = HardCase::DropOntoSpinningWheel.build();
    let wheel = scenario.wheel.unwrap();
    // Free fall from the tank's top plus the tip speed is the fastest anything should move;
    // impact jets may exceed it, but not twice over (a blow-up gives 10-1000 times).
    let physical = (2.0 * G * scenario.tank.size[1]).sqrt() + wheel.omega * wheel.radius;
    assert!(
        r.outcome.max_speed < 2.0 * physical,
        "{} m/s",
        r.outcome.max_speed
    );
    assert_eq!(
        r.outcome.escaped, 0,
        "no water leaves a closed tank in 0.2 s"
    );
}

#[test]
fn a_fast_wheel_in_still_water_stays_bounded() {
    let r = healthy(HardCase::FastWheelInStillWater, 10);
    let (start, end) = r.wheel_omega.unwrap();
    let (scenario, _) = HardCase::FastWheelInStillWater.build();
    let tip_speed = start * scenario.wheel.unwrap().radius;
    // The blades can only give the water their own speed, plus splash; an unstable coupling
    // would throw it far faster.
    assert!(
        r.outcome.max_speed < 2.0 * tip_speed,
        "{} m/s",
        r.outcome.max_speed
    );
    // Still water can only take energy from the wheel (1% for f32 sums over many steps).
    assert!(
        end.is_finite() && end.abs() <= 1.01 * start,
        "omega {start} -> {end}"
    );
    assert_eq!(r.outcome.escaped, 0);
}

/// Particles started 0.5 l0 apart release a pressure spike: it must drive speeds of the
/// order of a metre per second, not of the sound speed, and no particle may pass a wall.
fn released_pressure_stays_bounded(case: HardCase) {
    let r = healthy(case, 10);
    let c = Constants::new(&case.build().0.physics, 0.01).sound_speed;
    assert!(
        r.outcome.max_speed < 0.5 * c,
        "{}: {} m/s",
        case.name(),
        r.outcome.max_speed
    );
    assert_eq!(
        r.outcome.escaped,
        0,
        "{}: particles left the tank",
        case.name()
    );
}

#[test]
fn particles_started_half_a_spacing_from_the_walls_stay_bounded() {
    released_pressure_stays_bounded(HardCase::NearWalls);
}

#[test]
fn particles_started_half_a_spacing_apart_stay_bounded() {
    released_pressure_stays_bounded(HardCase::ClosePairs);
}

#[test]
fn an_isolated_particle_falls_and_stays_in_the_tank() {
    // 20 frames: it reaches the floor after about 10 and then rests on it.
    let r = healthy(HardCase::IsolatedParticle, 20);
    let (_, initial) = HardCase::IsolatedParticle.build();
    let height = initial.position[0].y;
    // No pressure acts on a lone particle and collisions only take speed away: nothing can
    // beat free fall from its height (2% for the frame-end sampling and f32).
    let fall = (2.0 * G * height).sqrt();
    assert!(
        r.outcome.max_speed <= 1.02 * fall,
        "{} > {fall} m/s",
        r.outcome.max_speed
    );
    assert_eq!(r.outcome.escaped, 0, "the particle sank through the floor");
}

#[test]
fn a_wheel_without_water_keeps_its_speed() {
    let r = healthy(HardCase::WheelOnly, 10);
    let (start, end) = r.wheel_omega.unwrap();
    // Nothing touches it: omega must not drift beyond f32 rounding.
    assert!(
        (end - start).abs() <= 1e-6 * start,
        "omega {start} -> {end}"
    );
    assert_eq!(r.outcome.max_speed, 0.0, "there is no fluid to move");
}

#[test]
fn detection_fires_for_unstable_settings_and_not_for_the_default() {
    let gpu = gpu();
    // 15 frames: the column's collapse is under way and the speeds near their largest.
    let control = detection::detect(&gpu, &DEFAULTS, 15).unwrap();
    assert!(
        control.outcome.trouble.is_none(),
        "false alarm: {:?}",
        control.outcome.trouble
    );
    for setting in [
        PAST_ACOUSTIC_LIMIT,
        LOW_SOUND_SPEED,
        PAST_ACOUSTIC_LIMIT_AT_C40,
    ] {
        let d = detection::detect(&gpu, &setting, 15).unwrap();
        let (frame, trouble) =
            d.outcome.trouble.as_ref().unwrap_or_else(|| {
                panic!("{setting:?} ran without a health failure: {:?}", d.outcome)
            });
        // Caught within the first few frames, before the frame is drawn from that state.
        assert!(
            *frame < 10,
            "{setting:?}: caught late, at frame {frame}: {trouble:?}"
        );
    }
}

#[test]
fn bisection_on_a_tiny_scene_finds_a_limit_above_the_default() {
    let case = LimitCase {
        scenario: "hydrostatic".into(),
        coarsening: 2.0,
        sound_speed: 12.0,
        courant: Courant::Acoustic,
    };
    let bisection = Bisection {
        duration: 0.1,
        tolerance: 0.25,
    };
    let limit = find_limit(&gpu(), &case, &bisection, &mut RunCache::default()).unwrap();
    assert!(
        limit.default_trial().stable,
        "the default is unstable: {:?}",
        limit.trials[0]
    );
    assert!(limit.stable > limit.default, "{limit:?}");
    // The ceiling (8) is far past any explicit scheme's limit: the search must find an edge.
    let unstable = limit.unstable.expect("no unstable value up to the ceiling");
    assert!(unstable > limit.stable, "{limit:?}");
    // The values bisected between the ends step at exactly the number they name (K / n).
    for t in &limit.trials[2..] {
        let stepped = t.outcome.acoustic_number;
        assert!(
            (stepped - t.value).abs() < 1e-6 * t.value,
            "{} stepped at {stepped}",
            t.value
        );
    }
}

#[test]
fn a_long_run_writes_its_record_and_chart() {
    let out = std::env::temp_dir().join(format!("mps-wheel-long-run-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let run = long_run(&gpu(), "hydrostatic", 2.0, 5, &out).unwrap();
    let csv = std::fs::read_to_string(&run.csv).unwrap();
    assert_eq!(
        csv.lines().count(),
        6,
        "a header and one row per frame:\n{csv}"
    );
    let chart = image::open(&run.chart).unwrap();
    // Four panels of 200 pixels (`stability::chart`).
    assert_eq!((chart.width(), chart.height()), (900, 800));
    // A tank at rest: no wheel energy, density near n0 (the lattice start is at n0).
    assert!(run.samples.iter().all(|s| s.wheel_energy == 0.0));
    assert!(run
        .samples
        .iter()
        .all(|s| (s.mean_density_ratio - 1.0).abs() < 0.1));
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn a_render_output_makes_the_same_record_as_its_logs() {
    let out = std::env::temp_dir().join(format!("mps-wheel-from-output-{}", std::process::id()));
    mps_wheel::run::run(&common::tiny_options(&out, 6)).unwrap_or_else(|e| panic!("{e:#}"));
    let (samples, record) = from_output(&out, "tiny", &out).unwrap();
    assert_eq!(samples.len(), 5, "frames 1-5; frame 0 is the initial state");
    let wheel = std::fs::read_to_string(out.join("wheel.csv")).unwrap();
    let omega: Vec<f64> = wheel
        .lines()
        .skip(2)
        .map(|l| l.split(',').nth(2).unwrap().parse().unwrap())
        .collect();
    let scenario = mps_wheel::scenario::load(common::TINY, &[]).unwrap().0;
    let inertia = mps_wheel::scenario::InitialState::build(&scenario)
        .wheel
        .unwrap()
        .inertia;
    for (s, w) in samples.iter().zip(&omega) {
        assert_eq!(s.wheel_omega, *w);
        assert!((s.wheel_energy - 0.5 * inertia * w * w).abs() <= 1e-12 * s.wheel_energy.max(1.0));
        assert!(s.substeps > 0 && s.max_speed > 0.0);
    }
    assert!(record.chart.is_file() && record.csv.is_file());
    // The record alone draws the same chart again: its numbers read back exactly.
    let again = out.join("again");
    std::fs::create_dir_all(&again).unwrap();
    let (read, redrawn) = from_record(&record.csv, "tiny", &again).unwrap();
    assert_eq!(read, samples);
    assert_eq!(redrawn.csv, record.csv);
    assert_eq!(
        std::fs::read(&redrawn.chart).unwrap(),
        std::fs::read(&record.chart).unwrap()
    );
    std::fs::remove_dir_all(&out).unwrap();
}
