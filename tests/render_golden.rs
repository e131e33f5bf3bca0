//! The off-screen renderer against committed golden images, plus properties no golden shows.
//!
//! After an intended change of the look, regenerate the goldens with
//!
//! ```sh
//! UPDATE_GOLDENS=1 cargo test --test render_golden
//! ```
//!
//! and look at `tests/golden/*.png` before committing them. Without a GPU, run with
//! `VK_ICD_FILENAMES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json` (Mesa lavapipe).

mod common;

use common::golden::assert_matches_golden;
use glam::{DVec3, Vec3};
use mps_wheel::gpu::Gpu;
use mps_wheel::particle::Kind;
use mps_wheel::render::{FrameRenderer, ParticleBuffers, View};
use mps_wheel::scenario::{ColourBy, InitialState, Render, Stage, Style};
use mps_wheel::sim::{FrameStats, WheelState};
use std::sync::OnceLock;
use wgpu::util::DeviceExt;

/// Largest mean FLIP error accepted against a golden. The goldens come from lavapipe; a
/// hardware rasteriser uses the same standard 4x sample pattern but rounds the per-sample
/// sphere tests, line rasterisation and `pow`/`sqrt` differently, which flips single samples
/// on edges and moves shading by a level or two. Measured on `fluid_speed_gradient`: moving
/// every edge by about 0.1 pixel (field of view +0.1 %) gives 0.002, so 0.01 leaves five
/// times that for other devices, while a water tint of 0.05 (0.022), speed scale x1.5
/// (0.041) or sphere radius +10 % (0.016) fail. Subtler losses, such as a few missing
/// particles (0.003), are left to the pixel-count tests.
const THRESHOLD: f32 = 0.01;

/// Particle spacing l0 (m) of every scene.
const SPACING: f64 = 0.01;

fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(|| Gpu::new().expect("a wgpu adapter (lavapipe will do)"))
}

#[derive(Clone, Copy)]
struct Particle {
    position: Vec3,
    velocity: Vec3,
    kind: Kind,
}

fn particle(position: Vec3, velocity: Vec3, kind: Kind) -> Particle {
    Particle {
        position,
        velocity,
        kind,
    }
}

/// Lattice points (i + 0.5) l0 of the cells from `from` to `to` (in l0, exclusive).
fn lattice(from: [i32; 3], to: [i32; 3]) -> impl Iterator<Item = Vec3> {
    let l0 = SPACING as f32;
    (from[2]..to[2]).flat_map(move |k| {
        (from[1]..to[1]).flat_map(move |j| {
            (from[0]..to[0]).map(move |i| (Vec3::new(i as f32, j as f32, k as f32) + 0.5) * l0)
        })
    })
}

/// Buffers made as the simulation makes its own.
struct Uploaded {
    position: wgpu::Buffer,
    velocity: wgpu::Buffer,
    count: u32,
}

impl Uploaded {
    fn new(particles: &[Particle]) -> Uploaded {
        let device = &gpu().device;
        let buffer = |label, data: Vec<[f32; 4]>| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(&data),
                usage: wgpu::BufferUsages::STORAGE
                    | wgpu::BufferUsages::VERTEX
                    | wgpu::BufferUsages::COPY_SRC
                    | wgpu::BufferUsages::COPY_DST,
            })
        };
        let position = particles
            .iter()
            .map(|p| p.position.extend(p.kind as u32 as f32).to_array())
            .collect();
        let velocity = particles
            .iter()
            .map(|p| p.velocity.extend(0.0).to_array())
            .collect();
        Uploaded {
            position: buffer("position", position),
            velocity: buffer("velocity", velocity),
            count: particles.len() as u32,
        }
    }

    fn buffers(&self) -> ParticleBuffers<'_> {
        ParticleBuffers {
            position: &self.position,
            velocity: &self.velocity,
            count: self.count,
            drawn: None,
        }
    }
}

