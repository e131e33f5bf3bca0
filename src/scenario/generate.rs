//! Particle generation: water blocks, the wheel, the inflow's pool and the tank's walls (as
//! particles, or as fields), on a simple cubic lattice.

use super::{Axis, BladeTip, Boundary, Packing, Scenario, WheelShape};
use crate::particle::Kind;
use crate::physics::Constants;
use crate::walls::{TankLattice, WallField};
use crate::wheel::WheelBody;
use glam::DVec3;
use std::f64::consts::TAU;
use std::sync::Arc;

/// The inflow's outlet as a lattice: layer particle k sits at
/// `origin + (k % columns) across + (k / columns) along`, and a layer leaves every `period`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InflowBody {
    pub origin: DVec3,
    /// Steps across the outlet between the layer's grid points: l0 on the cubic lattice,
    /// half the fcc cube's side (0.79 l0) on fcc.
    pub across: DVec3,
    pub along: DVec3,
    pub columns: u32,
    pub rows: u32,
    /// fcc: a layer holds the grid points (c, r) with c + r + the layer's index even, a
    /// (100) plane of the lattice, the next layer the others.
    pub checkerboard: bool,
    /// Particles per layer (at most, on fcc with both counts odd).
    pub layer: u32,
    pub velocity: DVec3,
    pub start: f64,
    /// The layers' spacing over |velocity| (s).
    pub period: f64,
    /// Height of the outlet's centre (m), for the hydraulic power rho g Q H.
    pub height: f64,
}

impl InflowBody {
    /// The outlet's lattice for water packed as `packing`: layers one layer spacing of the
    /// lattice apart (l0, or 0.79 l0 on fcc), so that the emitted water has the
    /// lattice's number density n0 and a free jet no pressure.
    pub fn new(spec: &super::Inflow, l0: f64, packing: Packing) -> InflowBody {
        let velocity = DVec3::from(spec.velocity);
        let direction = velocity.normalize_or_zero();
        let across = {
            let a = direction.cross(DVec3::Z);
            if a.length() > 1e-6 {
                a.normalize()
            } else {
                DVec3::X
            }
        };
        let along = direction.cross(across);
        let step = 2.0 * packing.half_layer() * l0;
        let count = |size: f64| ((size / step).round() as u32).max(1);
        let (columns, rows) = (count(spec.size[0]), count(spec.size[1]));
        let checkerboard = packing == Packing::Fcc;
        // Each pair of rows of the checkerboard holds `columns` points.
        let layer = if checkerboard {
            columns * rows.div_ceil(2)
        } else {
            columns * rows
        };
        let centre = DVec3::from(spec.centre);
        let origin = centre
            - 0.5 * (columns - 1) as f64 * step * across
            - 0.5 * (rows - 1) as f64 * step * along;
        InflowBody {
            origin,
            across: step * across,
            along: step * along,
            columns,
            rows,
            checkerboard,
            layer,
            velocity,
            start: spec.start,
            period: step / velocity.length(),
            height: centre.y,
        }
    }

    /// The box (min, max) of the outlet's lattice, where the layers appear.
    pub fn outlet(&self) -> (DVec3, DVec3) {
        let far = self.origin
            + (self.columns - 1) as f64 * self.across
            + (self.rows - 1) as f64 * self.along;
        (self.origin.min(far), self.origin.max(far))
    }

    /// Particles held for the inflow: `spec.pool`, by default 4 s of flow.
    pub fn pool(&self, spec: &super::Inflow) -> u32 {
        spec.pool
            .unwrap_or_else(|| (4.0 / self.period).ceil() as u32 * self.layer)
    }
}

/// Every particle of a scenario at time zero. Order: fluid, wheel, the inflow's pool, wall.
#[derive(Debug, Clone)]
pub struct InitialState {
    pub spacing: f64,
    pub position: Vec<DVec3>,
    pub velocity: Vec<DVec3>,
    pub kind: Vec<Kind>,
    pub wheel: Option<WheelBody>,
    pub inflow: Option<InflowBody>,
    /// Fluid entering this box (min, max) returns to the inflow's pool.
    pub drain: Option<(DVec3, DVec3)>,
    /// Particles outside [domain_min, domain_max] have escaped and become inactive.
    pub domain_min: DVec3,
    pub domain_max: DVec3,
    /// The tank's inner size after rounding to whole spacings.
    pub tank_size: DVec3,
    /// The tank's lattice, inner size and wall layers.
    pub tank: TankLattice,
    /// With `tank.boundary = "fields"`: what the walls give a particle, sampled for the
    /// scenario's physics (`walls::WallField`); the walls are then no particles.
    pub wall_field: Option<Arc<WallField>>,
}

