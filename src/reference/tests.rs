//! Physics checks of the reference solver, each on a small hand-made or generated scene.

use super::Reference;
use crate::particle::Kind;
use crate::scenario::{
    Boundary, GradientForm, InitialState, Packing, Particles, Physics, Scenario, Tank, Time,
    WaterBlock,
};
use crate::wheel::WheelBody;
use glam::DVec3;

const L0: f64 = 0.01;

/// xorshift64*: reproducible pseudo-random numbers in [0, 1) without a dependency.
pub(super) struct Random(u64);

impl Random {
    pub(super) fn new(seed: u64) -> Random {
        Random(seed.max(1))
    }

    pub(super) fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn vector(&mut self) -> DVec3 {
        DVec3::new(self.next(), self.next(), self.next())
    }
}

fn weightless() -> Physics {
    Physics {
        gravity: [0.0; 3],
        ..Physics::default()
    }
}

/// A scene of the given particles, spacing L0, in the domain [-1, 1]^3 m.
fn scene(
    particles: &[(DVec3, DVec3, Kind)],
    wheel: Option<WheelBody>,
    physics: &Physics,
) -> Reference {
    let initial = InitialState {
        spacing: L0,
        position: particles.iter().map(|p| p.0).collect(),
        velocity: particles.iter().map(|p| p.1).collect(),
        kind: particles.iter().map(|p| p.2).collect(),
        wheel,
        inflow: None,
        drain: None,
        domain_min: DVec3::splat(-1.0),
        domain_max: DVec3::splat(1.0),
        tank_size: DVec3::splat(2.0),
        // Walls, where a test has any, are its particles.
        tank: crate::walls::TankLattice::cubic([1; 3], 0),
        wall_field: None,
    };
    Reference::new(&initial, physics)
}

/// Resting fluid on a simple cubic lattice of `count` sites and the given spacing.
fn lattice(count: [usize; 3], spacing: f64) -> Vec<(DVec3, DVec3, Kind)> {
    let mut particles = Vec::new();
    for k in 0..count[2] {
        for j in 0..count[1] {
            for i in 0..count[0] {
                let p = DVec3::new(i as f64, j as f64, k as f64) * spacing;
                particles.push((p, DVec3::ZERO, Kind::Fluid));
            }
        }
    }
    particles
}

fn site(count: [usize; 3], [i, j, k]: [usize; 3]) -> usize {
    (k * count[1] + j) * count[0] + i
}

fn close(a: DVec3, b: DVec3, tolerance: f64) -> bool {
    (a - b).length() <= tolerance
}

fn momentum(r: &Reference) -> DVec3 {
    (0..r.len()).map(|i| r.mass(i) * r.velocity[i]).sum()
}

#[test]
fn lone_particle_falls_as_symplectic_euler() {
    let physics = Physics::default();
    let (r0, u0) = (DVec3::new(0.1, 0.5, -0.2), DVec3::new(0.3, 0.2, -0.1));
    let mut r = scene(&[(r0, u0, Kind::Fluid)], None, &physics);
    let (dt, n) = (1e-3, 100);
    for _ in 0..n {
        r.step(dt);
    }
    // u_n = u0 + n dt g; r_n = r0 + dt sum_{k=1..n} u_k = r0 + n dt u0 + n (n + 1) / 2 dt^2 g.
    let g = r.constants.gravity;
    let nf = n as f64;
    let u = u0 + nf * dt * g;
    let p = r0 + nf * dt * u0 + 0.5 * nf * (nf + 1.0) * dt * dt * g;
    assert!(close(r.velocity[0], u, 1e-13), "{} vs {u}", r.velocity[0]);
    assert!(close(r.position[0], p, 1e-13), "{} vs {p}", r.position[0]);
    assert_eq!(r.kind[0], Kind::Fluid);
    assert_eq!((r.pressure[0], r.number_density[0]), (0.0, 0.0));
    assert_eq!(r.steps, n);
    assert!((r.time - nf * dt).abs() < 1e-15);
}