fn draw_frame(view: &View, dynamic: &[Particle], walls: Option<&[Particle]>) -> image::RgbaImage {
    let Gpu { device, queue, .. } = gpu();
    let renderer = FrameRenderer::new(device, view);
    let dynamic = Uploaded::new(dynamic);
    let walls = walls.map(Uploaded::new);
    let mut encoder = device.create_command_encoder(&Default::default());
    renderer.encode(
        &mut encoder,
        dynamic.buffers(),
        walls.as_ref().map(Uploaded::buffers),
    );
    queue.submit([encoder.finish()]);
    renderer.read_image(device, None)
}

fn settings() -> Render {
    Render {
        width: 320,
        height: 180,
        ..Render::default()
    }
}

fn view_of(render: &Render, tank_in_l0: [f64; 3]) -> View {
    View::new(render, SPACING, DVec3::from(tank_in_l0) * SPACING)
}

/// A block of still-to-fast water: speed grows along x up to `speed_scale`.
fn speed_gradient_block(cells: [i32; 3], speed_scale: f32) -> Vec<Particle> {
    let length = cells[0] as f32 * SPACING as f32;
    lattice([0; 3], cells)
        .map(|p| {
            let speed = speed_scale * p.x / length;
            particle(p, Vec3::new(speed, -0.3 * speed, 0.0), Kind::Fluid)
        })
        .collect()
}

/// Wall particles: `layers` of them under the floor and outside the four sides of the
/// inner box `[0, tank]` (l0), up to its rim.
fn tank_walls(tank: [i32; 3], layers: i32) -> Vec<Particle> {
    let size = Vec3::from(tank.map(|n| n as f32)) * SPACING as f32;
    lattice(
        [-layers, -layers, -layers],
        [tank[0] + layers, tank[1], tank[2] + layers],
    )
    .filter(|p| p.x < 0.0 || p.y < 0.0 || p.z < 0.0 || p.x > size.x || p.z > size.z)
    .map(|p| particle(p, Vec3::ZERO, Kind::Wall))
    .collect()
}

/// Non-background pixels.
fn covered(image: &image::RgbaImage, view: &View) -> usize {
    let background = view.background.map(|c| (c * 255.0).round() as i32);
    image
        .pixels()
        .filter(|p| (0..3).any(|c| (i32::from(p[c]) - background[c]).abs() > 2))
        .count()
}

#[test]
fn fluid_speed_gradient() {
    let render = settings();
    let water = speed_gradient_block([20, 8, 15], render.speed_scale as f32);
    let image = draw_frame(&view_of(&render, [30.0, 20.0, 15.0]), &water, None);
    assert_matches_golden("fluid_speed_gradient", &image, THRESHOLD);
}

/// A cross wheel (hub, four blades and a rim) over a pool, flat colours per kind.
#[test]
fn wheel_over_water_by_kind() {
    let render = Render {
        colour_by: ColourBy::Kind,
        ..settings()
    };
    let centre = Vec3::new(0.15, 0.11, 0.075);
    let l0 = SPACING as f32;
    let mut particles = speed_gradient_block([30, 4, 15], 2.0);
    for k in -2..=2 {
        let z = centre.z + k as f32 * l0;
        let mut add = |offset: Vec3| {
            let p = Vec3::new(centre.x + offset.x, centre.y + offset.y, z);
            particles.push(particle(p, Vec3::ZERO, Kind::Wheel));
        };
        for step in 0..7 {
            let r = step as f32 * l0;
            for d in [Vec3::X, Vec3::Y, Vec3::NEG_X, Vec3::NEG_Y] {
                add(d * r);
            }
        }
        let rim = 7.0 * l0;
        let around = (std::f32::consts::TAU * rim / l0).round() as i32;
        for i in 0..around {
            let (s, c) = (std::f32::consts::TAU * i as f32 / around as f32).sin_cos();
            add(Vec3::new(c, s, 0.0) * rim);
        }
    }
    let image = draw_frame(&view_of(&render, [30.0, 20.0, 15.0]), &particles, None);
    assert_matches_golden("wheel_over_water_by_kind", &image, THRESHOLD);
}

