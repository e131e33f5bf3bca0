//! Water resting on the wheel (the seed's open problem): a fixed wheel with one thick
//! horizontal blade that spans the tank, water resting on it. All of the water's weight
//! stands on the blade, so the torque on the axle should be rho g V times the lever arm of
//! the water's centre of mass. The seed's impulse model gives none of it; the pressure
//! coupling gives about half (docs/WHEEL.md says why and what would close the gap).

mod common;

use common::{gpu, scenario};
use mps_wheel::particle::Kind;
use mps_wheel::scenario::{Coupling, InitialState};
use mps_wheel::sim::Simulation;

/// (measured torque, expected torque) in N m, after settling, for spacing l0.
pub fn static_torque(l0: f64, coupling: Coupling) -> (f64, f64) {
    let gpu = gpu();
    let (width, depth) = (0.16, 0.04);
    // The axle half a spacing from the left wall; the blade (3 particles thick) runs to half
    // a spacing from the right wall and across the whole depth: one spacing of gap to every
    // wall, too narrow for water to pass.
    // On the fluid lattice, so that the water above sits one spacing from the blade's top.
    let centre_y = ((0.08 / l0).round() + 0.5) * l0;
    let s = scenario(&format!(
        "[particles]\nspacing = {l0}\n[tank]\nsize = [{width}, 0.2, {depth}]\n\
         [[water]]\nmin = [0.0, {}, 0.0]\nmax = [{width}, {}, {depth}]\n\
         [wheel]\nshape = \"cross\"\nblades = 1\ncentre = [{}, {centre_y}, {}]\n\
         radius = {}\nblade_width = {}\nblade_thickness = 3\nfixed = true\n\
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
    let mut sim = Simulation::new(&gpu, &initial, &s.physics).unwrap();
    let mut max_speed = 0.0;
    let (settle, average) = (20, 8);
    let mut impulse = 0.0;
    for frame in 0..settle + average {
        let (stats, _, _) = sim.advance_frame(&gpu, &s.time, max_speed);
        max_speed = stats.max_speed as f64;
        assert_eq!(stats.inactive, 0, "water leaked out");
        if frame >= settle {
            impulse += (stats.wheel_impact_impulse + stats.wheel_pressure_impulse) as f64;
        }
    }
    let measured = impulse / (average as f64 * s.time.frame_interval);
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

#[test]
fn resting_water_turns_the_wheel_only_through_pressure() {
    let (impulse, expected) = static_torque(0.01, Coupling::Impulse);
    let (pressure, _) = static_torque(0.01, Coupling::ImpulsePressure);
    println!(
        "expected {expected:.4} N m; impulse {impulse:.4} N m; impulse+pressure {pressure:.4} N m"
    );
    // Settled water does not approach the blade, so no collision impulse carries its
    // weight (the seed's open problem): under 5 % of it.
    assert!(
        impulse.abs() < 0.05 * expected.abs(),
        "impulse model: {impulse} of {expected}"
    );
    // The pressure coupling turns the wheel the right way by a good part of the weight's
    // torque; it measured 50 % at this spacing (the rest is carried by MPS's non-symmetric
    // gradient inside the water). This guards against losing or reversing it.
    assert!(
        pressure / expected > 0.35 && pressure / expected < 1.1,
        "pressure coupling: {pressure} of {expected}"
    );
}
