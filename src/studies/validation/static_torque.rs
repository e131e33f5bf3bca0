//! Water resting on a fixed wheel (the seed's open problem, docs/WHEEL.md): one horizontal
//! blade that spans the tank with water resting on it. All of the water's weight stands on
//! the blade, so the torque on the axle should be rho g V times the lever arm of the water's
//! centre of mass.

use super::Overrides;
use crate::gpu::Gpu;
use crate::particle::Kind;
use crate::scenario::{parse, Boundary, Coupling, InitialState, Scenario, Source};
use crate::sim::{NoSink, Stepper};
use anyhow::{anyhow, bail};

/// The blade under test and how the wheel and the walls are modelled.
#[derive(Debug, Clone, Copy)]
pub struct Blade {
    pub spacing: f64,
    /// In particles.
    pub thickness: u32,
    pub coupling: Coupling,
    pub boundary: Boundary,
}

/// The torque the water exerts after settling, and the torque its weight should exert (N m).
#[derive(Debug, Clone, Copy)]
pub struct Torque {
    pub measured: f64,
    pub expected: f64,
}

impl Torque {
    pub fn ratio(&self) -> f64 {
        self.measured / self.expected
    }
}

/// Settles 0.4 s, then averages the torque over 0.16 s; `overrides` on top of the case's
/// own (e.g. the method's options).
pub fn static_torque(gpu: &Gpu, blade: Blade, overrides: &Overrides) -> anyhow::Result<Torque> {
    let scenario = resting_water(blade, overrides)?;
    let l0 = blade.spacing;
    let initial = InitialState::build(&scenario);
    let fluid: Vec<usize> = (0..initial.position.len())
        .filter(|&i| initial.kind[i] == Kind::Fluid)
        .collect();
    let mut stepper = Stepper::new(gpu, &scenario, &initial)?;
    let (settle, average) = (20, 8);
    let mut impulse = 0.0;
    for frame in 0..settle + average {
        let stats = stepper.advance(gpu, &mut NoSink)?.stats;
        if stats.escaped > 0 {
            bail!("water leaked past the blade at frame {frame}");
        }
        if frame >= settle {
            impulse += (stats.wheel_impact_impulse + stats.wheel_pressure_impulse) as f64;
        }
    }
    let measured = impulse / (average as f64 * scenario.time.frame_interval);
    let sim = &stepper.sim;
    let snapshot = sim.snapshot(gpu);
    let still: Vec<f64> = fluid
        .iter()
        .filter(|&&i| snapshot.kind[i] == Kind::Fluid)
        .map(|&i| snapshot.position[i][0] as f64)
        .collect();
    // The axle stands half a spacing from the left wall.
    let lever = still.iter().sum::<f64>() / still.len() as f64 - 0.5 * l0;
    let expected = -(still.len() as f64) * sim.constants.fluid_mass * 9.8 * lever;
    Ok(Torque { measured, expected })
}

/// The axle half a spacing from the left wall; the blade runs to half a spacing from the
/// right wall and across the whole depth: one spacing of gap to every wall, too narrow for
/// water to pass. The blade's centre lies on the fluid lattice, so that the water above sits
/// one spacing from its top; the water is 5 cm deep.
fn resting_water(blade: Blade, overrides: &Overrides) -> anyhow::Result<Scenario> {
    let l0 = blade.spacing;
    let (width, depth) = (0.16, 0.04);
    let centre_y = ((0.08 / l0).round() + 0.5) * l0;
    // TOML strings, as the scenario format spells them.
    let boundary = toml::Value::try_from(blade.boundary)?;
    let coupling = toml::Value::try_from(blade.coupling)?;
    let text = format!(
        "[particles]\nspacing = {l0}\n[tank]\nsize = [{width}, 0.2, {depth}]\n\
         boundary = {boundary}\n\
         [[water]]\nmin = [0.0, {}, 0.0]\nmax = [{width}, {}, {depth}]\n\
         [wheel]\nshape = \"cross\"\nblades = 1\ncentre = [{}, {centre_y}, {}]\n\
         radius = {}\nblade_width = {}\nblade_thickness = {}\nfixed = true\n\
         coupling = {coupling}\n\
         [time]\nframe_interval = 0.02\n",
        centre_y + 1.5 * l0,
        centre_y + 1.5 * l0 + 0.05,
        0.5 * l0,
        0.5 * depth,
        width - l0,
        (depth / l0).round() as u32,
        blade.thickness,
    );
    let source = Source {
        path: "static-torque".into(),
        text,
        overrides: overrides.to_vec(),
    };
    parse(&source).map_err(|e| anyhow!("{e}"))
}