/// Big interpenetrating spheres seen up close: the intersection curves come from the
/// spheres' true depth, not from their quads'.
#[test]
fn overlapping_spheres_intersect() {
    let mut render = settings();
    render.particle_radius = 2.5;
    render.show_walls = true;
    let c = Vec3::new(0.05, 0.04, 0.03);
    render.camera.eye = Some([0.07, 0.075, 0.2]);
    render.camera.target = Some(c.as_dvec3().to_array());
    let spheres = [
        particle(c + Vec3::new(-0.022, 0.0, 0.0), Vec3::ZERO, Kind::Fluid),
        particle(c + Vec3::new(0.018, -0.004, 0.012), Vec3::ZERO, Kind::Wheel),
        particle(c + Vec3::new(0.0, 0.024, -0.012), Vec3::ZERO, Kind::Wall),
        particle(
            c + Vec3::new(-0.004, -0.02, 0.016),
            Vec3::new(1.5, 0.0, 0.0),
            Kind::Fluid,
        ),
    ];
    let image = draw_frame(&view_of(&render, [10.0, 8.0, 6.0]), &spheres, None);
    assert_matches_golden("overlapping_spheres_intersect", &image, THRESHOLD);
}

const SMALL_TANK: [i32; 3] = [20, 10, 10];

fn small_tank_scene(show_walls: bool) -> image::RgbaImage {
    let render = Render {
        show_walls,
        ..settings()
    };
    let water = speed_gradient_block([10, 6, 10], 2.0);
    let walls = tank_walls(SMALL_TANK, 2);
    let tank = SMALL_TANK.map(f64::from);
    draw_frame(&view_of(&render, tank), &water, Some(&walls))
}

#[test]
fn tank_walls_shown() {
    assert_matches_golden("tank_walls_shown", &small_tank_scene(true), THRESHOLD);
}

#[test]
fn tank_walls_hidden_leave_the_outline() {
    assert_matches_golden("tank_walls_hidden", &small_tank_scene(false), THRESHOLD);
}

/// Inactive particles are never drawn, nor walls in the simulation's buffers while walls
/// are hidden.
#[test]
fn inactive_particles_and_hidden_walls_are_not_drawn() {
    let render = settings();
    let view = view_of(&render, [30.0, 20.0, 15.0]);
    let water = speed_gradient_block([10, 4, 15], 2.0);
    // A second block in the open, high above the water.
    let with_block_of = |kind| {
        let above = lattice([12, 12, 2], [28, 18, 13]).map(|p| particle(p, Vec3::ZERO, kind));
        water.iter().copied().chain(above).collect::<Vec<_>>()
    };
    let drawn = |particles: &[Particle]| covered(&draw_frame(&view, particles, None), &view);
    let alone = drawn(&water);
    assert_eq!(
        drawn(&with_block_of(Kind::Inactive)),
        alone,
        "inactive drawn"
    );
    assert_eq!(
        drawn(&with_block_of(Kind::Wall)),
        alone,
        "hidden walls drawn"
    );
    let active = drawn(&with_block_of(Kind::Fluid));
    assert!(
        active > alone + 1000,
        "the same particles as water cover {active} pixels, without them {alone}"
    );
}

/// Rows come back unpadded: at a width whose rows need padding, a sphere straight ahead
/// is centred on every row it covers (a wrong stride would shear it).
#[test]
fn rows_are_unpadded_at_any_width() {
    let mut render = settings();
    (render.width, render.height) = (250, 141);
    render.particle_radius = 10.0;
    render.show_walls = true;
    render.camera.eye = Some([0.0, 0.0, 1.0]);
    render.camera.target = Some([0.0; 3]);
    let view = view_of(&render, [10.0; 3]);
    let sphere = [particle(Vec3::ZERO, Vec3::ZERO, Kind::Fluid)];
    let image = draw_frame(&view, &sphere, None);
    assert_eq!(image.dimensions(), (250, 141));
    let background = image.get_pixel(0, 0);
    let mut rows = 0;
    for y in 0..image.height() {
        let xs: Vec<u32> = (0..image.width())
            .filter(|&x| image.get_pixel(x, y) != background)
            .collect();
        if let (Some(first), Some(last)) = (xs.first(), xs.last()) {
            let middle = (first + last) as f32 / 2.0;
            assert!(
                (middle - 124.5).abs() <= 1.0,
                "row {y} spans {first}..={last}"
            );
            rows += 1;
        }
    }
    assert!(rows > 30, "the sphere covers {rows} rows");
}

