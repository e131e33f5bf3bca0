//! Water resting on the wheel (the seed's open problem): a fixed wheel with one horizontal
//! blade that spans the tank, water resting on it (`studies::validation::static_torque`).
//! The torque on the axle should be rho g V times the lever arm of the water's centre of
//! mass. The seed's impulse model gives none of it; the pressure coupling gives it within the
//! errors docs/WHEEL.md reports.

mod common;

use common::gpu;
use mps_wheel::scenario::{Boundary, Coupling};
use mps_wheel::studies::validation::static_torque::{static_torque, Blade, Torque};

fn torque(thickness: u32, coupling: Coupling) -> Torque {
    torque_with(thickness, coupling, &[])
}

fn torque_with(thickness: u32, coupling: Coupling, overrides: &[(String, String)]) -> Torque {
    let blade = Blade {
        spacing: 0.01,
        thickness,
        coupling,
        boundary: Boundary::Fields,
    };
    let torque = static_torque(&gpu(), blade, overrides).unwrap_or_else(|e| panic!("{e}"));
    println!("{blade:?}: {torque:?}, ratio {:.3}", torque.ratio());
    torque
}

#[test]
fn resting_water_does_not_turn_the_seeds_wheel() {
    let t = torque(3, Coupling::Impulse);
    // Settled water does not approach the blade, so no collision impulse carries its
    // weight (the seed's open problem): under 5 % of it.
    assert!(t.ratio().abs() < 0.05, "impulse model: {t:?}");
}

// docs/WHEEL.md: the ratios at three spacings (`cargo run --release --example validate -- torque`).
// Under the default the floor holds the water's weight where the walls are fields and the
// wheel feels the pressure (`physics.wall_weight = "floor"`, since stop 39), so the narrow tank's side walls take none
// of it: issue 11's 0.97 to 1.03 (measured 1.013 and 1.009 here).
#[test]
fn resting_water_presses_a_thick_blade_with_its_weight() {
    let t = torque(3, Coupling::ImpulsePressure);
    assert!((t.ratio() - 1.0).abs() < 0.03, "{t:?}");
}

#[test]
fn resting_water_presses_a_thin_blade_with_its_weight() {
    let t = torque(1, Coupling::ImpulsePressure);
    assert!((t.ratio() - 1.0).abs() < 0.03, "{t:?}");
}

/// With the side walls sharing the weight (`physics.wall_weight = "shared"`, as wall
/// particles do; the default until stop 39) they hold part of the water beside them, and the
/// blade feels less of its weight: measured 0.920 and 0.926. The bound catches a coupling
/// that loses the pressure.
#[test]
fn resting_water_presses_the_blade_with_most_of_its_weight_when_the_side_walls_share_it() {
    let overrides =
        [("physics.wall_weight", "shared")].map(|(k, v)| (k.to_string(), v.to_string()));
    for thickness in [3, 1] {
        let t = torque_with(thickness, Coupling::ImpulsePressure, &overrides);
        assert!((t.ratio() - 1.0).abs() < 0.2, "{thickness} thick: {t:?}");
    }
}
