//! The scenario file: tank, water, wheel, physics, time, render and video settings.
//!
//! Every length given "in l0" is a multiple of the particle spacing `particles.spacing`.
//! Defaults are the seed's (`../shared/seed`, see `docs/METHOD.md`).

mod generate;
mod load;
mod packing;
mod shipped;
pub mod wheel_scale;

pub use crate::wheel::Coupling;
pub use generate::{estimate_counts, wheel_blocks, InflowBody, InitialState, WheelBlock};
pub use load::{
    load, locate_key, parse, resolve, resolve_path, shipped_names, Location, ScenarioError, Source,
};
pub use packing::Packing;
pub use shipped::{shipped, Shipped, SHIPPED};

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub particles: Particles,
    pub tank: Tank,
    #[serde(default)]
    pub water: Vec<WaterBlock>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheel: Option<WheelSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inflow: Option<Inflow>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drain: Option<Drain>,
    #[serde(default)]
    pub physics: Physics,
    #[serde(default)]
    pub time: Time,
    #[serde(default)]
    pub render: Render,
    #[serde(default)]
    pub video: Video,
}

impl Scenario {
    /// What holds the water's weight where the file does not say (`physics.wall_weight`):
    /// the floor alone in a scene whose wheel feels the water's pressure, under
    /// `method = "stabilized"` and wherever the floor can (walls as fields, gravity, a
    /// symmetric gradient), which makes the static torque true to rho g V (docs/ACCURACY.md,
    /// stop 39); elsewhere the side walls share it, as wall particles do, which costs less
    /// and changes nothing else measured (stop 40).
    pub fn default_wall_weight(&self) -> WallWeight {
        let pressure_wheel = self
            .wheel
            .as_ref()
            .is_some_and(|w| w.coupling == Coupling::ImpulsePressure);
        if pressure_wheel
            && self.physics.method == Method::Stabilized
            && self.floor_weight_refusal().is_none()
        {
            WallWeight::Floor
        } else {
            WallWeight::Shared
        }
    }