/// The surface style's settings of the tiny scenes.
fn surface_settings(stage: Stage) -> Render {
    let mut render = settings();
    render.style = Style::Surface;
    render.surface.stage = stage;
    render
}

/// A pool with a fast stream falling into it, in front of and around a wheel's hub.
fn splash_scene() -> Vec<Particle> {
    let l0 = SPACING as f32;
    let mut particles = speed_gradient_block([30, 5, 15], 1.0);
    let stream = lattice([18, 8, 5], [22, 18, 10])
        .map(|p| particle(p, Vec3::new(0.0, -3.0, 0.0), Kind::Fluid));
    particles.extend(stream);
    let hub = Vec3::new(0.1, 0.06, 0.075);
    for (i, j, k) in cube(5) {
        let p = hub + Vec3::new(i, j, k) * l0;
        particles.push(particle(p, Vec3::ZERO, Kind::Wheel));
    }
    particles
}

/// Offsets -n/2..=n/2 (in l0) of an n x n x n cube.
fn cube(n: i32) -> impl Iterator<Item = (f32, f32, f32)> {
    let h = n / 2;
    (-h..=h).flat_map(move |i| {
        (-h..=h).flat_map(move |j| (-h..=h).map(move |k| (i as f32, j as f32, k as f32)))
    })
}

/// Mean FLIP error accepted for the surface style: the particles' 0.01 (device rounding
/// of edges and shading), doubled, as its single-sampled silhouettes flip whole pixels.
const SURFACE_THRESHOLD: f32 = 0.02;

#[test]
fn surface_splash_over_a_wheel() {
    let render = surface_settings(Stage::Final);
    let image = draw_frame(&view_of(&render, [30.0, 20.0, 15.0]), &splash_scene(), None);
    assert_matches_golden("surface_splash", &image, SURFACE_THRESHOLD);
}

#[test]
fn surface_stages_of_the_splash() {
    for (stage, name) in [
        (Stage::SmoothedDepth, "surface_smoothed_depth"),
        (Stage::Thickness, "surface_thickness"),
        (Stage::Normals, "surface_normals"),
    ] {
        let render = surface_settings(stage);
        let image = draw_frame(&view_of(&render, [30.0, 20.0, 15.0]), &splash_scene(), None);
        assert_matches_golden(name, &image, SURFACE_THRESHOLD);
    }
}

/// Smoothing and shading only the tiles near the water (the default) gives the image that
/// passes over the whole screen give, to the bit: the splash, with drops alone in the air
/// whose tiles have no wet neighbour beyond them and one across the image's left edge (the
/// tiles are found from the spheres' quads), in each stage that reads the smoothing; at
/// 320 x 180, smoothed on the image's pixels, and at 641 x 361, 1282 x 721 and 2564 x 1442,
/// smoothed on pixels of 2 x 2, 4 x 4 and 8 x 8 (`SMOOTHING_PIXELS`), sizes that are not
/// multiples of theirs. And seen from inside the tank, a sphere so close beside the eye that
/// its quad reaches behind it.
#[test]
fn surface_near_the_water_only_is_the_whole_screens_image() {
    let mut splash = splash_scene();
    for (x, y) in [(0.02, 0.17), (0.21, 0.15), (0.26, 0.03)] {
        splash.push(particle(Vec3::new(x, y, 0.04), Vec3::ZERO, Kind::Fluid));
    }
    let outside = [(320, 180), (641, 361), (1282, 721), (2564, 1442)].map(|size| (size, None));
    let inside = [(320, 180), (1282, 721)].map(|size| (size, Some([0.04, 0.17, 0.14])));
    for (size, eye) in outside.into_iter().chain(inside) {
        for stage in [Stage::Final, Stage::SmoothedDepth, Stage::Normals] {
            let [near, whole] = [true, false].map(|near_water_only| {
                let mut render = surface_settings(stage);
                (render.width, render.height) = size;
                render.surface.near_water_only = near_water_only;
                render.camera.eye = eye;
                let view = view_of(&render, [30.0, 20.0, 15.0]);
                // Inside, the sphere beside the eye alone: its quad's tiles are the only wet.
                let mut scene = match eye {
                    None => splash.clone(),
                    Some(_) => vec![particle(beside_the_eye(&view), Vec3::ZERO, Kind::Fluid)],
                };
                scene.push(particle(
                    across_the_left_edge(&view),
                    Vec3::ZERO,
                    Kind::Fluid,
                ));
                draw_frame(&view, &scene, None)
            });
            let differing = near
                .pixels()
                .zip(whole.pixels())
                .filter(|(a, b)| a != b)
                .count();
            assert_eq!(
                differing, 0,
                "{size:?}, eye {eye:?}, {stage:?}: {differing} pixels differ"
            );
        }
    }
}