/// About how many moving (fluid and wheel) and wall particles `InitialState::build` makes,
/// without making them: to refuse a scene too large for the device before allocating it.
pub fn estimate_counts(s: &Scenario) -> (u64, u64) {
    let l0 = s.particles.spacing;
    let n = s.tank.size.map(|x| (x / l0).round().max(1.0));
    let fluid: f64 = s
        .water
        .iter()
        .map(|b| {
            (0..3)
                .map(|a| ((b.max[a] - b.min[a]) / l0).ceil())
                .product::<f64>()
        })
        .sum();
    let wheel = s.wheel.as_ref().map_or(0.0, |w| {
        (w.blades * w.blade_width) as f64
            * (w.blade_thickness as f64 * w.site_radii(l0).count() as f64
                + w.lip.unsigned_abs() as f64)
    });
    let layers = s.tank.wall_layers as f64;
    let outer = (n[0] + 2.0 * layers) * (n[1] + layers) * (n[2] + 2.0 * layers);
    let walls = match s.tank.boundary {
        Boundary::Fields => 0.0,
        Boundary::Particles => (outer - n[0] * n[1] * n[2]).max(0.0),
    };
    let pool = s.inflow.as_ref().map_or(0.0, |spec| {
        InflowBody::new(spec, l0, s.physics.packing).pool(spec) as f64
    });
    ((fluid + wheel + pool) as u64, walls as u64)
}

impl InitialState {
    /// The inflow's head (m) above the wheel's lowest point at rest, and its speed (m/s):
    /// its hydraulic power is rho Q (g H + v^2 / 2).
    pub fn inflow_head(&self) -> Option<(f64, f64)> {
        let (inflow, wheel) = (self.inflow?, self.wheel.as_ref()?);
        let lowest = wheel.rest.iter().map(|r| r.y).fold(0.0, f64::min);
        Some((
            inflow.height - (wheel.centre.y + lowest),
            inflow.velocity.length(),
        ))
    }

    /// Inactive particles held for the inflow at the start (0 without one).
    pub fn pool(&self) -> usize {
        self.inflow.map_or(0, |_| self.count(Kind::Inactive))
    }

    pub fn count(&self, kind: Kind) -> usize {
        self.kind.iter().filter(|&&k| k == kind).count()
    }

    /// The particles of `s` in their order, the wheel and inflow bodies and the domain.
    pub fn build(s: &Scenario) -> InitialState {
        let l0 = s.particles.spacing;
        let interior = s.physics.packing.interior(s.tank.size, l0);
        let tank_size = interior * l0;
        let outer = s.tank.wall_layers as f64 * l0;
        let headroom = s.tank.headroom.unwrap_or(0.5 * tank_size.y);
        let tank = TankLattice {
            packing: s.physics.packing,
            interior,
            layers: s.tank.wall_layers as i64,
        };
        let mut state = InitialState {
            spacing: l0,
            position: Vec::new(),
            velocity: Vec::new(),
            kind: Vec::new(),
            wheel: None,
            inflow: None,
            drain: s
                .drain
                .as_ref()
                .map(|d| (DVec3::from(d.min), DVec3::from(d.max))),
            domain_min: DVec3::splat(-outer - l0),
            domain_max: tank_size + DVec3::new(outer + l0, headroom, outer + l0),
            tank_size,
            tank,
            wall_field: None,
        };
        let wheel = s.wheel.as_ref().map(|spec| wheel_body(spec, l0));
        let wheel_sites: Vec<DVec3> = wheel
            .iter()
            .flat_map(|body| body.rest.iter().map(|&r| r + body.centre))
            .collect();
        state.add_water(s, interior, &wheel_sites);
        if s.physics.hydrostatic_start {
            state.squeeze_to_hydrostatic(s);
        }
        state.wheel = wheel.map(|body| state.add_wheel(body, &wheel_sites));
        state.inflow = s.inflow.as_ref().map(|spec| state.add_pool(spec));
        match s.tank.boundary {
            Boundary::Particles => state.add_walls(),
            Boundary::Fields => {
                let constants = Constants::new(&s.physics, l0);
                state.wall_field = Some(Arc::new(WallField::new(&tank, &constants)));
            }
        }
        state
    }

