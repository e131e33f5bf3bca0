// What every pass of the surface style shares (prepended to each surface_*.wgsl): the
// frame's constants, the full-screen triangle, the fluid's sphere impostors and the
// reconstruction of eye-frame positions from depth.

struct SurfaceFrame {
    view_proj: mat4x4<f32>,
    world_to_eye: mat4x4<f32>,
    eye: vec3<f32>,
    // Sphere radius (m).
    radius: f32,
    // Unit vector towards the key light, world frame.
    light: vec3<f32>,
    // Pixels per unit of tan(angle) at full resolution: a length l at depth z covers
    // l * focal / z pixels.
    focal: f32,
    // The world's up in the eye frame.
    up: vec3<f32>,
    // Narrow-range filter radius (m).
    smoothing_radius: f32,
    // Beer-Lambert absorption (1/m) of red, green, blue.
    absorption: vec3<f32>,
    // Narrow-range filter depth range (m).
    depth_range: f32,
    // Linear colours.
    water: vec3<f32>,
    refraction: f32,
    background: vec3<f32>,
    // m/s; 0: no white water.
    white_water_speed: f32,
    // Full-resolution image size (pixels), and tan of half the field of view along x, y.
    size: vec2<f32>,
    tan_half: vec2<f32>,
    // The tank's floor: x, z of its corners (m).
    floor_min: vec2<f32>,
    floor_max: vec2<f32>,
    // `Stage` code: 0 final, 1 depth, 2 smoothed depth, 3 thickness, 4 normals.
    stage: u32,
    // Thickness blur radius (pixels of the thickness target).
    thickness_radius: f32,
    // Checker tile of the floor (m).
    tile: f32,
    // Depths (m) drawn white and black in the depth stages.
    depth_near: f32,
    depth_far: f32,
    // Image pixels per side of a pixel of the smoothing's coarse targets: 1, 2, 4 or 8.
    coarse: f32,
    // (a, b) of the projection's depth: a depth buffer's value d lies at eye-frame
    // z = -b / (d + a).
    solid_depth: vec2<f32>,
}

@group(0) @binding(0) var<uniform> frame: SurfaceFrame;

// Kind code of fluid in `crate::particle::Kind`.
const FLUID: u32 = 0u;

fn linear(srgb: vec3<f32>) -> vec3<f32> {
    let low = srgb / 12.92;
    let high = pow((srgb + 0.055) / 1.055, vec3<f32>(2.4));
    return select(high, low, srgb <= vec3<f32>(0.04045));
}

// A triangle covering the screen: vertices 0, 1, 2.
@vertex
fn vs_fullscreen(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let corner = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4<f32>(corner * 2.0 - 1.0, 0.0, 1.0);
}

// The tiles with water (`surface_tiles.wgsl`): how many, then each (y << 16) | x, of
// TILE x TILE pixels (`TILE` comes from `render::passes`).
struct WetTiles {
    count: u32,
    tiles: array<u32>,
}

@group(0) @binding(1) var<storage, read> wet_tiles: WetTiles;

// Two triangles over the wet tile `instance` (vertices 0..6); nothing past the count.
@vertex
fn vs_fluid_tile(
    @builtin(vertex_index) index: u32,
    @builtin(instance_index) instance: u32,
) -> @builtin(position) vec4<f32> {
    if instance >= wet_tiles.count {
        return vec4<f32>(2.0, 2.0, 2.0, 1.0);
    }
    let tile = wet_tiles.tiles[instance];
    // Corners (0,0) (1,0) (0,1), (0,1) (1,0) (1,1).
    let corner = vec2<u32>((0x32u >> index) & 1u, (0x2cu >> index) & 1u);
    let pixel = min(vec2<f32>((vec2<u32>(tile & 0xffffu, tile >> 16u) + corner) * TILE), frame.size);
    return vec4<f32>(pixel.x / frame.size.x * 2.0 - 1.0, 1.0 - pixel.y / frame.size.y * 2.0, 0.0, 1.0);
}

// Widest hole in the fluid's depth that the smoothing and the shading fill (image pixels):
// rays that passed between the spheres.
const HOLE: i32 = 3;

// The smoothing kernel's radius at depth z, in pixels of the coarse targets it runs on.
fn smoothing_radius_at(z: f32) -> f32 {
    return frame.smoothing_radius * frame.focal / (max(z, 1e-6) * frame.coarse);
}

// Eye-frame position of the point at depth z (m, along the view) behind a pixel position.
fn eye_position(at: vec2<f32>, z: f32) -> vec3<f32> {
    let ndc = vec2<f32>(at.x / frame.size.x * 2.0 - 1.0, 1.0 - at.y / frame.size.y * 2.0);
    return vec3<f32>(ndc * frame.tan_half * z, -z);
}

struct Particle {
    // xyz (m), w the kind code.
    @location(0) position: vec4<f32>,
    @location(1) velocity: vec4<f32>,
}

struct Impostor {
    @builtin(position) clip: vec4<f32>,
    // The point on the quad relative to the sphere's centre.
    @location(0) offset: vec3<f32>,
    @location(1) @interpolate(flat) centre: vec3<f32>,
    @location(2) @interpolate(flat) speed: f32,
}

// One camera-facing quad per fluid particle (as `sprite.wgsl`); other kinds are not drawn.
@vertex
fn vs_impostor(@builtin(vertex_index) corner_index: u32, particle: Particle) -> Impostor {
    var out: Impostor;
    let centre = particle.position.xyz;
    let to_eye = frame.eye - centre;
    let distance = length(to_eye);
    let r = frame.radius;
    if u32(particle.position.w + 0.5) != FLUID || distance <= r {
        out.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
        return out;
    }
    let offset = impostor_corner(to_eye, distance, r, corner_index);
    out.clip = frame.view_proj * vec4<f32>(centre + offset, 1.0);
    out.offset = offset;
    out.centre = centre;
    out.speed = length(particle.velocity.xyz);
    return out;
}

// The ray from the eye through a point of the impostor against its sphere: the distance
// from the eye to the near surface, and the chord's half-length (negative: a miss).
fn ray_hit(in: Impostor) -> vec2<f32> {
    let eye = frame.eye - in.centre;
    let ray = normalize(in.offset - eye);
    let along = dot(eye, ray);
    let closest = eye - along * ray;
    let inside = frame.radius * frame.radius - dot(closest, closest);
    let half_chord = sqrt(max(inside, 0.0));
    return vec2<f32>(-along - half_chord, select(-1.0, half_chord, inside >= 0.0));
}