    /// Why the floor cannot hold the weight alone in this scene, as (message, fix), if it
    /// cannot: it needs walls that are fields, gravity, and a symmetric gradient, whose pair
    /// terms the vertical supports keep equal and opposite.
    pub fn floor_weight_refusal(&self) -> Option<(&'static str, &'static str)> {
        if self.tank.boundary != Boundary::Fields {
            return Some((
                "wall_weight = \"floor\" shapes the walls' fields; wall particles always share \
                 the weight",
                "drop tank.boundary = \"particles\", or drop wall_weight",
            ));
        }
        if self.physics.gravity == [0.0; 3] {
            return Some((
                "wall_weight = \"floor\" leaves the weight to the floor, and without gravity \
                 there is none",
                "drop wall_weight, or give physics.gravity",
            ));
        }
        if self.physics.gradient == GradientForm::Minimum {
            return Some((
                "wall_weight = \"floor\" needs a symmetric gradient (its pair terms stay equal \
                 and opposite)",
                "set gradient = \"symmetric\" (the default, which method = \"seed\" turns off) \
                 or \"compressible\", or drop wall_weight",
            ));
        }
        None
    }
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Particles {
    /// Initial particle spacing l0 (m).
    pub spacing: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Tank {
    /// Inner size (m) along x, y (up), z; the inner corner is at the origin.
    pub size: [f64; 3],
    /// Layers of wall particles on the floor and the four sides (the top is open).
    #[serde(default = "default_wall_layers")]
    pub wall_layers: u32,
    /// Free space above the tank's rim (m) before a particle counts as escaped.
    #[serde(default)]
    pub headroom: Option<f64>,
    /// How the walls act on the water: as fields of position sampled from the wall lattice
    /// (no wall particles), or as the seed's layers of wall particles.
    #[serde(default)]
    pub boundary: Boundary,
}

#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Boundary {
    /// The walls' number density, pressure gradient and collisions as functions of a
    /// particle's position (`walls/`): the steps carry only the water and the wheel.
    #[default]
    Fields,
    /// `wall_layers` layers of wall particles, as the seed.
    Particles,
}

fn default_wall_layers() -> u32 {
    3
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WaterBlock {
    /// Lower corner (m).
    pub min: [f64; 3],
    /// Upper corner (m).
    pub max: [f64; 3],
    /// Initial velocity (m/s).
    #[serde(default)]
    pub velocity: [f64; 3],
}

/// A nozzle that emits water at a steady rate: a layer of particles on the l0 lattice of its
/// outlet each time the last layer has moved l0, taken from a pool of inactive particles
/// held for it from the start (docs/WHEEL.md).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Inflow {
    /// Centre of the outlet (m).
    pub centre: [f64; 3],
    /// Velocity of the emitted water (m/s); the outlet lies across it.
    pub velocity: [f64; 3],
    /// The outlet's width (m) across the velocity in the x-y plane, and its depth: along z
    /// for a velocity in the x-y plane.
    pub size: [f64; 2],
    /// When the flow starts (s).
    #[serde(default)]
    pub start: f64,
    /// Particles held for the inflow (default: 4 s of flow). Fluid that reaches the drain
    /// returns to the pool, and so does fluid that leaves the domain.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pool: Option<u32>,
}

/// A box (m) where fluid particles leave the water and return to the inflow's pool.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Drain {
    pub min: [f64; 3],
    pub max: [f64; 3],
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum WheelShape {
    /// Blades at 0, 90, 180, 270 degrees ("十字型").
    Cross,
    /// Blades turned by half a blade pitch, 45 degrees for four ("X 型").
    X,
}

/// `wheel.tip`: what `wheel.radius` measures.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum BladeTip {
    /// The radius is the outermost particles' centres: a row of particles on the axle and
    /// `radius / l0` beyond it along each blade (seed sec. 4), so the solid reaches
    /// radius + l0 / 2, a length that changes with the spacing.
    #[default]
    Site,
    /// The radius is the blades' solid ends: `radius / l0` particles along each blade, the
    /// first half a spacing from the axle, so the wheel is the same at every spacing.
    Face,
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }

    /// The unit vector along the axis.
    pub fn unit(self) -> glam::DVec3 {
        let mut v = glam::DVec3::ZERO;
        v[self.index()] = 1.0;
        v
    }
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WheelSpec {
    pub shape: WheelShape,
    /// The axle's direction; by default z for a cross wheel and y for an X wheel (seed sec. 4).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axis: Option<Axis>,
    /// A point on the axle (m).
    pub centre: [f64; 3],
    /// Blade tip radius (m).
    pub radius: f64,
    /// Where the radius ends: at the outermost particles' centres (the seed's wheel, whose
    /// solid then reaches half a spacing further) or at the blades' solid ends.
    #[serde(default)]
    pub tip: BladeTip,
    #[serde(default = "default_blades")]
    pub blades: u32,
    /// Blade width along the axle, in particles.
    pub blade_width: u32,
    /// Blade thickness, in particles.
    #[serde(default = "default_blade_thickness")]
    pub blade_thickness: u32,
    /// Buckets: a lip of this many particles across each blade at its tip, on the side a
    /// blade moves towards when omega > 0 (negative: the other side). A wheel turning with
    /// omega < 0 then holds water behind its blades, as an overshot wheel does.
    #[serde(default)]
    pub lip: i32,
    /// Density of the wheel's material (kg/m^3): each wheel particle has mass density * l0^3.
    #[serde(default = "default_wheel_density")]
    pub density: f64,
    /// Initial angular velocity about the axle (rad/s, right-handed).
    #[serde(default)]
    pub omega: f64,
    /// Hold the wheel still (it still records the torque it receives).
    #[serde(default)]
    pub fixed: bool,
    /// What turns the wheel: the collision impulses alone (the seed) or also the pressure of
    /// the water on its particles.
    #[serde(default)]
    pub coupling: Coupling,
    /// Bearing friction (N m), opposing the rotation.
    #[serde(default)]
    pub friction_torque: f64,
    /// A constant load torque (N m), opposing the rotation; its power is the shaft power.
    #[serde(default)]
    pub load_torque: f64,
    /// A load proportional to omega, like a generator (N m s).
    #[serde(default)]
    pub load_coefficient: f64,
}

