//! Each GPU pass against the f64 reference (`src/reference/`) on small random particle sets,
//! and a short whole simulation. Tolerances are what f32 rounding explains: the GPU works in
//! f32 (relative rounding 6e-8 per operation, sums of ~100 neighbour terms), the reference in
//! f64, so the passes agree to about 1e-5 relative.

mod common;

use common::{gpu, random_scene, random_scene_in, random_state, BOUNDARIES};
use glam::DVec3;
use mps_wheel::gpu::Gpu;
use mps_wheel::particle::Kind;
use mps_wheel::physics::Constants;
use mps_wheel::reference::Reference;
use mps_wheel::scenario::{Boundary, GradientForm, InitialState, Physics, Scenario, WallWeight};
use mps_wheel::sim::{Frame, NoSink, Pass, Simulation, Snapshot, Stepper, LISTED_MOST, X_SPLIT};

const DT: f64 = 4e-4;

fn position(s: &Snapshot, i: usize) -> DVec3 {
    DVec3::from(s.position[i].map(f64::from))
}

fn velocity(s: &Snapshot, i: usize) -> DVec3 {
    DVec3::from(s.velocity[i].map(f64::from))
}

/// Largest difference of positions (in l0) and velocities (m/s) over the moving particles.
fn differences(s: &Snapshot, r: &Reference) -> (f64, f64) {
    let l0 = r.constants.spacing;
    let mut worst = (0.0f64, 0.0f64);
    for i in 0..r.position.len() {
        if r.kind[i] == Kind::Wall {
            continue;
        }
        assert_eq!(s.kind[i], r.kind[i], "kind of particle {i}");
        worst.0 = worst.0.max((position(s, i) - r.position[i]).length() / l0);
        worst.1 = worst.1.max((velocity(s, i) - r.velocity[i]).length());
    }
    worst
}

/// `pass` on the GPU and `step` on the reference agree: positions within 1e-5 l0,
/// velocities within `velocity_most` m/s.
fn assert_pass_matches(
    gpu: &Gpu,
    sim: &mut Simulation,
    reference: &mut Reference,
    pass: Pass,
    step: impl FnOnce(&mut Reference),
    velocity_most: f64,
) {
    run_pass(sim, gpu, pass);
    step(reference);
    let (dr, du) = differences(&sim.snapshot(gpu), reference);
    assert!(
        dr < 1e-5 && du < velocity_most,
        "{pass:?}: position {dr} l0, velocity {du} m/s"
    );
}

fn run_pass(sim: &mut Simulation, gpu: &mps_wheel::gpu::Gpu, pass: Pass) {
    sim.set_dt(&gpu.queue, DT);
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    sim.encode_pass(&mut encoder, pass);
    gpu.queue.submit([encoder.finish()]);
}

/// Under both forms of the walls' share of eq. 4: the plain sum, and the compressible form's
/// walls standing in for squeezed water (`Constants::density_with_walls`), which moves the
/// water near the field walls (the reference's n there differs).
#[test]
fn number_density_and_pressure_match_the_reference() {
    for boundary in BOUNDARIES {
        let gpu = gpu();
        let (initial, physics) = random_state(1, false, boundary);
        let compared = assert_pressure_matches(&gpu, &initial, &physics);
        assert!(compared > 100, "only {compared} particles under pressure");
        let odd = without_the_last_fluid_particle(&initial);
        let compared = assert_pressure_matches(&gpu, &odd, &physics);
        assert!(compared > 100, "only {compared} particles under pressure");
        let compressible = Physics {
            gradient: GradientForm::Compressible,
            ..physics.clone()
        };
        let compared = assert_pressure_matches(&gpu, &initial, &compressible);
        assert!(compared > 100, "only {compared} particles under pressure");
        if boundary == Boundary::Fields {
            let mut plain = Reference::new(&initial, &physics);
            let mut mirrored = Reference::new(&initial, &compressible);
            plain.update_pressure();
            mirrored.update_pressure();
            let moved = (0..plain.position.len())
                .filter(|&i| (plain.number_density[i] - mirrored.number_density[i]).abs() > 1e-3)
                .count();
            assert!(
                moved > 100,
                "{moved} particles' n changed by the walls' form"
            );
        }
    }
}

