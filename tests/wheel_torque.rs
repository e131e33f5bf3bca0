//! Water resting on the wheel (the seed's open problem): a fixed wheel with one horizontal
//! blade that spans the tank, water resting on it. All of the water's weight stands on the
//! blade, so the torque on the axle should be rho g V times the lever arm of the water's
//! centre of mass. The seed's impulse model gives none of it; the pressure coupling gives
//! it within the errors docs/WHEEL.md reports.

mod common;

use common::{gpu, scenario};
use mps_wheel::particle::Kind;
use mps_wheel::scenario::{Coupling, InitialState};
use mps_wheel::sim::{NoSink, Stepper};

/// (measured torque, expected torque) in N m, after settling, for spacing l0.
pub fn static_torque(l0: f64, thickness: u32, coupling: Coupling) -> (f64, f64) {
    let gpu = gpu();
    let (width, depth) = (0.16, 0.04);
    // The axle half a spacing from the left wall; the blade runs to half
    // a spacing from the right wall and across the whole depth: one spacing of gap to every
    // wall, too narrow for water to pass.
    // On the fluid lattice, so that the water above sits one spacing from the blade's top.
    let centre_y = ((0.08 / l0).round() + 0.5) * l0;
    let s = scenario(&format!(
        "[particles]\nspacing = {l0}\n[tank]\nsize = [{width}, 0.2, {depth}]\n\
         [[water]]\nmin = [0.0, {}, 0.0]\nmax = [{width}, {}, {depth}]\n\
         [wheel]\nshape = \"cross\"\nblades = 1\ncentre = [{}, {centre_y}, {}]\n\
         radius = {}\nblade_width = {}\nblade_thickness = {thickness}\nfixed = true\n\
         [time]\nframe_interval = 0.02\n",
        centre_y + 1.5 * l0,
        centre_y + 1.5 * l0 + 0.05,
        0.5 * l0,
        0.5 * depth,
        width - l0,
        (depth / l0).round() as u32,
    ));
    let mut initial = InitialState::build(&s);
    initial.wheel.as_mut().unwrap().coupling = coupling;
    let fluid: Vec<usize> = (0..initial.position.len())
        .filter(|&i| initial.kind[i] == Kind::Fluid)
        .collect();
    let mut stepper = Stepper::new(&gpu, &s, &initial).unwrap();
    let (settle, average) = (20, 8);
    let mut impulse = 0.0;
    for frame in 0..settle + average {
        let stats = stepper.advance(&gpu, &mut NoSink).unwrap().stats;
        assert_eq!(stats.escaped, 0, "water leaked out");
        if frame >= settle {
            impulse += (stats.wheel_impact_impulse + stats.wheel_pressure_impulse) as f64;
        }
    }
    let measured = impulse / (average as f64 * s.time.frame_interval);
    let sim = &stepper.sim;
    let snapshot = sim.snapshot(&gpu);
    let mass = sim.constants.fluid_mass;
    let still: Vec<f64> = fluid
        .iter()
        .filter(|&&i| snapshot.kind[i] == Kind::Fluid)
        .map(|&i| snapshot.position[i][0] as f64)
        .collect();
    let lever = still.iter().sum::<f64>() / still.len() as f64 - 0.5 * l0;
    let expected = -(still.len() as f64) * mass * 9.8 * lever;
    (measured, expected)
}

/// The pressure coupling's torque over the expected one.
fn pressure_ratio(l0: f64, thickness: u32) -> f64 {
    let (pressure, expected) = static_torque(l0, thickness, Coupling::ImpulsePressure);
    println!("l0 {l0}, {thickness} thick: expected {expected:.4} N m, got {pressure:.4} N m");
    pressure / expected
}

#[test]
fn resting_water_does_not_turn_the_seeds_wheel() {
    let (impulse, expected) = static_torque(0.01, 3, Coupling::Impulse);
    // Settled water does not approach the blade, so no collision impulse carries its
    // weight (the seed's open problem): under 5 % of it.
    assert!(
        impulse.abs() < 0.05 * expected.abs(),
        "impulse model: {impulse} of {expected}"
    );
}

// docs/WHEEL.md: 0.86 (3 thick) and 1.06 (1 thick) at this spacing, 0.93 and 1.12 at 5 mm.
#[test]
fn resting_water_presses_a_thick_blade_with_its_weight() {
    let ratio = pressure_ratio(0.01, 3);
    assert!((ratio - 1.0).abs() < 0.2, "torque ratio {ratio}");
}

#[test]
fn resting_water_presses_a_thin_blade_with_its_weight() {
    let ratio = pressure_ratio(0.01, 1);
    assert!((ratio - 1.0).abs() < 0.2, "torque ratio {ratio}");
}