#[test]
fn lattice_interior_has_reference_density_and_no_pressure_gradient() {
    // At spacing l0 every particle with a full neighbourhood (3 layers) has n = n0, so P = 0
    // up to rounding, and the clamp keeps the thinner surface at P = 0.
    let count = [9, 9, 9];
    let mut r = scene(&lattice(count, L0), None, &weightless());
    r.update_pressure();
    for i in 3..6 {
        for j in 3..6 {
            for k in 3..6 {
                let n = r.number_density[site(count, [i, j, k])];
                assert!((n - r.constants.n0_density).abs() < 1e-12, "{n}");
            }
        }
    }
    assert!(r.pressure.iter().all(|&p| p < 1e-9), "{:?}", r.pressure);

    // Compressed to 0.98 l0 the interior has P > 0, the same on every particle the centre
    // sees within re_g, so the centre's gradient vanishes and correct() leaves it at rest.
    let count = [11, 11, 11];
    let centre = site(count, [5, 5, 5]);
    let mut r = scene(&lattice(count, 0.98 * L0), None, &weightless());
    r.update_pressure();
    let p = r.pressure[centre];
    assert!(
        r.number_density[centre] > r.constants.n0_density && p > 1000.0,
        "{p}"
    );
    let gradient = r.pressure_gradient()[centre].pressure;
    assert!(gradient.length() < 1e-9 * p / L0, "{gradient}");
    r.correct(1e-4);
    assert!(r.velocity[centre].length() < 1e-12);
}

#[test]
fn pressure_gradient_pushes_a_compressed_pair_apart() {
    // Two neighbours in the middle of a lattice block, each moved 0.2 l0 towards the other.
    let count = [10, 9, 9];
    let mut particles = lattice(count, L0);
    let (a, b) = (site(count, [4, 4, 4]), site(count, [5, 4, 4]));
    particles[a].0.x += 0.2 * L0;
    particles[b].0.x -= 0.2 * L0;
    let mut r = scene(&particles, None, &weightless());
    r.update_pressure();
    assert!(r.pressure[a] > 0.0 && r.pressure[b] > 0.0);
    r.correct(1e-4);
    let (ua, ub) = (r.velocity[a], r.velocity[b]);
    assert!(ua.x < 0.0 && ub.x > 0.0, "{ua} {ub}");
    // The block is symmetric about the pair's midpoint.
    assert!((ua.x + ub.x).abs() < 1e-9 * ub.x, "{ua} {ub}");
}

#[test]
fn head_on_collision_conserves_momentum_and_restitutes_normal_velocity() {
    let (ri, rj) = (DVec3::ZERO, DVec3::new(0.5 * L0, 0.0, 0.0));
    let (ui, uj) = (DVec3::new(1.0, 0.3, 0.0), DVec3::new(-0.5, -0.2, 0.1));
    let dt = 1e-4;
    let mut r = scene(
        &[(ri, ui, Kind::Fluid), (rj, uj, Kind::Fluid)],
        None,
        &weightless(),
    );
    let before = momentum(&r);
    let impulses = r.collide(dt);
    assert!(impulses.iter().all(|&j| j == DVec3::ZERO));
    assert!(
        close(momentum(&r), before, 1e-18),
        "{} vs {before}",
        momentum(&r)
    );
    let relative = r.velocity[0] - r.velocity[1];
    let e = r.constants.restitution;
    assert!((relative.x - -e * (ui - uj).x).abs() < 1e-15, "{relative}");
    // Tangential velocities are untouched; positions move by dt du.
    assert_eq!((r.velocity[0].y, r.velocity[0].z), (ui.y, ui.z));
    assert!(close(r.position[0], ri + dt * (r.velocity[0] - ui), 1e-18));
    assert!(close(r.position[1], rj + dt * (r.velocity[1] - uj), 1e-18));

    // The same pair receding does not collide.
    let mut r = scene(
        &[(ri, -ui, Kind::Fluid), (rj, -uj, Kind::Fluid)],
        None,
        &weightless(),
    );
    r.collide(dt);
    assert_eq!(r.velocity, vec![-ui, -uj]);
    assert_eq!(r.position, vec![ri, rj]);
}

#[test]
fn collisions_conserve_the_momentum_of_a_fluid_cloud() {
    let mut random = Random::new(11);
    let particles: Vec<_> = (0..300)
        .map(|_| {
            let p = random.vector() * 8.0 * L0;
            let u = (random.vector() - 0.5) * 2.0;
            (p, u, Kind::Fluid)
        })
        .collect();
    let mut r = scene(&particles, None, &weightless());
    let before = momentum(&r);
    let mut collided = 0;
    for _ in 0..5 {
        r.predict(1e-4, None);
        let old = r.velocity.clone();
        r.collide(1e-4);
        collided += (0..r.len()).filter(|&i| r.velocity[i] != old[i]).count();
    }
    assert!(collided > 50, "{collided}");
    let scale = r.constants.fluid_mass * r.len() as f64;
    assert!((momentum(&r) - before).length() < 1e-13 * scale);
}