/// A thread of step 5 sums for two particles (`pressure.wgsl`); with an odd count of moving
/// particles the last thread has one.
fn without_the_last_fluid_particle(initial: &InitialState) -> InitialState {
    let mut odd = initial.clone();
    let last = odd.kind.iter().rposition(|&k| k == Kind::Fluid).unwrap();
    odd.position.remove(last);
    odd.velocity.remove(last);
    odd.kind.remove(last);
    let moving = odd.kind.iter().filter(|&&k| k != Kind::Wall).count();
    assert_eq!(moving % 2, 1, "{moving} moving particles");
    odd
}

/// The grid's prefix sum has two paths: one workgroup for tables of up to 16 384 cells
/// (`sim/grid.rs`, the test above: about 2 000 cells), three dispatches beyond. The same
/// water in a tank of some 70 000 cells takes the second.
#[test]
fn number_density_matches_the_reference_in_a_tank_of_many_cells() {
    let gpu = gpu();
    let (initial, scenario) = random_scene_in([1.2, 0.5, 0.4], 1, false, Boundary::Fields);
    let sim = Simulation::new(&gpu, &initial, &scenario.physics).unwrap();
    assert!(
        sim.grid.cell_count() > 16_384,
        "{} cells",
        sim.grid.cell_count()
    );
    let compared = assert_pressure_matches(&gpu, &initial, &scenario.physics);
    assert!(compared > 100, "only {compared} particles under pressure");
}

/// Number density and pressure at time zero on the GPU against the reference's; how many
/// particles are under pressure.
fn assert_pressure_matches(gpu: &Gpu, initial: &InitialState, physics: &Physics) -> usize {
    let sim = Simulation::new(gpu, initial, physics).unwrap();
    let mut reference = Reference::new(initial, physics);
    reference.update_pressure();
    let s = sim.snapshot(gpu);
    let c = &reference.constants;
    // n is a sum of ~100 weights of size ~1: f32 gives ~1e-5; P = c^2 rho0 / n0 (n - n0).
    let pressure_tolerance = c.sound_speed.powi(2) * c.density / c.n0_density * 1e-4;
    let mut compared = 0;
    for i in 0..reference.position.len() {
        if reference.kind[i] != Kind::Wall {
            assert!(
                (s.number_density[i] as f64 - reference.number_density[i]).abs() < 1e-4,
                "n of {i}: {} vs {}",
                s.number_density[i],
                reference.number_density[i]
            );
        }
        assert!(
            (s.pressure[i] as f64 - reference.pressure[i]).abs() < pressure_tolerance,
            "P of {i} ({:?}): {} vs {}",
            reference.kind[i],
            s.pressure[i],
            reference.pressure[i]
        );
        compared += (reference.pressure[i] > 0.0) as usize;
    }
    compared
}

#[test]
fn predict_matches_the_reference() {
    for boundary in BOUNDARIES {
        let gpu = gpu();
        let (initial, physics) = random_state(2, false, boundary);
        let mut sim = Simulation::new(&gpu, &initial, &physics).unwrap();
        let mut reference = Reference::new(&initial, &physics);
        run_pass(&mut sim, &gpu, Pass::Predict);
        reference.predict(DT, None);
        let (dr, du) = differences(&sim.snapshot(&gpu), &reference);
        assert!(
            dr < 1e-5 && du < 1e-5,
            "position {dr} l0, velocity {du} m/s"
        );
    }
}