/// On the image's left edge, at the depth of the tank's middle.
fn across_the_left_edge(view: &View) -> Vec3 {
    let depth = view.view_proj.project_point3(view.target).z;
    let ndc = Vec3::new(-1.0, 0.3, depth);
    view.view_proj.inverse().project_point3(ndc)
}

/// 1.2 sphere radii from the eye, 30 degrees to the right of the view's axis.
fn beside_the_eye(view: &View) -> Vec3 {
    let forward = (view.target - view.eye).normalize();
    let right = forward.cross(Vec3::Y).normalize();
    let (sin, cos) = 30f32.to_radians().sin_cos();
    view.eye + 1.2 * view.surface.particle_radius * (cos * forward + sin * right)
}

/// The water's thickness stops at the solids: where a block of the wheel stands between the
/// eye and a slab of water, the thickness stage shows none of the water hidden behind it
/// (under a tenth of its grey scale), and beside the block the slab's own (over half of
/// it). Until stop 28 every sphere's chord was added, hidden or not, and the block's
/// pixels showed the slab's thickness.
#[test]
fn surface_thickness_stops_at_the_solids() {
    let l0 = SPACING as f32;
    let mut render = surface_settings(Stage::Thickness);
    (render.width, render.height) = (640, 360);
    let view = view_of(&render, [30.0, 20.0, 15.0]);
    let mut scene: Vec<Particle> = lattice([0; 3], [30, 10, 15])
        .map(|p| particle(p, Vec3::ZERO, Kind::Fluid))
        .collect();
    // A block 9 l0 wide on the line from the slab's middle to the eye, clear of the water.
    let middle = Vec3::new(0.15, 0.05, 0.075);
    let block = middle + (view.eye - middle).normalize() * 0.2;
    for (i, j, k) in cube(9) {
        let p = block + Vec3::new(i, j, k) * l0;
        scene.push(particle(p, Vec3::ZERO, Kind::Wheel));
    }
    let image = draw_frame(&view, &scene, None);
    let grey_at = |p: Vec3| {
        let ndc = view.view_proj.project_point3(p);
        let x = ((ndc.x * 0.5 + 0.5) * image.width() as f32) as u32;
        let y = ((0.5 - ndc.y * 0.5) * image.height() as f32) as u32;
        f32::from(image.get_pixel(x, y)[0]) / 255.0
    };
    let behind_the_block = grey_at(block);
    let beside_it = grey_at(Vec3::new(0.04, 0.05, 0.15));
    assert!(
        behind_the_block < 0.1 && beside_it > 0.5,
        "thickness grey behind the block {behind_the_block:.2}, beside it {beside_it:.2}"
    );
}