    /// The wall field for a method with these constants: the one built for the scenario's
    /// physics if they agree on everything the field depends on, else a new one.
    pub fn wall_field_for(&self, constants: &Constants) -> Option<Arc<WallField>> {
        let field = self.wall_field.as_ref()?;
        Some(if field.built_for(constants) {
            Arc::clone(field)
        } else {
            Arc::new(WallField::new(&self.tank, constants))
        })
    }

    /// One more particle, in every array.
    fn push(&mut self, position: DVec3, velocity: DVec3, kind: Kind) {
        self.position.push(position);
        self.velocity.push(velocity);
        self.kind.push(kind);
    }

    /// Fluid on the sites of the packing's lattice in the tank's interior (l0) that lie inside a
    /// water block, with its velocity, except within 0.9 l0 of a wheel particle.
    fn add_water(&mut self, s: &Scenario, interior: DVec3, wheel_sites: &[DVec3]) {
        let l0 = self.spacing;
        let clearance2 = (0.9 * l0).powi(2);
        for site in s.physics.packing.sites_in(DVec3::ZERO, interior) {
            let p = site * l0;
            let Some(block) = s
                .water
                .iter()
                .find(|b| (0..3).all(|a| p[a] >= b.min[a] && p[a] <= b.max[a]))
            else {
                continue;
            };
            if wheel_sites
                .iter()
                .any(|w| w.distance_squared(p) < clearance2)
            {
                continue;
            }
            self.push(p, DVec3::from(block.velocity), Kind::Fluid);
        }
    }

    /// Fluid of the blocks that stand on the floor moved down so that each layer's spacing
    /// in height is l0 (1 - eps(y)), eps = g (top - y) / (c^2 k) with k the lattice's
    /// `squeeze_stiffness`: eq. 8 then gives rho g (top - y), the hydrostatic pressure.
    /// The bottom layer stays half a layer above the floor (l0 / 2 on the cubic lattice);
    /// integrating the spacing from there, y' = y - a (top (y - y0) - (y^2 - y0^2) / 2),
    /// a = g / (c^2 k).
    fn squeeze_to_hydrostatic(&mut self, s: &Scenario) {
        let l0 = self.spacing;
        let constants = Constants::new(&s.physics, l0);
        let a = constants.gravity.length()
            / (constants.sound_speed.powi(2) * constants.squeeze_stiffness());
        let half_layer = s.physics.packing.half_layer() * l0;
        let y0 = half_layer;
        let block_of = |p: DVec3| {
            s.water.iter().position(|b| {
                b.min[1] <= y0 && (0..3).all(|k| p[k] >= b.min[k] && p[k] <= b.max[k])
            })
        };
        let fluid: Vec<usize> = (0..self.position.len())
            .filter(|&i| self.kind[i] == Kind::Fluid)
            .collect();
        let mut top = vec![f64::NEG_INFINITY; s.water.len()];
        for &i in &fluid {
            if let Some(b) = block_of(self.position[i]) {
                top[b] = top[b].max(self.position[i].y + half_layer);
            }
        }
        for &i in &fluid {
            if let Some(b) = block_of(self.position[i]) {
                let y = self.position[i].y;
                self.position[i].y -= a * (top[b] * (y - y0) - 0.5 * (y * y - y0 * y0));
            }
        }
    }

    /// The wheel's particles at `sites`, moving as omega a x (r - c) (eq. 10), from index
    /// `body.first` on.
    fn add_wheel(&mut self, mut body: WheelBody, sites: &[DVec3]) -> WheelBody {
        body.first = self.position.len();
        for &p in sites {
            self.push(
                p,
                body.axis.cross(p - body.centre) * body.omega,
                Kind::Wheel,
            );
        }
        body
    }