#[test]
fn collision_and_wheel_match_the_reference() {
    for boundary in BOUNDARIES {
        let gpu = gpu();
        let (mut initial, physics) = random_state(3, true, boundary);
        // Turn the blades into the water around them, so that many pairs are close.
        let wheel = initial.wheel.as_mut().unwrap();
        wheel.angle = 0.3;
        for (k, rest) in wheel.rest.iter().enumerate() {
            initial.position[wheel.first + k] = wheel.centre + wheel.rotate(*rest, 0.3);
        }
        let mut sim = Simulation::new(&gpu, &initial, &physics).unwrap();
        let mut reference = Reference::new(&initial, &physics);
        run_pass(&mut sim, &gpu, Pass::Collision);
        run_pass(&mut sim, &gpu, Pass::Wheel);
        let impulses = reference.collide(DT);
        reference.move_wheel(&impulses, DT);
        let collided = impulses.iter().filter(|j| j.length() > 0.0).count();
        assert!(
            collided > 0,
            "no wheel particle was hit: the test checks nothing"
        );
        let s = sim.snapshot(&gpu);
        let (dr, du) = differences(&s, &reference);
        assert!(
            dr < 1e-5 && du < 1e-4,
            "position {dr} l0, velocity {du} m/s"
        );
        let wheel = reference.wheel.as_ref().unwrap();
        assert!(
            (s.wheel.omega as f64 - wheel.omega).abs() < 1e-4 * wheel.omega.abs().max(1e-3),
            "omega {} vs {}",
            s.wheel.omega,
            wheel.omega
        );
    }
}

/// The collision marks its partners in runs of 32 candidates of a row (collision.wgsl,
/// `collide_run`). Water squeezed to 0.4 of its size along each axis, 15.6 times as dense,
/// puts more than 32 of them in a row: a particle's own row of cells holds at least the
/// 1.55 x 1.55 l0 cells' section over the 1.8 l0 of its chord, 1.4 times the collision
/// sphere's volume, so over 32 candidates where a particle has over 23 partners.
#[test]
fn collisions_among_more_than_32_candidates_of_a_row_match_the_reference() {
    for boundary in BOUNDARIES {
        let gpu = gpu();
        let (mut initial, physics) = random_state(8, false, boundary);
        for i in 0..initial.position.len() {
            if initial.kind[i] == Kind::Fluid {
                initial.position[i] *= 0.4;
            }
        }
        let mut sim = Simulation::new(&gpu, &initial, &physics).unwrap();
        let mut reference = Reference::new(&initial, &physics);
        let reach = reference.constants.collision_distance;
        let fluid: Vec<DVec3> = (0..initial.position.len())
            .filter(|&i| initial.kind[i] == Kind::Fluid)
            .map(|i| reference.position[i])
            .collect();
        let partners = fluid
            .iter()
            .map(|a| fluid.iter().filter(|b| (**b - *a).length() < reach).count() - 1)
            .sum::<usize>() as f64
            / fluid.len() as f64;
        assert!(partners > 23.0, "{partners} partners a particle: too few");
        let collide = |r: &mut Reference| drop(r.collide(DT));
        assert_pass_matches(
            &gpu,
            &mut sim,
            &mut reference,
            Pass::Collision,
            collide,
            1e-4,
        );
    }
}

#[test]
fn pressure_gradient_matches_the_reference() {
    for boundary in BOUNDARIES {
        let gpu = gpu();
        let (initial, physics) = random_state(4, false, boundary);
        let mut sim = Simulation::new(&gpu, &initial, &physics).unwrap();
        let mut reference = Reference::new(&initial, &physics);
        reference.update_pressure();
        // u' = dt grad P / rho: with P ~ 1e3 Pa over l0, |u'| ~ 0.1 m/s, f32 relative 1e-5.
        let correct = |r: &mut Reference| r.correct(DT);
        assert_pass_matches(
            &gpu,
            &mut sim,
            &mut reference,
            Pass::PressureGradient,
            correct,
            1e-5,
        );
    }
}

/// How many particles (moving, or walls as particles) lie within re_gradient of each fluid
/// particle: the length of the list step 5 writes for it.
fn list_lengths(initial: &InitialState, physics: &Physics) -> Vec<usize> {
    let re = Constants::new(physics, initial.spacing).re_gradient;
    let at = |i: usize| initial.position[i];
    (0..initial.position.len())
        .filter(|&i| initial.kind[i] == Kind::Fluid)
        .map(|i| {
            (0..initial.position.len())
                .filter(|&j| j != i && (at(j) - at(i)).length() < re)
                .count()
        })
        .collect()
}