/// The water's outline is the fluid depth's own, whatever pixels the smoothing runs on: a
/// few drops seen at 1282 x 721 (smoothed on pixels of 4 x 4) cover the same pixels in the
/// smoothed-depth stage as in the depth stage. (Taking a pixel without water of its own as
/// water wherever the four coarse pixels about it held some, as the first version of stop
/// 28's shading did, grew each outline by up to a coarse pixel.)
#[test]
fn surface_outline_is_the_fluid_depths_own_on_coarse_pixels() {
    let drops: Vec<Particle> = [(0.1, 0.1, 0.07), (0.15, 0.12, 0.08), (0.2, 0.08, 0.075)]
        .into_iter()
        .map(|(x, y, z)| particle(Vec3::new(x, y, z), Vec3::ZERO, Kind::Fluid))
        .collect();
    let [depth, smoothed] = [Stage::Depth, Stage::SmoothedDepth].map(|stage| {
        let mut render = surface_settings(stage);
        (render.width, render.height) = (1282, 721);
        draw_frame(&view_of(&render, [30.0, 20.0, 15.0]), &drops, None)
    });
    let water = |p: &image::Rgba<u8>| p[0] > 0;
    let drawn = depth.pixels().filter(|p| water(p)).count();
    let differing = depth
        .pixels()
        .zip(smoothed.pixels())
        .filter(|(a, b)| water(a) != water(b))
        .count();
    assert!(drawn > 1000, "{drawn} pixels of water");
    assert_eq!(
        differing, 0,
        "{differing} of {drawn} pixels differ in being water"
    );
}

/// A still, flat pool seen from straight above: its smoothed surface's normal (the normals
/// stage writes the world normal n as (n + 1) / 2) is up over every interior pixel.
#[test]
fn surface_of_a_flat_still_pool_is_flat() {
    let (view, image) = pool_normals((320, 180), 6, 0.0);
    let pixels = pool_top_pixels(&view, &image, 6);
    assert!(pixels.len() > 3000, "{} interior pixels", pixels.len());
    let normals = pixels.iter().map(|&(x, y)| normal_of(&image, x, y));
    let worst = normals.clone().map(|n| n.normalize().y).fold(1.0, f32::min);
    let mean = normals.sum::<Vec3>() / pixels.len() as f32;
    assert!(
        worst > 0.99,
        "a normal {:.1} degrees off up",
        worst.acos().to_degrees()
    );
    assert!(
        mean.y > 0.99 && mean.x.abs() < 0.02 && mean.z.abs() < 0.02,
        "mean normal {mean}"
    );
}

/// Seen close, with the smoothing's kernel about 30 pixels wide as in `cross`'s frames, a
/// sheet of water one particle thick whose particles are shaken off their lattice (by up to
/// 0.45 l0 along each axis, as moving water's are) has normals that change smoothly from
/// pixel to pixel: the mean change to the next pixel right and down (unit normals, as the
/// stage stores them) is under one step of the image's 8 bits. The smoothing's sparse taps
/// over the full image (until stop 28) left a ripple that the normals showed as hatching in
/// thin water (docs/RENDERING.md): 1.4 steps here, against 0.3 since.
#[test]
fn surface_normals_of_a_thin_sheet_seen_close_have_no_ripple() {
    let (view, image) = pool_normals((1280, 720), 1, 0.45);
    let pixels = pool_top_pixels(&view, &image, 1);
    assert!(pixels.len() > 50_000, "{} interior pixels", pixels.len());
    let change: f32 = pixels
        .iter()
        .map(|&(x, y)| {
            let n = normal_of(&image, x, y);
            (normal_of(&image, x + 1, y) - n).length() + (normal_of(&image, x, y + 1) - n).length()
        })
        .sum::<f32>()
        / (2 * pixels.len()) as f32;
    let step = 2.0 / 255.0;
    assert!(
        change < step,
        "mean change of the normal to the next pixel {:.4} ({:.1} steps of 8 bits)",
        change,
        change / step
    );
}

/// The normals stage of a pool 30 x `layers` x 20 particles, each moved off its lattice
/// site by up to `shaken` l0 along each axis (a fixed pseudo-random pattern), seen from
/// above at `size`.
fn pool_normals(size: (u32, u32), layers: i32, shaken: f32) -> (View, image::RgbaImage) {
    let mut render = surface_settings(Stage::Normals);
    (render.width, render.height) = size;
    render.camera.eye = Some([0.15, 0.6, 0.1]);
    render.camera.target = Some([0.15, 0.0, 0.1]);
    let view = view_of(&render, [30.0, 10.0, 20.0]);
    // A fixed hash of a particle's index and an axis, in [-1, 1).
    let hash = |i: usize| (i as u32).wrapping_mul(2654435761) as f32 / 2.0f32.powi(31) - 1.0;
    let offset = |i: usize| Vec3::new(hash(3 * i), hash(3 * i + 1), hash(3 * i + 2));
    let pool = lattice([0; 3], [30, layers, 20]).enumerate().map(|(i, p)| {
        let shift = offset(i) * shaken * SPACING as f32;
        particle(p + shift, Vec3::ZERO, Kind::Fluid)
    });
    let image = draw_frame(&view, &pool.collect::<Vec<_>>(), None);
    (view, image)
}