    /// The inflow's pool: inactive particles at rest at the outlet's centre.
    fn add_pool(&mut self, spec: &super::Inflow) -> InflowBody {
        let body = InflowBody::new(spec, self.spacing, self.tank.packing);
        for _ in 0..body.pool(spec) {
            self.push(DVec3::from(spec.centre), DVec3::ZERO, Kind::Inactive);
        }
        body
    }

    /// A wall particle on every site of the tank's wall lattice, the floor and the four
    /// sides: the water's lattice continued through the faces.
    fn add_walls(&mut self) {
        let l0 = self.spacing;
        for site in self.tank.sites() {
            self.push(site * l0, DVec3::ZERO, Kind::Wall);
        }
    }
}

/// The wheel at rest at angle 0: its particles, mass m = density l0^3 each and
/// I = sum m r^2 about the axle (eq. 11).
fn wheel_body(spec: &super::WheelSpec, l0: f64) -> WheelBody {
    let rest = wheel_particles(spec, l0);
    let axis = spec.axis().unit();
    let particle_mass = spec.density * l0.powi(3);
    let inertia = rest
        .iter()
        .map(|r| particle_mass * (*r - axis * axis.dot(*r)).length_squared())
        .sum();
    WheelBody {
        centre: DVec3::from(spec.centre),
        axis,
        angle: 0.0,
        // A fixed wheel is held still, whatever its initial omega.
        omega: if spec.fixed { 0.0 } else { spec.omega },
        fixed: spec.fixed,
        particle_mass,
        inertia,
        rest,
        first: 0,
        coupling: spec.coupling,
        friction_torque: spec.friction_torque,
        load_torque: spec.load_torque,
        load_coefficient: spec.load_coefficient,
    }
}

/// Two unit vectors spanning the plane normal to the axle, with e1 x e2 = axle.
fn plane_basis(axis: Axis) -> (DVec3, DVec3) {
    match axis {
        Axis::X => (DVec3::Y, DVec3::Z),
        Axis::Y => (DVec3::Z, DVec3::X),
        Axis::Z => (DVec3::X, DVec3::Y),
    }
}

/// The wheel's blades at angle 0: the axle, and each blade's radial and across directions
/// (with the axle, the blade's frame), the sites running from the axle to the tip.
struct Blades {
    axis: DVec3,
    /// The radii of the sites along each blade (`WheelSpec::site_radii`).
    radii: Vec<f64>,
    frames: Vec<(DVec3, DVec3)>,
}

impl Blades {
    fn of(spec: &super::WheelSpec, l0: f64) -> Blades {
        let axis = spec.axis().unit();
        let (e1, e2) = plane_basis(spec.axis());
        let phase = match spec.shape {
            WheelShape::Cross => 0.0,
            WheelShape::X => TAU / (2.0 * spec.blades as f64),
        };
        let frames = (0..spec.blades)
            .map(|blade| {
                let theta = phase + TAU * blade as f64 / spec.blades as f64;
                let radial = e1 * theta.cos() + e2 * theta.sin();
                (radial, axis.cross(radial))
            })
            .collect();
        Blades {
            axis,
            radii: spec.site_radii(l0).collect(),
            frames,
        }
    }

    /// The radius of the outermost sites, where the lips stand.
    fn tip(&self) -> f64 {
        self.radii.last().copied().unwrap_or(0.0)
    }
}