/// The neighbour list of steps 5 and 6 at its limit: re_gradient 2.25 l0 instead of 2.1
/// takes in the lattice's shell at sqrt(5) l0, so that lists run from under to over
/// LISTED_MOST entries, each read or searched as its count says. The gradient pass agrees
/// with the reference for all of them; a full list whose last slot had taken a later
/// candidate's store would not.
#[test]
fn full_and_overflowing_neighbour_lists_match_the_reference() {
    for boundary in BOUNDARIES {
        let (initial, mut physics) = random_state(5, false, boundary);
        physics.re_gradient = 2.25;
        let lengths = list_lengths(&initial, &physics);
        let most = LISTED_MOST as usize;
        for length in [most, most + 1, most + 2] {
            assert!(
                lengths.contains(&length),
                "{boundary:?}: no list of {length} to test"
            );
        }
        let reference = corrected_reference(&initial, &physics);
        assert_gradient_pass_matches(boundary, &initial, &physics, &reference);
    }
}

/// Steps 5 and 6 of the reference from `initial` (pressure, then the gradient's correction).
fn corrected_reference(initial: &InitialState, physics: &Physics) -> Reference {
    let mut reference = Reference::new(initial, physics);
    reference.update_pressure();
    reference.correct(DT);
    reference
}

/// The GPU's step 6 from `initial` with `physics` agrees with `reference` to f32 rounding.
fn assert_gradient_pass_matches(
    boundary: Boundary,
    initial: &InitialState,
    physics: &Physics,
    reference: &Reference,
) {
    let gpu = gpu();
    let mut sim = Simulation::new(&gpu, initial, physics).unwrap();
    if sim.has(Pass::VelocityGradient) {
        run_pass(&mut sim, &gpu, Pass::VelocityGradient);
    }
    run_pass(&mut sim, &gpu, Pass::PressureGradient);
    let (dr, du) = differences(&sim.snapshot(&gpu), reference);
    assert!(
        dr < 1e-5 && du < 1e-5,
        "{boundary:?}: position {dr} l0, velocity {du} m/s"
    );
}

/// How many of the vectors differ by more than `by`.
fn moved(a: &[DVec3], b: &[DVec3], by: f64) -> usize {
    a.iter()
        .zip(b)
        .filter(|(a, b)| (**a - **b).length() > by)
        .count()
}

/// The symmetric gradient and the artificial viscosity (`physics.gradient = "symmetric"`,
/// `physics.artificial_viscosity`) in step 6: the same velocities and positions on both
/// sides, with a turning wheel among the water, and both at work (the reference without
/// each differs).
#[test]
fn symmetric_gradient_and_artificial_viscosity_match_the_reference() {
    for boundary in BOUNDARIES {
        let (initial, physics) = random_state(5, true, boundary);
        let with = |gradient: GradientForm, artificial_viscosity: f64| Physics {
            gradient,
            artificial_viscosity,
            ..physics.clone()
        };
        let options = with(GradientForm::Symmetric, 0.1);
        let reference = corrected_reference(&initial, &options);
        assert_gradient_pass_matches(boundary, &initial, &options, &reference);
        let changed = |other: Physics| {
            let other = corrected_reference(&initial, &other);
            moved(&reference.velocity, &other.velocity, 1e-3)
        };
        let minimum = changed(with(GradientForm::Minimum, 0.1));
        let inviscid = changed(with(GradientForm::Symmetric, 0.0));
        assert!(
            minimum > 100 && inviscid > 100,
            "{boundary:?}: {minimum} changed by the form, {inviscid} by the viscosity"
        );
    }
}