/// A 6-particle blade along +x from the axle (z) at the origin, after one fluid particle
/// at index 0 that falls onto its fourth particle from 0.5 l0 above.
fn blade_and_drop(fixed: bool) -> Reference {
    let particle_mass = 700.0 * L0.powi(3);
    let rest: Vec<DVec3> = (0..6)
        .map(|k| DVec3::new(k as f64 * L0, 0.0, 0.0))
        .collect();
    let inertia = rest
        .iter()
        .map(|r| particle_mass * r.length_squared())
        .sum();
    let wheel = WheelBody {
        centre: DVec3::ZERO,
        axis: DVec3::Z,
        angle: 0.0,
        omega: 0.0,
        fixed,
        particle_mass,
        inertia,
        rest: rest.clone(),
        first: 1,
        coupling: Default::default(),
        friction_torque: 0.0,
        load_torque: 0.0,
        load_coefficient: 0.0,
    };
    let drop = (
        DVec3::new(3.0 * L0, 0.5 * L0, 0.0),
        DVec3::new(0.0, -1.0, 0.0),
        Kind::Fluid,
    );
    let mut particles = vec![drop];
    particles.extend(rest.iter().map(|&r| (r, DVec3::ZERO, Kind::Wheel)));
    scene(&particles, Some(wheel), &weightless())
}

#[test]
fn fixed_wheel_records_the_angular_impulse_and_stays_still() {
    let mut r = blade_and_drop(true);
    let dt = 1e-4;
    let u_before = r.velocity[0];
    let impulses = r.collide(dt);
    // Only the blade particle under the drop is hit, with J = -m_f du_f (action, reaction).
    let hit = 4;
    let j = impulses[hit];
    assert!(j.y < 0.0, "{j}");
    assert!(close(
        j,
        -r.constants.fluid_mass * (r.velocity[0] - u_before),
        1e-18
    ));
    assert!((0..r.len()).all(|i| i == hit || impulses[i] == DVec3::ZERO));
    let (m_f, m_w, e) = (
        r.constants.fluid_mass,
        700.0 * L0.powi(3),
        r.constants.restitution,
    );
    assert!((j.y - -(1.0 + e) * m_f * m_w / (m_f + m_w)).abs() < 1e-18);

    let positions = r.position.clone();
    r.move_wheel(&impulses, dt);
    let wheel = r.wheel.as_ref().unwrap();
    let expected = (r.position[hit] - wheel.centre).cross(j).dot(wheel.axis);
    assert!(expected < 0.0);
    assert_eq!(r.angular_impulse, expected);
    assert_eq!((wheel.omega, wheel.angle), (0.0, 0.0));
    assert_eq!(r.position, positions);
    assert!(r.velocity[1..].iter().all(|&u| u == DVec3::ZERO));
}

#[test]
fn free_wheel_turns_rigidly_by_the_angular_impulse() {
    let mut r = blade_and_drop(false);
    let dt = 1e-4;
    let (r_f, u_f) = (r.position[0], r.velocity[0]);
    let impulses = r.collide(dt);
    r.move_wheel(&impulses, dt);
    let wheel = r.wheel.clone().unwrap();
    let l = r.angular_impulse;
    assert!(l < 0.0);
    assert_eq!(wheel.omega, l / wheel.inertia);
    assert_eq!(wheel.angle, wheel.omega * dt);
    for (k, &rest) in wheel.rest.iter().enumerate() {
        let i = wheel.first + k;
        let expected = wheel.centre + wheel.rotate(rest, wheel.angle);
        assert!(close(r.position[i], expected, 1e-18));
        let rigid = wheel.omega * wheel.axis.cross(r.position[i] - wheel.centre);
        assert!(close(r.velocity[i], rigid, 1e-15));
    }
    // Angular momentum about the axle: the wheel gains what the drop loses.
    let drop = (r_f - wheel.centre).cross(r.constants.fluid_mass * (r.velocity[0] - u_f));
    assert!((wheel.inertia * wheel.omega + drop.dot(wheel.axis)).abs() < 1e-18);
}