impl WheelSpec {
    /// The radii of the particles along each blade at spacing l0, from the axle out.
    pub fn site_radii(&self, l0: f64) -> impl Iterator<Item = f64> {
        let spacings = (self.radius / l0).round() as i64;
        let (first, count) = match self.tip {
            BladeTip::Site => (0.0, spacings + 1),
            BladeTip::Face => (0.5 * l0, spacings),
        };
        (0..count).map(move |k| first + k as f64 * l0)
    }

    /// How far the blades' solid reaches from the axle at spacing l0.
    pub fn reach(&self, l0: f64) -> f64 {
        match self.tip {
            BladeTip::Site => self.radius + 0.5 * l0,
            BladeTip::Face => self.radius,
        }
    }

    pub fn axis(&self) -> Axis {
        self.axis.unwrap_or(match self.shape {
            WheelShape::Cross => Axis::Z,
            WheelShape::X => Axis::Y,
        })
    }
}

fn default_blades() -> u32 {
    4
}
fn default_blade_thickness() -> u32 {
    1
}
fn default_wheel_density() -> f64 {
    1000.0
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum DensityWeight {
    /// w(r) = re/r + r/re - 2 (seed eq. 3).
    Smooth,
    /// w(r) = re/r - 1, the gradient's weight (seed eq. 2), used for everything.
    Standard,
}

/// A named set of the method's options (`physics.method`); an option the scenario or a
/// `--set` gives itself wins over the preset.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// The seed's scheme: the options of `SEED` (`Physics::seed`).
    Seed,
    /// The default, issue 11's stabilized scheme: the symmetric gradient, artificial
    /// viscosity 0.2 and the hydrostatic start (`Physics::default`, docs/ACCURACY.md).
    Stabilized,
}

/// The options `method = "seed"` sets, as (key in `[physics]`, TOML value): those where
/// the default differs from the seed's scheme.
pub const SEED: [(&str, &str); 3] = [
    ("gradient", "\"minimum\""),
    ("artificial_viscosity", "0.0"),
    ("hydrostatic_start", "false"),
];

/// What holds the water's weight where the walls are fields (`physics.wall_weight`).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum WallWeight {
    /// The wall sites stand in for the water beyond the walls in every direction, the side
    /// walls' too: near a side wall they carry part of the weight of the water beside them,
    /// as the seed's wall particles do.
    #[default]
    Shared,
    /// Only the floor's sites take the water's hydrostatic head; the side walls push along
    /// their normal alone, and near them the water's own vertical pressure gradient counts
    /// for the part of the neighbourhood the walls hold (docs/METHOD.md, "Who holds the
    /// weight").
    Floor,
}