/// The compressible gradient (`physics.gradient = "compressible"`: each side of the pair
/// term brings P / q^2) in step 6, among a turning wheel, with the walls' shares of the
/// weight both ways where they are fields: the same velocities and positions on both sides,
/// and the form at work (the symmetric form's reference differs).
#[test]
fn compressible_gradient_matches_the_reference() {
    for (boundary, wall_weight) in [
        (Boundary::Particles, WallWeight::Shared),
        (Boundary::Fields, WallWeight::Shared),
        (Boundary::Fields, WallWeight::Floor),
    ] {
        let (initial, physics) = random_state(5, true, boundary);
        let with = |gradient: GradientForm| Physics {
            gradient,
            artificial_viscosity: 0.1,
            wall_weight,
            ..physics.clone()
        };
        let options = with(GradientForm::Compressible);
        let reference = corrected_reference(&initial, &options);
        assert_gradient_pass_matches(boundary, &initial, &options, &reference);
        let symmetric = corrected_reference(&initial, &with(GradientForm::Symmetric));
        let changed = moved(&reference.velocity, &symmetric.velocity, 1e-3);
        assert!(
            changed > 100,
            "{boundary:?}, {wall_weight:?}: {changed} changed by the form"
        );
    }
}

/// The artificial viscosity with its reconstruction (`physics.viscosity_reconstruction`):
/// the velocity gradients between steps 5 and 6 and the reconstructed closing speeds in
/// step 6 give the same velocities on both sides, among a turning wheel, and the
/// reconstruction is at work (the reference without it differs).
#[test]
fn reconstructed_artificial_viscosity_matches_the_reference() {
    for boundary in BOUNDARIES {
        let (initial, physics) = random_state(5, true, boundary);
        let with = |viscosity_reconstruction: bool| Physics {
            gradient: GradientForm::Symmetric,
            artificial_viscosity: 0.2,
            viscosity_reconstruction,
            ..physics.clone()
        };
        let reference = corrected_reference(&initial, &with(true));
        assert_gradient_pass_matches(boundary, &initial, &with(true), &reference);
        let plain = corrected_reference(&initial, &with(false));
        let changed = moved(&reference.velocity, &plain.velocity, 1e-3);
        assert!(
            changed > 100,
            "{boundary:?}: {changed} changed by the reconstruction"
        );
    }
}

/// The floor holding the water's weight (`physics.wall_weight = "floor"`, walls as fields,
/// the symmetric form): the vertical supports between steps 5 and 6 and the fluid pairs'
/// terms in step 6 give the same velocities on both sides, among a turning wheel, and the
/// option is at work (the reference without it differs).
#[test]
fn floor_held_weight_matches_the_reference() {
    let (initial, physics) = random_state(6, true, Boundary::Fields);
    let with = |wall_weight: WallWeight| Physics {
        gradient: GradientForm::Symmetric,
        wall_weight,
        ..physics.clone()
    };
    let reference = corrected_reference(&initial, &with(WallWeight::Floor));
    assert_gradient_pass_matches(
        Boundary::Fields,
        &initial,
        &with(WallWeight::Floor),
        &reference,
    );
    let shared = corrected_reference(&initial, &with(WallWeight::Shared));
    let changed = moved(&reference.velocity, &shared.velocity, 1e-3);
    assert!(changed > 100, "{changed} changed by the floor's weight");
}

/// The same with the corrected gradient and shifting (`physics.gradient_correction`,
/// `physics.shifting`): the same particles corrected and shifted on both sides, and both
/// options at work (the reference without each differs).
#[test]
fn corrected_and_shifted_gradient_matches_the_reference() {
    for boundary in BOUNDARIES {
        let (initial, physics) = random_state(4, false, boundary);
        let with = |gradient_correction: bool, shifting: f64| Physics {
            gradient_correction,
            shifting,
            ..physics.clone()
        };
        let options = with(true, 0.02);
        let reference = corrected_reference(&initial, &options);
        assert_gradient_pass_matches(boundary, &initial, &options, &reference);
        let plain = corrected_reference(&initial, &with(false, 0.0));
        let unshifted = corrected_reference(&initial, &with(true, 0.0));
        let l0 = reference.constants.spacing;
        let corrected_ones = moved(&reference.velocity, &plain.velocity, 1e-4);
        let shifted = moved(&reference.position, &unshifted.position, 1e-4 * l0);
        assert!(
            corrected_ones > 0 && shifted > 0,
            "{boundary:?}: {corrected_ones} corrected, {shifted} shifted"
        );
    }
}

