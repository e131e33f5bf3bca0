// Particles as sphere impostors: one camera-facing quad per particle, ray-traced against the
// true sphere at every MSAA sample, so edges and sphere-sphere intersections are anti-aliased.

struct Frame {
    view_proj: mat4x4<f32>,
    eye: vec3<f32>,
    // Sphere radius (m).
    radius: f32,
    // Unit vector towards the key light.
    light: vec3<f32>,
    // Speed (m/s) drawn as foam.
    speed_scale: f32,
    // sRGB colours (w unused).
    water: vec4<f32>,
    foam: vec4<f32>,
    wheel: vec4<f32>,
    wall: vec4<f32>,
    colour_by_speed: u32,
    show_walls: u32,
    // Bit k set: particles of kind code k are drawn.
    drawn_kinds: u32,
}

@group(0) @binding(0) var<uniform> frame: Frame;

// Kind codes of `crate::particle::Kind`.
const FLUID: u32 = 0u;
const WALL: u32 = 1u;
const WHEEL: u32 = 2u;

const AMBIENT: f32 = 0.3;
const SPECULAR: f32 = 0.35;
const SHININESS: f32 = 50.0;

struct Particle {
    // xyz (m), w the kind code.
    @location(0) position: vec4<f32>,
    // xyz (m/s).
    @location(1) velocity: vec4<f32>,
}

struct Varyings {
    @builtin(position) clip: vec4<f32>,
    // The point on the quad relative to the sphere's centre, taken at each sample.
    @location(0) @interpolate(perspective, sample) offset: vec3<f32>,
    @location(1) @interpolate(flat) centre: vec3<f32>,
    @location(2) @interpolate(flat) colour: vec3<f32>,
}

fn linear(srgb: vec3<f32>) -> vec3<f32> {
    let low = srgb / 12.92;
    let high = pow((srgb + 0.055) / 1.055, vec3<f32>(2.4));
    return select(high, low, srgb <= vec3<f32>(0.04045));
}

// Linear colour of a particle. Water blends towards foam in sRGB, evenly to the eye.
fn base_colour(kind: u32, velocity: vec3<f32>) -> vec3<f32> {
    if kind == WHEEL {
        return linear(frame.wheel.rgb);
    }
    if kind == WALL {
        return linear(frame.wall.rgb);
    }
    if frame.colour_by_speed == 0u {
        return linear(frame.water.rgb);
    }
    let fast = clamp(length(velocity) / max(frame.speed_scale, 1e-6), 0.0, 1.0);
    return linear(mix(frame.water.rgb, frame.foam.rgb, fast));
}

@vertex
fn vs_main(@builtin(vertex_index) corner_index: u32, particle: Particle) -> Varyings {
    var out: Varyings;
    let kind = u32(particle.position.w + 0.5);
    let centre = particle.position.xyz;
    let to_eye = frame.eye - centre;
    let distance = length(to_eye);
    let r = frame.radius;
    let hidden = kind > WHEEL || ((frame.drawn_kinds >> kind) & 1u) == 0u
        || (kind == WALL && frame.show_walls == 0u);
    if hidden || distance <= r {
        // A point outside the clip volume: nothing is rasterised.
        out.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
        return out;
    }
    let offset = impostor_corner(to_eye, distance, r, corner_index);
    out.clip = frame.view_proj * vec4<f32>(centre + offset, 1.0);
    out.offset = offset;
    out.centre = centre;
    out.colour = base_colour(kind, particle.velocity.xyz);
    return out;
}

struct Shaded {
    @location(0) colour: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_main(in: Varyings) -> Shaded {
    let r = frame.radius;
    // Eye relative to the centre; the ray from it through this sample's point on the quad.
    let eye = frame.eye - in.centre;
    let ray = normalize(in.offset - eye);
    let along = dot(eye, ray);
    // Closest approach of the ray to the centre (cancellation-free form of the discriminant).
    let closest = eye - along * ray;
    let inside = r * r - dot(closest, closest);
    if inside < 0.0 {
        discard;
    }
    let surface = closest - sqrt(inside) * ray;
    let normal = surface / r;
    let lit = max(dot(normal, frame.light), 0.0);
    let halfway = normalize(frame.light - ray);
    let highlight = SPECULAR * pow(max(dot(normal, halfway), 0.0), SHININESS);
    var out: Shaded;
    out.colour = vec4<f32>(in.colour * (AMBIENT + (1.0 - AMBIENT) * lit) + highlight, 1.0);
    let clip = frame.view_proj * vec4<f32>(in.centre + surface, 1.0);
    out.depth = clip.z / clip.w;
    return out;
}