/// The pressure gradient's form (eq. 9).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum GradientForm {
    /// sum (P_j - Pmin_i) r / r^2 w, the seed's eq. 9.
    Minimum,
    /// sum (P_i + P_j) r / r^2 w: each pair's terms equal and opposite, momentum kept.
    Symmetric,
    /// sum (P_i / q_i^2 + P_j / q_j^2) r / r^2 w with q = n / n0 = 1 + P / (rho0 c^2) from
    /// eq. 8: the symmetric form for water of varying density, SPH's P / rho^2 form in
    /// number densities. Momentum kept; over compressed water it gives grad P / rho_i
    /// without the symmetric form's background term 2 P grad ln n (docs/METHOD.md).
    Compressible,
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Physics {
    /// m/s^2; y is up.
    pub gravity: [f64; 3],
    /// Water density rho0 (kg/m^3).
    pub density: f64,
    /// The virtual speed of sound c of eq. 8 (m/s).
    pub sound_speed: f64,
    /// Kinematic viscosity nu (m^2/s); 0 skips the viscous term entirely.
    pub viscosity: f64,
    /// Radius of the pressure gradient's weight (eq. 2), in l0.
    pub re_gradient: f64,
    /// Radius of number density and every other operator (eq. 3), in l0.
    pub re_density: f64,
    /// Weight function of number density and viscosity.
    pub density_weight: DensityWeight,
    /// Pairs closer than this (in l0) that approach each other collide.
    pub collision_distance: f64,
    /// Restitution coefficient of that collision.
    pub restitution: f64,
    /// A preset of the options below (the scenario's own values win).
    pub method: Method,
    /// The form of eq. 9's sum (docs/METHOD.md step 6).
    pub gradient: GradientForm,
    /// Eq. 9 multiplied by the inverse of the neighbours' moment matrix (Khayyer & Gotoh's
    /// corrected gradient) for interior particles (docs/METHOD.md); off: the seed's.
    pub gradient_correction: bool,
    /// Particle shifting after eq. 9: interior particles move by -shifting l0^2 times the
    /// gradient of their neighbours' concentration, each step (Lind et al. 2012); 0: none.
    pub shifting: f64,
    /// Water blocks that stand on the tank's floor start squeezed in height to the number
    /// density of their hydrostatic pressure (eq. 8), so that they start at rest in
    /// equilibrium instead of falling into it (docs/METHOD.md, the initial state).
    pub hydrostatic_start: bool,
    /// Artificial viscosity alpha (Monaghan's, in MPS form): approaching pairs of fluid
    /// particles push apart by alpha c l0 times their closing speed over r (docs/METHOD.md
    /// step 6); 0: none.
    pub artificial_viscosity: f64,
    /// The artificial viscosity acts only on what a linear velocity field leaves of a
    /// pair's closing speed: each side's velocity carried to the pair's midpoint along its
    /// own gradient, limited where the two gradients disagree (the reconstruction of
    /// Frontiere, Raskin & Owen 2017, CRKSPH), so that a smooth compression feels little
    /// of it and particle-scale noise all of it (docs/METHOD.md step 6); off: the whole
    /// closing speed.
    pub viscosity_reconstruction: bool,
    /// The lattice the water starts on, whose number density is n0: the seed's simple
    /// cubic, or face-centred cubic, which holds still where the cubic lattice jiggles
    /// (docs/ACCURACY.md); the walls, particles or fields, continue the same lattice.
    pub packing: Packing,
    /// Where the walls are fields: whether the side walls share the water's weight with
    /// the floor (`"shared"`, as wall particles do) or the floor holds all of it
    /// (`"floor"`). A file that does not name it gets `Scenario::default_wall_weight` as it
    /// loads (`"floor"` under `stabilized` with the walls as fields and a wheel coupled by
    /// pressure); `Physics::default()` holds `"shared"`.
    pub wall_weight: WallWeight,
}

impl Physics {
    /// The seed's scheme (`method = "seed"`, the options of `SEED`): eq. 9 with Pmin, no
    /// artificial viscosity, the water starting on its lattice unsqueezed.
    pub fn seed() -> Physics {
        let options: String = SEED.iter().map(|(k, v)| format!("{k} = {v}\n")).collect();
        toml::from_str(&format!("method = \"seed\"\n{options}")).expect("SEED is [physics] TOML")
    }
}