#[test]
fn viscosity_matches_the_reference() {
    for boundary in BOUNDARIES {
        let gpu = gpu();
        let (initial, mut physics) = random_state(5, false, boundary);
        physics.viscosity = 1e-2;
        let mut sim = Simulation::new(&gpu, &initial, &physics).unwrap();
        let mut reference = Reference::new(&initial, &physics);
        run_pass(&mut sim, &gpu, Pass::Viscosity);
        run_pass(&mut sim, &gpu, Pass::Predict);
        let laplacian = reference.viscosity_laplacian();
        reference.predict(DT, Some(&laplacian));
        let (dr, du) = differences(&sim.snapshot(&gpu), &reference);
        assert!(
            dr < 1e-5 && du < 1e-5,
            "position {dr} l0, velocity {du} m/s"
        );
    }
}

/// One frame of `steps` steps of DT through the stepper on a copy of `scenario`.
fn one_frame(
    gpu: &Gpu,
    initial: &InitialState,
    scenario: &Scenario,
    steps: u32,
) -> (Stepper, Frame) {
    let mut scenario = scenario.clone();
    // At rest sound limits dt to 0.5 l0 / c = 4.17e-4 s: a frame of n DT takes n steps.
    scenario.time.frame_interval = steps as f64 * DT;
    let mut stepper = Stepper::new(gpu, &scenario, initial).unwrap();
    let frame = stepper.advance(gpu, &mut NoSink).unwrap();
    assert_eq!(frame.plan.substeps, steps);
    assert!((frame.plan.dt - DT).abs() < 1e-15, "dt {}", frame.plan.dt);
    (stepper, frame)
}

/// Largest and 99th-percentile position differences (in l0) after `steps` whole steps on
/// both, and the wheel angles' difference.
fn run_both(steps: u32, boundary: Boundary) -> (f64, f64, f64) {
    let gpu = gpu();
    let (initial, scenario) = random_scene(6, true, boundary);
    let mut reference = Reference::new(&initial, &scenario.physics);
    let (stepper, frame) = one_frame(&gpu, &initial, &scenario, steps);
    reference.advance(&frame.plan);
    let s = stepper.sim.snapshot(&gpu);
    let l0 = reference.constants.spacing;
    let moving: Vec<usize> = (0..reference.position.len())
        .filter(|&i| reference.kind[i] != Kind::Wall)
        .collect();
    let mut distances: Vec<f64> = moving
        .iter()
        .map(|&i| (position(&s, i) - reference.position[i]).length() / l0)
        .collect();
    distances.sort_by(f64::total_cmp);
    let wheel = reference.wheel.as_ref().unwrap();
    let angle = (s.wheel.angle as f64 - wheel.angle).abs();
    (
        differences(&s, &reference).0,
        distances[distances.len() * 99 / 100],
        angle,
    )
}

#[test]
fn a_short_simulation_tracks_the_reference() {
    for boundary in BOUNDARIES {
        a_short_simulation_tracks_the_reference_with(boundary);
    }
}

fn a_short_simulation_tracks_the_reference_with(boundary: Boundary) {
    // Ten steps: rounding differences grow smoothly (measured 8e-6 l0 at most).
    let (largest, _, angle) = run_both(10, boundary);
    assert!(
        largest < 1e-4,
        "positions differ by up to {largest} l0 after 10 steps"
    );
    assert!(angle < 1e-5, "wheel angles differ by {angle} rad");
    // Twenty steps: a pair at the collision distance may collide in one solver and not the
    // other (a threshold), which moves that particle by up to ~0.01 l0 a step; the bulk
    // (99 % of the particles) still agrees to rounding.
    let (largest, bulk, angle) = run_both(20, boundary);
    assert!(
        largest < 0.05,
        "positions differ by up to {largest} l0 after 20 steps"
    );
    assert!(
        bulk < 1e-4,
        "99 % of the positions agree to {bulk} l0 after 20 steps"
    );
    assert!(angle < 1e-4, "wheel angles differ by {angle} rad");
}