/// The normal a normals stage's pixel stores, (n + 1) / 2 as bytes.
fn normal_of(image: &image::RgbaImage, x: u32, y: u32) -> Vec3 {
    let p = image.get_pixel(x, y);
    Vec3::from_array([0, 1, 2].map(|c| f32::from(p[c]) / 255.0 * 2.0 - 1.0))
}

/// The pixels that see the top of a pool of `layers` (`pool_normals`) within its middle
/// 60 %: x in [0.06, 0.24] of [0, 0.3], z in [0.04, 0.16] of [0, 0.2].
fn pool_top_pixels(view: &View, image: &image::RgbaImage, layers: i32) -> Vec<(u32, u32)> {
    let (width, height) = image.dimensions();
    let inverse = view.view_proj.inverse();
    let top = layers as f32 * SPACING as f32;
    (0..height)
        .flat_map(|y| (0..width).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let ray = inverse.project_point3(Vec3::new(
                (x as f32 + 0.5) / width as f32 * 2.0 - 1.0,
                1.0 - (y as f32 + 0.5) / height as f32 * 2.0,
                0.5,
            ));
            let along = (ray - view.eye).normalize();
            let hit = view.eye + along * ((top - view.eye.y) / along.y);
            (0.06..0.24).contains(&hit.x) && (0.04..0.16).contains(&hit.z)
        })
        .collect()
}

/// A lipped cross wheel (no water) at `angle` in the surface style: its particles' spheres
/// (solid wheel not asked for), or, with `solid`, the wheel as boxes turned by the angle the
/// renderer reads from a `WheelState` on the device.
fn surface_wheel(angle: f64, solid: bool) -> image::RgbaImage {
    let Gpu { device, queue, .. } = gpu();
    let scenario = common::scenario(
        r#"
        [particles]
        spacing = 0.01
        [tank]
        size = [0.3, 0.2, 0.15]
        [wheel]
        shape = "cross"
        centre = [0.15, 0.1, 0.075]
        radius = 0.07
        blades = 4
        blade_width = 8
        blade_thickness = 2
        lip = 2
        "#,
    );
    let initial = InitialState::build(&scenario);
    let body = initial.wheel.as_ref().unwrap();
    let particles: Vec<Particle> = body
        .rest
        .iter()
        .map(|&r| {
            let p = (body.centre + body.rotate(r, angle)).as_vec3();
            particle(p, Vec3::ZERO, Kind::Wheel)
        })
        .collect();
    let render = surface_settings(Stage::Final);
    let mut renderer = FrameRenderer::new(device, &view_of(&render, [30.0, 20.0, 15.0]));
    let state = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("wheel state"),
        contents: bytemuck::bytes_of(&WheelState {
            angle: angle as f32,
            ..WheelState::default()
        }),
        usage: wgpu::BufferUsages::STORAGE,
    });
    if solid {
        renderer.add_wheel(device, scenario.wheel.as_ref().unwrap(), SPACING, &state);
    }
    let uploaded = Uploaded::new(&particles);
    let mut encoder = device.create_command_encoder(&Default::default());
    renderer.encode(&mut encoder, uploaded.buffers(), None);
    queue.submit([encoder.finish()]);
    renderer.read_image(device, None)
}

/// The pixels of the wheel's orange, lit or in shade, against the grey floor and the pale
/// background.
fn wheel_pixels(image: &image::RgbaImage) -> Vec<bool> {
    image
        .pixels()
        .map(|p| {
            let [r, g, b] = [p[0], p[1], p[2]].map(f32::from);
            r > 50.0 && r > 1.5 * g && r > 2.0 * b
        })
        .collect()
}