#[test]
fn viscosity_laplacian_of_a_quadratic_shear_is_two() {
    // u_x = y^2 has Laplacian (2, 0, 0); the model is exact for it on a full lattice
    // neighbourhood, and zero on a non-fluid particle.
    let count = [7, 7, 7];
    let mut particles = lattice(count, L0);
    for p in &mut particles {
        p.1 = DVec3::new(p.0.y * p.0.y, 0.0, 0.0);
    }
    particles[0].2 = Kind::Wall;
    let r = scene(&particles, None, &weightless());
    let laplacian = r.viscosity_laplacian();
    let centre = laplacian[site(count, [3, 3, 3])];
    assert!(close(centre, DVec3::new(2.0, 0.0, 0.0), 1e-9), "{centre}");
    assert_eq!(laplacian[0], DVec3::ZERO);
}

/// A block of still water 10 l0 deep in a tank 6 x 12 x 6 l0, walls as `boundary`, under
/// the seed's scheme (on its lattice, unsqueezed).
fn still_block(boundary: Boundary) -> Scenario {
    Scenario {
        particles: Particles { spacing: L0 },
        tank: Tank {
            size: [6.0 * L0, 12.0 * L0, 6.0 * L0],
            wall_layers: 3,
            headroom: None,
            boundary,
        },
        water: vec![WaterBlock {
            min: [0.0; 3],
            max: [6.0 * L0, 10.0 * L0, 6.0 * L0],
            velocity: [0.0; 3],
        }],
        wheel: None,
        inflow: None,
        drain: None,
        physics: Physics::seed(),
        time: Time::default(),
        render: Default::default(),
        video: Default::default(),
    }
}

#[test]
fn hydrostatic_block_stays_calm() {
    let scenario = still_block(Boundary::Particles);
    let initial = InitialState::build(&scenario);
    assert_eq!(initial.count(Kind::Fluid), 360);
    let mut r = Reference::new(&initial, &scenario.physics);
    let plan = r.advance_frame(&scenario.time);
    assert!((plan.substeps as f64 * plan.dt - scenario.time.frame_interval).abs() < 1e-15);
    assert_eq!(r.steps, plan.substeps as u64);
    while r.steps < 50 {
        r.step(plan.dt);
    }
    assert!(r.position.iter().all(|p| p.is_finite()));
    assert!(r.velocity.iter().all(|u| u.is_finite()));
    assert_eq!(r.kind, initial.kind);
    let speed = r.max_fluid_speed();
    assert!(speed < 0.3, "{speed}");
    // Walls far from the water see no fluid and carry no pressure.
    let top_wall = (0..r.len())
        .filter(|&i| r.kind[i] == Kind::Wall)
        .max_by(|&a, &b| r.position[a].y.total_cmp(&r.position[b].y))
        .unwrap();
    assert_eq!(
        (r.number_density[top_wall], r.pressure[top_wall]),
        (0.0, 0.0)
    );
    assert!(r.pressure.iter().any(|&p| p > 0.0));
}

/// The still block's water on the fcc lattice with the walls as `boundary`, its number
/// density summed, and the fluid particles that do not see the free surface (deeper than
/// re under the top layer).
fn fcc_block(boundary: Boundary) -> (Reference, Vec<usize>) {
    let mut scenario = still_block(boundary);
    scenario.physics.packing = Packing::Fcc;
    let initial = InitialState::build(&scenario);
    let mut r = Reference::new(&initial, &scenario.physics);
    r.update_pressure();
    let fluid: Vec<usize> = (0..r.len()).filter(|&i| r.kind[i] == Kind::Fluid).collect();
    let top = fluid
        .iter()
        .map(|&i| r.position[i].y)
        .fold(f64::MIN, f64::max);
    let deep: Vec<usize> = fluid
        .iter()
        .copied()
        .filter(|&i| r.position[i].y < top - r.constants.re_density)
        .collect();
    assert!(deep.len() > 100, "{} deep particles", deep.len());
    (r, deep)
}