/// Dense water is searched on a grid split along x (`Grid::fitted`): the water of the test
/// above, with the walls as fields, fills its cells well past `SPLIT_OCCUPANCY`, so that
/// test compares the split grid's steps with the reference.
#[test]
fn dense_water_is_searched_on_a_grid_split_along_x() {
    let gpu = gpu();
    let (initial, scenario) = random_scene(6, true, Boundary::Fields);
    let (stepper, _) = one_frame(&gpu, &initial, &scenario, 1);
    assert_eq!(stepper.sim.grid.split, X_SPLIT);
    let (initial, scenario) = random_scene(6, true, Boundary::Particles);
    let (stepper, _) = one_frame(&gpu, &initial, &scenario, 1);
    assert_eq!(
        stepper.sim.grid.split, 1,
        "wall particles keep the domain's grid"
    );
}

#[test]
fn pressure_coupling_friction_and_load_match_the_reference() {
    let forms = [GradientForm::Symmetric, GradientForm::Compressible];
    for (boundary, gradient) in BOUNDARIES.into_iter().flat_map(|b| forms.map(|f| (b, f))) {
        let gpu = gpu();
        let (mut initial, mut scenario) = random_scene(7, true, boundary);
        scenario.physics.gradient = gradient;
        if gradient == GradientForm::Compressible {
            // At 0.9 l0 one pair of this scene reaches the collision distance in step 4
            // within f32's rounding of it, and the collision's jump parts the two sides by
            // 1e-3 l0 (measured; at 0.85 and 0.5 l0 they agree to 7e-6 l0).
            scenario.physics.collision_distance = 0.85;
        }
        let wheel = initial.wheel.as_mut().unwrap();
        wheel.coupling = mps_wheel::scenario::Coupling::ImpulsePressure;
        wheel.friction_torque = 2e-4;
        wheel.load_coefficient = 1e-4;
        // Squeeze the water towards the axle by 5 %, so that the blades are under pressure.
        let centre = wheel.centre;
        for i in 0..initial.position.len() {
            if initial.kind[i] == Kind::Fluid {
                initial.position[i] = centre + (initial.position[i] - centre) * 0.95;
            }
        }
        let mut reference = Reference::new(&initial, &scenario.physics);
        let (stepper, frame) = one_frame(&gpu, &initial, &scenario, 10);
        let mut pressure = 0.0;
        for _ in 0..frame.plan.substeps {
            reference.step(frame.plan.dt);
            pressure += reference.pressure_angular_impulse;
        }
        let sim = &stepper.sim;
        assert!(
            pressure.abs() > 1e-7,
            "no pressure impulse on the wheel: the test checks nothing"
        );
        let stats = frame.stats;
        let wheel = reference.wheel.as_ref().unwrap();
        // omega ~ 2 rad/s; the impulses are sums of ~100 f32 terms (relative 1e-5).
        assert!(
            (stats.wheel_omega as f64 - wheel.omega).abs() < 1e-4,
            "omega {} vs {}",
            stats.wheel_omega,
            wheel.omega
        );
        assert!(
            (stats.wheel_angle as f64 - wheel.angle).abs() < 1e-5,
            "angle {} vs {}",
            stats.wheel_angle,
            wheel.angle
        );
        // The GPU's frame sum holds the pressure impulses of steps 0..9 applied in steps 1..10
        // (the first applied one is zero); the reference's sum covers steps 0..9 as computed.
        let applied = pressure - reference.pressure_angular_impulse;
        assert!(
            (stats.wheel_pressure_impulse as f64 - applied).abs() < 1e-3 * applied.abs() + 1e-9,
            "pressure impulse {} vs {applied}",
            stats.wheel_pressure_impulse
        );
        // The water feels the wheel's extrapolated pressure in step 6.
        let (largest, _) = differences(&sim.snapshot(&gpu), &reference);
        assert!(
            largest < 1e-4,
            "{boundary:?}, {gradient:?}: positions differ by up to {largest} l0"
        );
    }
}