/// Intersection over union of two masks.
fn overlap(a: &[bool], b: &[bool]) -> f64 {
    let both = a.iter().zip(b).filter(|(a, b)| **a && **b).count();
    let either = a.iter().zip(b).filter(|(a, b)| **a || **b).count();
    both as f64 / either.max(1) as f64
}

/// The solid wheel stands where its particles stand, turned the same way: its silhouette
/// and the spheres' (radius 0.6 l0 against the boxes' half cell, 0.5 l0) overlap by over
/// 85 % (0.93 on lavapipe), and the solid turned the other way overlaps them by far less
/// (0.48).
#[test]
fn the_solid_wheel_covers_its_particles() {
    let angle = 0.5;
    let spheres = wheel_pixels(&surface_wheel(angle, false));
    let solid = wheel_pixels(&surface_wheel(angle, true));
    let backwards = wheel_pixels(&surface_wheel(-angle, true));
    let pixels = solid.iter().filter(|&&p| p).count();
    assert!(pixels > 3000, "the solid wheel covers {pixels} pixels");
    let same = overlap(&spheres, &solid);
    let opposite = overlap(&spheres, &backwards);
    assert!(
        same > 0.85,
        "the solid and the spheres overlap by {same:.3}"
    );
    assert!(
        opposite < same - 0.2,
        "turned back: {opposite:.3}, turned: {same:.3}"
    );
}

/// The solid wheel's look: faces lit by the key light, their borders dark.
#[test]
fn surface_solid_wheel() {
    assert_matches_golden(
        "surface_solid_wheel",
        &surface_wheel(0.5, true),
        SURFACE_THRESHOLD,
    );
}

/// The overlay's panel (the image's top-left 240 x 90 pixels) over a particles frame.
fn overlay_panel(frame: u32, time: f64, omega: f32, power: f32) -> image::RgbaImage {
    let Gpu { device, queue, .. } = gpu();
    let render = Render {
        width: 480,
        height: 270,
        ..Render::default()
    };
    let interval = 1.0 / 60.0;
    let stats = FrameStats {
        wheel_omega: omega,
        // P = -T_load omega, the load's torque its impulse over the frame.
        wheel_load_impulse: -power / omega * interval as f32,
        ..Default::default()
    };
    let stats = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("frame stats"),
        contents: bytemuck::bytes_of(&stats),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let mut renderer = FrameRenderer::new(device, &view_of(&render, [30.0, 20.0, 15.0]));
    renderer.add_overlay(device, queue, &stats, true, interval);
    renderer.set_frame(queue, frame, time);
    let block = Uploaded::new(&speed_gradient_block([10, 6, 6], 2.0));
    let mut encoder = device.create_command_encoder(&Default::default());
    renderer.encode(&mut encoder, block.buffers(), None);
    queue.submit([encoder.finish()]);
    let image = renderer.read_image(device, None);
    image::imageops::crop_imm(&image, 0, 0, 240, 90).to_image()
}

/// The overlay's panel against its golden: a mean FLIP error of at most 0.01 as for the
/// particles, and no pixel more than 40 levels off in any channel. Its glyphs are
/// rasterised on the CPU and loaded texel for texel, so another device moves a pixel by
/// the rounding of the blend only, while one digit changed (frame 181 for 180) moves 36
/// pixels and a lost minus sign 3 (measured), which mean FLIP errors of 0.0013 and 0.0003
/// would hide.
fn assert_panel_matches(name: &str, panel: &image::RgbaImage) {
    assert_matches_golden(name, panel, THRESHOLD);
    let golden = common::golden::read(name);
    let apart = golden
        .pixels()
        .zip(panel.pixels())
        .filter(|(g, p)| (0..3).any(|c| g[c].abs_diff(p[c]) > 40))
        .count();
    assert_eq!(
        apart, 0,
        "{name}: {apart} pixels differ from the golden's by over 40 levels"
    );
}

/// The overlay reads t 3.00 s, omega -8.13 rad/s, P 3.30 W and frame 180, the wheel's two
/// values written by the shader from frame statistics that say so.
#[test]
fn overlay_of_time_omega_power_and_frame() {
    let panel = overlay_panel(180, 3.0, -8.13, 3.3);
    assert_panel_matches("overlay", &panel);
}