#[test]
fn fcc_water_in_fcc_walls_starts_at_its_reference_density_everywhere_below_the_surface() {
    // Water and walls are one face-centred cubic lattice, so every particle that does not
    // see the free surface has the lattice's own number density, n0 of the fcc lattice (1 %
    // below the cubic's), at the floor, the sides and the corners alike; and a uniform
    // pressure pushes none of them.
    let (mut r, deep) = fcc_block(Boundary::Particles);
    let cubic = crate::physics::Constants::new(&Physics::default(), L0).n0_density;
    let n0 = r.constants.n0_density;
    assert!(
        (n0 / cubic - 0.992).abs() < 0.001,
        "fcc n0 {n0}, cubic {cubic}"
    );
    for &i in &deep {
        let n = r.number_density[i];
        assert!((n - n0).abs() < 1e-9 * n0, "n {n} at {:?}", r.position[i]);
    }
    r.pressure.iter_mut().for_each(|p| *p = 1000.0);
    r.constants.gradient = GradientForm::Symmetric;
    let gradients = r.pressure_gradient();
    for &i in &deep {
        let g = gradients[i].pressure.length();
        assert!(g < 1e-6, "grad P {g} Pa/m at {:?}", r.position[i]);
    }
}

#[test]
fn fcc_walls_as_fields_give_the_fcc_water_its_reference_density_to_interpolation_error() {
    // The walls' field sums the fcc lattice continued through the faces and is sampled at
    // its sites, so the deep water starts at n0 exactly, as with wall particles (measured:
    // within 2e-15 of n0). Sampled at l0 / 4 from the cubic lattice's corner instead, the
    // interpolation put it up to 9.8e-3 of n0 off, a pressure of 1.4 kPa at c = 12 m/s.
    let (r, deep) = fcc_block(Boundary::Fields);
    assert_eq!(r.kind.iter().filter(|&&k| k == Kind::Wall).count(), 0);
    let n0 = r.constants.n0_density;
    let worst = deep
        .iter()
        .map(|&i| (r.number_density[i] / n0 - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "n off n0 by up to {worst} of n0");
}

#[test]
fn walls_as_fields_give_a_linear_pressure_its_exact_gradient() {
    // P = rho0 g (h - y) on the lattice: eq. 9 with the walls' extrapolated pressure gives
    // grad P = rho0 g wherever the neighbourhood is full of water or walls (not at the top).
    let scenario = still_block(Boundary::Fields);
    let initial = InitialState::build(&scenario);
    assert_eq!(initial.count(Kind::Wall), 0);
    let mut r = Reference::new(&initial, &scenario.physics);
    let c = r.constants.clone();
    let depth = 10.0 * L0;
    for i in 0..r.len() {
        r.pressure[i] = c.density * c.gravity.length() * (depth - r.position[i].y);
    }
    let gradient: Vec<DVec3> = r.pressure_gradient().iter().map(|g| g.pressure).collect();
    let expected = c.density * c.gravity;
    let mut checked = 0;
    for i in (0..r.len()).filter(|&i| r.position[i].y < depth - 2.5 * L0) {
        assert!(
            (gradient[i] - expected).length() < 1e-9 * expected.length(),
            "at {}: {} (expected {expected})",
            r.position[i] / L0,
            gradient[i]
        );
        checked += 1;
    }
    assert_eq!(checked, 6 * 6 * 8);
}

#[test]
fn a_hydrostatic_start_begins_at_the_hydrostatic_pressure() {
    // 10 l0 of water in a tank 10 l0 square, physics.hydrostatic_start: eq. 8 at t = 0 gives
    // rho g (top - y) wherever all neighbours within re_n are fluid (more than
    // re_n from the walls and the surface); on the plain lattice it gives nothing there
    // (n = n0). Next to the walls, whose lattice is not squeezed, it gives less.
    let mut errors = Vec::new();
    for squeezed in [false, true] {
        let mut scenario = still_block(Boundary::Fields);
        scenario.tank.size = [10.0 * L0, 14.0 * L0, 10.0 * L0];
        scenario.water[0].max = [10.0 * L0, 10.0 * L0, 10.0 * L0];
        scenario.physics.hydrostatic_start = squeezed;
        let initial = InitialState::build(&scenario);
        let mut r = Reference::new(&initial, &scenario.physics);
        r.update_pressure();
        let c = &r.constants;
        let (top, weight) = (10.0 * L0, c.density * c.gravity.length());
        let inside = |x: f64| x > c.re_density && x < 10.0 * L0 - c.re_density;
        let deep: Vec<usize> = (0..r.len())
            .filter(|&i| {
                let p = r.position[i];
                r.kind[i] == Kind::Fluid && inside(p.x) && inside(p.z) && inside(p.y)
            })
            .collect();
        assert_eq!(deep.len(), 64);
        let worst = deep
            .iter()
            .map(|&i| (r.pressure[i] - weight * (top - r.position[i].y)).abs())
            .fold(0.0, f64::max);
        errors.push(worst / (weight * top));
    }
    // The lattice is short by rho g (top - y) itself; the squeezed one by 0.15 % of
    // rho g top (the squeeze varies across re_n, and eq. 8 is linear only to first order).
    assert!(errors[0] > 0.6 && errors[1] < 0.003, "{errors:?}");
}

#[test]
fn the_corrected_gradient_is_exact_for_a_linear_pressure_on_a_squeezed_lattice() {
    // The block and its wall particles squeezed to 0.93 l0 in y, P = rho0 g (h - y): eq. 9
    // alone gives M grad P (its weights assume the lattice), the corrected gradient
    // (physics.gradient_correction) gives grad P wherever the neighbourhood is full.
    let mut scenario = still_block(Boundary::Particles);
    let initial = InitialState::build(&scenario);
    let squeeze = 0.93;
    let depth = 10.0 * L0 * squeeze;
    let mut errors = Vec::new();
    for correction in [false, true] {
        scenario.physics.gradient_correction = correction;
        let mut r = Reference::new(&initial, &scenario.physics);
        let c = r.constants.clone();
        for i in 0..r.len() {
            r.position[i].y *= squeeze;
            r.pressure[i] = c.density * c.gravity.length() * (depth - r.position[i].y);
        }
        let gradient = r.pressure_gradient();
        let expected = c.density * c.gravity;
        let interior = (0..r.len())
            .filter(|&i| r.kind[i] == Kind::Fluid && r.position[i].y < depth - 2.5 * L0);
        let worst = interior
            .map(|i| (gradient[i].pressure - expected).length() / expected.length())
            .fold(0.0, f64::max);
        errors.push(worst);
    }
    // 11 % off without the correction, rounding with it.
    assert!(errors[0] > 0.05 && errors[1] < 1e-9, "{errors:?}");
}

#[test]
fn shifting_moves_a_displaced_particle_back_towards_its_site() {
    // An interior particle 0.2 l0 off its lattice site along x: the shift (physics.shifting)
    // points back, along -x, and is about shifting times the offset's share of l0.
    let mut scenario = still_block(Boundary::Particles);
    scenario.physics.shifting = 0.01;
    let initial = InitialState::build(&scenario);
    let mut r = Reference::new(&initial, &scenario.physics);
    let site = DVec3::new(2.5, 4.5, 2.5) * L0;
    let i = (0..r.len())
        .find(|&i| (r.position[i] - site).length() < 1e-9)
        .expect("an interior site");
    r.position[i].x += 0.2 * L0;
    let shift = r.pressure_gradient()[i].shift;
    assert!(shift.x < 0.0, "{shift}");
    assert!(
        shift.y.abs() < 1e-12 * L0 && shift.z.abs() < 1e-12 * L0,
        "{shift}"
    );
    assert!(
        (1e-4..1e-2).contains(&(-shift.x / L0)),
        "{} l0",
        shift.x / L0
    );
}

#[test]
fn artificial_viscosity_pushes_an_approaching_pair_apart_and_leaves_a_receding_one() {
    // Two fluid particles 1.5 l0 apart on x at +-v: approaching, each gets
    // alpha c l0 d / n0 (2 v 1.5 l0) / r^2 x / r^2 w(r) against its motion, equal and
    // opposite (momentum kept); receding, nothing.
    let physics = Physics {
        artificial_viscosity: 0.1,
        ..weightless()
    };
    let (r, v) = (1.5 * L0, 0.2);
    for sign in [1.0, -1.0] {
        let u = DVec3::new(sign * v, 0.0, 0.0);
        let pair = scene(
            &[
                (DVec3::ZERO, u, Kind::Fluid),
                (DVec3::new(r, 0.0, 0.0), -u, Kind::Fluid),
            ],
            None,
            &physics,
        );
        let c = &pair.constants;
        let gradients = pair.pressure_gradient();
        let expected = if sign > 0.0 {
            0.1 * c.sound_speed * L0 * 3.0 / c.n0_gradient * (2.0 * v * r) / (r * r) / r
                * c.gradient_weight(r)
        } else {
            0.0
        };
        let closing = [gradients[0].closing, gradients[1].closing];
        assert!((closing[0].x - expected).abs() < 1e-12, "{closing:?}");
        assert_eq!(closing[0] + closing[1], DVec3::ZERO, "{closing:?}");
        assert_eq!(closing[0].y, 0.0);
    }
}

#[test]
fn the_reconstructed_viscosity_leaves_a_uniform_compression_alone_and_damps_noise() {
    // A cube of 9^3 fluid particles on the lattice. In a uniform compression, u = -k x,
    // every pair approaches and the plain viscosity pushes them all apart; the velocity
    // gradient is exact (-k I) wherever the fluid around is at least a half space, so the
    // reconstruction leaves nothing of the closing speed there. Random velocities of the
    // same size have no linear part to explain, and the reconstruction leaves most of the
    // viscosity on them.
    let cube = |velocity: &dyn Fn(DVec3) -> DVec3, reconstruction: bool| {
        let physics = Physics {
            artificial_viscosity: 0.2,
            viscosity_reconstruction: reconstruction,
            ..weightless()
        };
        let mut particles = Vec::new();
        for [i, j, k] in (0..729).map(|n| [n % 9, n / 9 % 9, n / 81]) {
            let x = (DVec3::new(i as f64, j as f64, k as f64) - 4.0) * L0;
            particles.push((x, velocity(x), Kind::Fluid));
        }
        scene(&particles, None, &physics)
    };
    let k = 10.0;
    let compression = |x: DVec3| -k * x;
    let r = cube(&compression, true);
    let grid = r.grid();
    let gradients = r.velocity_gradients(&grid);
    let centre = (0..r.len())
        .find(|&i| r.position[i].length() < 1e-12)
        .unwrap();
    let exact = glam::DMat3::from_diagonal(DVec3::splat(-k));
    assert!(
        (gradients[centre] - exact).abs_diff_eq(glam::DMat3::ZERO, 1e-9),
        "{}",
        gradients[centre]
    );
    // Over the particles whose neighbours all have a gradient (not near the cube's edges,
    // where the water around is thinner than a half space), the closing that is left,
    // against the plain viscosity's.
    let reconstructed: Vec<usize> = (0..r.len())
        .filter(|&i| {
            let mut all = gradients[i] != glam::DMat3::ZERO;
            grid.for_each_neighbour(&r.position, i, r.constants.re_gradient, |j, _, _| {
                all &= gradients[j] != glam::DMat3::ZERO;
            });
            all
        })
        .collect();
    assert!(reconstructed.len() > 200, "{}", reconstructed.len());
    let total = |r: &Reference| -> f64 {
        let g = r.pressure_gradient();
        reconstructed.iter().map(|&i| g[i].closing.length()).sum()
    };
    let plain = total(&cube(&compression, false));
    let left = total(&r) / plain;
    assert!(plain > 0.0 && left < 1e-9, "{left} of {plain}");
    let mut random = Random::new(3);
    let noise: Vec<DVec3> = (0..729).map(|_| (random.vector() - 0.5) * k * L0).collect();
    let noisy = |x: DVec3| {
        let n = ((x / L0 + 4.0).round().as_ivec3() * glam::IVec3::new(1, 9, 81)).element_sum();
        noise[n as usize]
    };
    let left = total(&cube(&noisy, true)) / total(&cube(&noisy, false));
    assert!(
        (0.5..=1.0).contains(&left),
        "{left} of the noise's viscosity left"
    );
}

#[test]
fn the_symmetric_gradient_keeps_momentum_and_the_minimum_form_does_not() {
    // A loose cluster of fluid particles, no walls, random pressures: the symmetric form's
    // pair terms cancel, so sum_i grad P_i = 0 to rounding; eq. 9 with Pmin's does not.
    let mut random = Random::new(7);
    let particles: Vec<_> = (0..60)
        .map(|_| (random.vector() * 4.0 * L0, DVec3::ZERO, Kind::Fluid))
        .collect();
    let mut totals = Vec::new();
    for gradient in [
        GradientForm::Minimum,
        GradientForm::Symmetric,
        GradientForm::Compressible,
    ] {
        let physics = Physics {
            gradient,
            // Slow sound, so that the compressible form's q = 1 + P / (rho0 c^2) reaches 2.
            sound_speed: 1.0,
            ..weightless()
        };
        let mut r = scene(&particles, None, &physics);
        for i in 0..r.len() {
            r.pressure[i] = 1000.0 * random.next();
        }
        let gradients = r.pressure_gradient();
        let total: DVec3 = gradients.iter().map(|g| g.pressure).sum();
        let largest = gradients
            .iter()
            .map(|g| g.pressure.length())
            .fold(0.0, f64::max);
        totals.push(total.length() / largest);
    }
    assert!(
        totals[0] > 0.1 && totals[1] < 1e-12 && totals[2] < 1e-12,
        "{totals:?}"
    );
}

/// Particle y and pressure at lattice height eta of a column `height` high, squeezed as
/// still water is under eq. 8: the lattice squeezed in height by q_v = exp(kappa (top -
/// y)), kappa = g / (c^2 s) with s the lattice's squeeze stiffness, so that its number
/// density gives P = rho0 c^2 s (q_v - 1) and dP / dy = -rho0 q_v g (d eta / dy = q_v).
fn squeezed_column(eta: f64, height: f64, c: &crate::physics::Constants) -> (f64, f64) {
    let stiff = c.sound_speed * c.sound_speed * c.squeeze_stiffness();
    let kappa = c.gravity.length() / stiff;
    let top = 0.3;
    let q = 1.0 + kappa * (height - eta);
    (top - q.ln() / kappa, c.density * stiff * (q - 1.0))
}

#[test]
fn the_compressible_gradient_holds_squeezed_water_still_and_the_symmetric_one_does_not() {
    // A column squeezed by its own weight at c = 5 m/s (`squeezed_column`; eq. 8's
    // q = 1 + P / (rho0 c^2) up to 1.08 at the bottom) is at rest where eq. 9 / rho0 = g.
    // The symmetric form adds the background term 2 P grad ln n (docs/METHOD.md): measured
    // up to 37 % too much in the interior, 4.6 (q - 1). The compressible form reads
    // grad P / q: measured within 2.0 % (0.2 (q - 1) + 0.4 %; the gradient's weight feels
    // the squeeze a little more than the density's).
    let slow = Physics {
        sound_speed: 5.0,
        ..Physics::default()
    };
    let c = crate::physics::Constants::new(&slow, L0);
    let (side, layers, reach) = (13, 24, 3);
    let sites: Vec<[usize; 3]> = (0..side)
        .flat_map(|x| (0..layers).flat_map(move |k| (0..side).map(move |z| [x, k, z])))
        .collect();
    let column: Vec<(f64, f64)> = sites
        .iter()
        .map(|s| squeezed_column(s[1] as f64 * L0, layers as f64 * L0, &c))
        .collect();
    let particles: Vec<_> = sites
        .iter()
        .zip(&column)
        .map(|(s, &(y, _))| {
            let at = DVec3::new(s[0] as f64 * L0, y, s[2] as f64 * L0);
            (at, DVec3::ZERO, Kind::Fluid)
        })
        .collect();
    let interior = |a: usize, n: usize| a >= reach && a + reach < n;
    let mut worst = Vec::new();
    for gradient in [GradientForm::Compressible, GradientForm::Symmetric] {
        let mut r = scene(
            &particles,
            None,
            &Physics {
                gradient,
                ..slow.clone()
            },
        );
        for (i, &(_, p)) in column.iter().enumerate() {
            r.pressure[i] = p;
        }
        let gradients = r.pressure_gradient();
        let weight = c.density * c.gravity.length();
        let off = sites
            .iter()
            .zip(&gradients)
            .filter(|(s, _)| interior(s[0], side) && interior(s[1], layers) && interior(s[2], side))
            .map(|(_, g)| (-g.pressure.y / weight - 1.0).abs())
            .fold(0.0, f64::max);
        worst.push(off);
    }
    assert!(worst[0] < 0.025 && worst[1] > 0.3, "{worst:?}");
}

#[test]
fn particle_leaving_the_domain_becomes_inactive() {
    let leaving = (
        DVec3::new(1.0 - 0.1 * L0, 0.0, 0.0),
        DVec3::new(2.0, 0.0, 0.0),
    );
    let staying = (DVec3::new(0.5, 0.0, 0.0), DVec3::new(2.0, 0.0, 0.0));
    let mut r = scene(
        &[
            (leaving.0, leaving.1, Kind::Fluid),
            (staying.0, staying.1, Kind::Fluid),
        ],
        None,
        &weightless(),
    );
    r.step(1e-3);
    assert_eq!(r.kind, vec![Kind::Inactive, Kind::Fluid]);
    assert_eq!(r.velocity[0], DVec3::ZERO);
    let parked = r.position[0];
    r.step(1e-3);
    assert_eq!(r.position[0], parked);
    assert_eq!(r.max_fluid_speed(), 2.0);
}