/// Rest offsets of the wheel's particles from its centre: one row of particles per blade
/// (radially from the axle to the tip), `blade_width` along the axle and `blade_thickness`
/// across. Under `tip = "site"` the rows meet at the axle, which is the axis of rotation
/// (seed sec. 4), and a site already taken is kept once; under `"face"` a blade leaves out
/// the sites that lie inside an earlier blade's solid.
pub(super) fn wheel_particles(spec: &super::WheelSpec, l0: f64) -> Vec<DVec3> {
    let blades = Blades::of(spec, l0);
    let centred = |i: u32, count: u32| (i as f64 - 0.5 * (count as f64 - 1.0)) * l0;
    let half_thickness = 0.5 * spec.blade_thickness as f64 * l0;
    let reach = spec.reach(l0);
    let margin = 1e-6 * l0;
    let mut offsets: Vec<DVec3> = Vec::new();
    for (b, &(radial, across)) in blades.frames.iter().enumerate() {
        let taken = |p: DVec3, offsets: &[DVec3]| match spec.tip {
            BladeTip::Site => offsets
                .iter()
                .any(|q| q.distance_squared(p) <= 0.25 * l0 * l0),
            BladeTip::Face => blades.frames[..b].iter().any(|&(r, a)| {
                (margin..reach - margin).contains(&r.dot(p))
                    && a.dot(p).abs() < half_thickness - margin
            }),
        };
        for &along in &blades.radii {
            for t in 0..spec.blade_thickness {
                for w in 0..spec.blade_width {
                    let p = radial * along
                        + across * centred(t, spec.blade_thickness)
                        + blades.axis * centred(w, spec.blade_width);
                    if !taken(p, &offsets) {
                        offsets.push(p);
                    }
                }
            }
        }
        // The bucket's lip: a row across the blade's tip, out from its face.
        let face = 0.5 * (spec.blade_thickness as f64 - 1.0) * l0;
        let side = spec.lip.signum() as f64;
        for j in 1..=spec.lip.unsigned_abs() {
            for w in 0..spec.blade_width {
                offsets.push(
                    radial * blades.tip()
                        + across * side * (face + j as f64 * l0)
                        + blades.axis * centred(w, spec.blade_width),
                );
            }
        }
    }
    offsets
}

/// A box of the wheel's solid at angle 0, relative to its centre: the cells (cubes of side
/// l0 about each site) of one blade's or one lip's particles. The surface style draws the
/// wheel as these.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelBlock {
    pub centre: DVec3,
    /// Half its edges: three orthogonal vectors, radial, across the blade, along the axle.
    pub half_edges: [DVec3; 3],
}