impl Default for Physics {
    fn default() -> Self {
        Physics {
            gravity: [0.0, -9.8, 0.0],
            density: 1000.0,
            sound_speed: 12.0,
            viscosity: 0.0,
            re_gradient: 2.1,
            re_density: 3.1,
            density_weight: DensityWeight::Smooth,
            collision_distance: 0.9,
            restitution: 0.2,
            method: Method::Stabilized,
            gradient: GradientForm::Symmetric,
            gradient_correction: false,
            shifting: 0.0,
            hydrostatic_start: true,
            artificial_viscosity: 0.2,
            viscosity_reconstruction: false,
            packing: Packing::Cubic,
            wall_weight: WallWeight::Shared,
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Time {
    /// Frames to render (`--frames` overrides).
    pub frames: u32,
    /// Simulated time between frames (s).
    pub frame_interval: f64,
    /// Largest dt |u|max / l0.
    pub courant_flow: f64,
    /// Largest dt c / l0.
    pub courant_acoustic: f64,
}

impl Default for Time {
    fn default() -> Self {
        Time {
            frames: 300,
            frame_interval: 1.0 / 60.0,
            courant_flow: 0.2,
            courant_acoustic: 0.5,
        }
    }
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum ColourBy {
    /// Water shaded from deep blue (still) to white (fast).
    Speed,
    /// One flat colour per particle kind.
    Kind,
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Camera {
    /// Eye position (m); by default a three-quarter view of the whole tank.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eye: Option<[f64; 3]>,
    /// Point looked at (m); by default the tank's centre.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<[f64; 3]>,
    /// Vertical field of view (degrees).
    pub fov_deg: f64,
    /// What the default eye and target frame.
    pub frame: Framing,
    /// The eye circles the target about the vertical, at this many degrees per simulated
    /// second (positive: anticlockwise seen from above); 0 keeps it still.
    pub orbit_deg_per_s: f64,
}

impl Default for Camera {
    fn default() -> Self {
        Camera {
            eye: None,
            target: None,
            fov_deg: 35.0,
            frame: Framing::Tank,
            orbit_deg_per_s: 0.0,
        }
    }
}

/// What the default camera frames.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Framing {
    /// The whole tank.
    Tank,
    /// The wheel, the inflow and the water below them, from the floor up, the tank's whole
    /// depth (the whole tank where there is no wheel).
    Wheel,
}

/// How the water is drawn.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Style {
    /// Every particle a shaded sphere.
    Particles,
    /// A screen-space fluid surface over the solids (`docs/RENDERING.md`).
    Surface,
}

/// What the surface style shows: the finished image, or one of its stages.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    Final,
    Depth,
    SmoothedDepth,
    Thickness,
    Normals,
}

/// `[render.surface]`: the constants of the surface style.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Surface {
    /// Radius of the fluid's spheres in l0: from 0.71 a still lattice has no gaps to see
    /// through.
    pub particle_radius: f64,
    /// Radius of the depth smoothing, in particle radii (so in pixels it follows the
    /// projected particle size).
    pub smoothing_radius: f64,
    /// Depth range of the narrow-range filter, in particle radii: farther samples are left
    /// out, nearer ones clamped.
    pub depth_range: f64,
    /// Beer-Lambert absorption of red, green and blue light (1/m).
    pub absorption: [f64; 3],
    /// Offset of what is seen through the water: the normal's tilt times the thickness
    /// times this, at most one smoothing radius.
    pub refraction: f64,
    /// Speed (m/s) from which the water turns white (spray); 0 for none.
    pub white_water_speed: f64,
    pub stage: Stage,
    /// Smooth and shade only the tiles of the image that hold water (the same image, made
    /// faster); false does it over the whole screen.
    pub near_water_only: bool,
}

impl Default for Surface {
    fn default() -> Self {
        Surface {
            particle_radius: 1.0,
            smoothing_radius: 2.0,
            depth_range: 2.0,
            absorption: [30.0, 10.0, 4.0],
            refraction: 0.6,
            white_water_speed: 2.5,
            stage: Stage::Final,
            near_water_only: true,
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Render {
    pub width: u32,
    pub height: u32,
    /// `particles` by default; the shipped wheel scenes ask for `surface`.
    pub style: Style,
    pub surface: Surface,
    pub camera: Camera,
    /// Simulated time, the frame number and, with a wheel, its omega and shaft power in
    /// the top-left corner.
    pub overlay: bool,
    pub colour_by: ColourBy,
    /// Speed (m/s) drawn as the lightest water colour.
    pub speed_scale: f64,
    /// Sprite radius in l0.
    pub particle_radius: f64,
    /// Draw wall particles too (otherwise the tank is drawn as an outline).
    pub show_walls: bool,
    /// sRGB colours, 0..1.
    pub background: [f64; 3],
    pub water_colour: [f64; 3],
    pub wheel_colour: [f64; 3],
    pub wall_colour: [f64; 3],
}

impl Default for Render {
    fn default() -> Self {
        Render {
            width: 1280,
            height: 720,
            style: Style::Particles,
            surface: Surface::default(),
            camera: Camera::default(),
            overlay: false,
            colour_by: ColourBy::Speed,
            speed_scale: 2.0,
            particle_radius: 0.6,
            show_walls: false,
            background: [0.96, 0.96, 0.94],
            water_colour: [0.10, 0.35, 0.85],
            wheel_colour: [0.90, 0.35, 0.05],
            wall_colour: [0.55, 0.57, 0.60],
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Video {
    pub fps: u32,
    /// x264 constant rate factor (0 lossless .. 51 worst).
    pub crf: u32,
}

impl Default for Video {
    fn default() -> Self {
        Video { fps: 30, crf: 20 }
    }
}