/// Collisions with the walls as fields of the fcc lattice (the wall sites of
/// `wall_collisions`, four to a cube): particles within a spacing of the floor or a side,
/// each moving towards it, on the GPU against the reference, and the walls at work.
#[test]
fn collisions_with_fcc_wall_fields_match_the_reference() {
    let gpu = gpu();
    let scenario = common::scenario(
        r#"
        [particles]
        spacing = 0.01
        [tank]
        size = [0.08, 0.12, 0.06]
        [[water]]
        min = [0.0, 0.0, 0.0]
        max = [0.08, 0.02, 0.06]
        [physics]
        packing = "fcc"
        "#,
    );
    let mut initial = InitialState::build(&scenario);
    let l0 = initial.spacing;
    let size = initial.tank_size;
    let mut random = common::Random::new(11);
    let fluid: Vec<usize> = (0..initial.position.len())
        .filter(|&i| initial.kind[i] == Kind::Fluid)
        .collect();
    for (k, &i) in fluid.iter().enumerate() {
        // A third onto the floor, a third at the side x = 0, a third at z = 0.
        let mut p = DVec3::new(
            size.x * random.next(),
            0.2 * size.y * random.next(),
            size.z * random.next(),
        );
        let axis = k % 3;
        p[axis] = l0 * (0.05 + 0.9 * random.next());
        let mut u = DVec3::new(
            0.3 * random.signed(),
            0.3 * random.signed(),
            0.3 * random.signed(),
        );
        u[axis] = -1.0;
        initial.position[i] = p;
        initial.velocity[i] = u;
    }
    let before: Vec<DVec3> = fluid.iter().map(|&i| initial.velocity[i]).collect();
    let physics = &scenario.physics;
    let mut sim = Simulation::new(&gpu, &initial, physics).unwrap();
    let mut reference = Reference::new(&initial, physics);
    run_pass(&mut sim, &gpu, Pass::Collision);
    reference.collide(DT);
    let (dr, du) = differences(&sim.snapshot(&gpu), &reference);
    assert!(
        dr < 1e-5 && du < 1e-4,
        "position {dr} l0, velocity {du} m/s"
    );
    let turned = fluid
        .iter()
        .enumerate()
        .filter(|&(k, &i)| reference.velocity[i][k % 3] > before[k][k % 3] + 0.05)
        .count();
    assert!(
        turned > fluid.len() / 4,
        "{turned} of {} particles bounced off the walls",
        fluid.len()
    );
}

/// Water and walls on one face-centred cubic lattice (`physics.packing = "fcc"`), under the
/// stabilized method, squeezed to its hydrostatic start: twenty steps of a still block on
/// the GPU against the reference, the walls as particles and as fields (of the fcc walls).
#[test]
fn a_still_block_on_the_fcc_lattice_tracks_the_reference() {
    let gpu = gpu();
    for boundary in ["particles", "fields"] {
        let scenario = common::scenario(&format!(
            r#"
            [particles]
            spacing = 0.01
            [tank]
            size = [0.08, 0.12, 0.06]
            boundary = "{boundary}"
            [[water]]
            min = [0.0, 0.0, 0.0]
            max = [0.08, 0.1, 0.06]
            [physics]
            packing = "fcc"
            gradient = "symmetric"
            artificial_viscosity = 0.2
            hydrostatic_start = true
            "#
        ));
        let initial = InitialState::build(&scenario);
        assert!(initial.count(Kind::Fluid) > 400);
        let mut reference = Reference::new(&initial, &scenario.physics);
        let (stepper, frame) = one_frame(&gpu, &initial, &scenario, 20);
        reference.advance(&frame.plan);
        let s = stepper.sim.snapshot(&gpu);
        let (position, speed) = differences(&s, &reference);
        assert!(
            position < 1e-4,
            "{boundary}: positions differ by up to {position} l0"
        );
        assert!(
            speed < 1e-3,
            "{boundary}: velocities differ by up to {speed} m/s"
        );
        assert!(
            reference.max_fluid_speed() > 1e-4,
            "{boundary}: nothing moved"
        );
    }
}