/// The wheel's blocks: a blade, then its lip (if it has one), for every blade.
pub fn wheel_blocks(spec: &super::WheelSpec, l0: f64) -> Vec<WheelBlock> {
    let blades = Blades::of(spec, l0);
    let (hub, tip) = (blades.radii.first().copied().unwrap_or(0.0), blades.tip());
    let thickness = spec.blade_thickness as f64 * l0;
    let width = 0.5 * spec.blade_width as f64 * l0 * blades.axis;
    let mut blocks = Vec::new();
    for (radial, across) in blades.frames {
        blocks.push(WheelBlock {
            centre: radial * 0.5 * (tip + hub),
            half_edges: [
                radial * 0.5 * (tip - hub + l0),
                across * 0.5 * thickness,
                width,
            ],
        });
        let lip = spec.lip.unsigned_abs() as f64 * l0;
        if lip > 0.0 {
            let out = across * spec.lip.signum() as f64;
            blocks.push(WheelBlock {
                centre: radial * tip + out * 0.5 * (thickness + lip),
                half_edges: [radial * 0.5 * l0, out * 0.5 * lip, width],
            });
        }
    }
    blocks
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{BladeTip, Coupling, WheelSpec};

    fn spec(lip: i32) -> WheelSpec {
        WheelSpec {
            shape: WheelShape::Cross,
            axis: None,
            centre: [0.0; 3],
            radius: 0.04,
            tip: BladeTip::Site,
            blades: 4,
            blade_width: 3,
            blade_thickness: 1,
            lip,
            density: 500.0,
            omega: 0.0,
            fixed: false,
            coupling: Coupling::Impulse,
            friction_torque: 0.0,
            load_torque: 0.0,
            load_coefficient: 0.0,
        }
    }

    #[test]
    fn a_lip_stands_across_each_blade_tip() {
        let l0 = 0.01;
        let plain = wheel_particles(&spec(0), l0);
        // Four blades of 4 radial sites beyond the shared axle row, 3 wide.
        assert_eq!(plain.len(), 3 * (1 + 4 * 4));
        let lipped = wheel_particles(&spec(2), l0);
        assert_eq!(lipped.len(), plain.len() + 4 * 2 * 3);
        // The +x blade's lip rises from its tip towards +y, the way omega > 0 moves it.
        let lip_of = |particles: &[DVec3], side: f64| {
            particles
                .iter()
                .filter(|p| (p.x - 0.04).abs() < 1e-9 && side * p.y > 0.5 * l0)
                .count()
        };
        assert_eq!(lip_of(&lipped, 1.0), 6);
        assert_eq!(lip_of(&lipped, -1.0), 0);
        let opposite = wheel_particles(&spec(-2), l0);
        assert_eq!(lip_of(&opposite, -1.0), 6);
    }

    /// The blocks are the particles' cells: every particle's cube lies in a block, and each
    /// block's corner cubes are particles'.
    #[test]
    fn the_wheel_blocks_hold_exactly_its_particles_cells() {
        let l0 = 0.01;
        for (shape, thickness, lip, tip) in [
            (WheelShape::Cross, 1, 2, BladeTip::Site),
            (WheelShape::X, 3, -1, BladeTip::Site),
            (WheelShape::Cross, 2, 1, BladeTip::Face),
        ] {
            let mut s = spec(lip);
            s.shape = shape;
            s.blade_thickness = thickness;
            s.tip = tip;
            let particles = wheel_particles(&s, l0);
            let blocks = wheel_blocks(&s, l0);
            assert_eq!(blocks.len(), 8);
            // The offset of p from the block's centre along each half edge, in l0.
            let along = |b: &WheelBlock, p: DVec3| {
                b.half_edges
                    .map(|h| ((p - b.centre).dot(h) / h.length() / l0, h.length() / l0))
            };
            for p in &particles {
                let inside = blocks.iter().any(|b| {
                    along(b, *p)
                        .iter()
                        .all(|(x, half)| x.abs() <= half - 0.5 + 1e-9)
                });
                assert!(inside, "{shape:?}: the particle at {p} is in no block");
            }
            for b in &blocks {
                for corner in 0..8 {
                    let c = (0..3).fold(b.centre, |c, i| {
                        let h = b.half_edges[i];
                        let sign = if corner >> i & 1 == 1 { 1.0 } else { -1.0 };
                        c + sign * (h - 0.5 * l0 * h.normalize())
                    });
                    let nearest = particles.iter().map(|p| p.distance(c)).fold(1.0, f64::min);
                    assert!(
                        nearest < 1e-9,
                        "{shape:?}: the corner cell at {c} has no particle"
                    );
                }
            }
        }
    }

    /// Under `tip = "face"` the cross wheel is the same solid at every spacing: two bars
    /// 2R long and t thick crossing at the axle. Its particles' mass is the solid's, and
    /// their moment of inertia the solid's less each cell's own, m l0^2 / 6.
    #[test]
    fn a_wheel_whose_radius_is_its_face_has_the_same_mass_and_inertia_at_every_spacing() {
        let (radius, thickness, width): (f64, f64, f64) = (0.04, 0.02, 0.03);
        for l0 in [0.01f64, 0.005, 0.0025] {
            let mut s = spec(0);
            s.tip = BladeTip::Face;
            s.blade_thickness = (thickness / l0).round() as u32;
            s.blade_width = (width / l0).round() as u32;
            let body = wheel_body(&s, l0);
            let mass = body.particle_mass * body.rest.len() as f64;
            let solid = s.density * width * (4.0 * radius * thickness - thickness * thickness);
            assert!(
                (mass / solid - 1.0).abs() < 1e-9,
                "l0 {l0}: mass {mass}, solid {solid}"
            );
            let bar = s.density * width * 2.0 * radius * thickness;
            let hub = s.density * width * thickness * thickness;
            let solid_inertia = 2.0 * bar * (4.0 * radius * radius + thickness * thickness) / 12.0
                - hub * 2.0 * thickness * thickness / 12.0;
            let inertia = body.inertia + mass * l0 * l0 / 6.0;
            assert!(
                (inertia / solid_inertia - 1.0).abs() < 1e-9,
                "l0 {l0}: inertia {inertia}, solid {solid_inertia}"
            );
        }
        // The seed's wheel has a site on the axle and its outermost at the radius, so it
        // reaches half a spacing further: a blade of 5 cells where the solid holds 4.
        let site = wheel_particles(&spec(0), 0.01);
        let tip = site.iter().map(|r| r.x).fold(0.0, f64::max);
        assert!((tip - 0.04).abs() < 1e-12 && site.len() == 3 * (1 + 4 * 4));
    }
}
