// Surface style, pass 6: the water shaded from the smoothed surface's normals over the solids:
// Fresnel (Schlick) reflection of a sky, refraction of the scene behind (offset along the
// normal by the thickness), Beer-Lambert absorption by the thickness towards the water's
// colour, a specular highlight, and white water. `stage` shows a pass's result instead.

@group(1) @binding(0) var scene: texture_2d<f32>;
@group(1) @binding(1) var depth: texture_2d<f32>;
@group(1) @binding(2) var surface: texture_2d<f32>;
@group(1) @binding(3) var thickness: texture_2d<f32>;
@group(1) @binding(4) var bilinear: sampler;

// Reflectance of water at normal incidence, ((1.33 - 1) / (1.33 + 1))^2.
const F0: f32 = 0.02;
const SPECULAR: f32 = 0.8;
const SHININESS: f32 = 150.0;
const ZENITH: vec3<f32> = vec3<f32>(0.30, 0.48, 0.78);
const HORIZON: vec3<f32> = vec3<f32>(0.85, 0.90, 0.95);
const GROUND: vec3<f32> = vec3<f32>(0.35, 0.35, 0.33);
const WHITE_WATER: vec3<f32> = vec3<f32>(0.92, 0.94, 0.96);
// Farthest refraction offset, in smoothing radii.
const MOST_BENT: f32 = 1.0;
// Thickness (m) drawn as 63 % grey in the thickness stage.
const THICKNESS_SCALE: f32 = 0.05;

fn sky(direction: vec3<f32>) -> vec3<f32> {
    let height = dot(direction, frame.up);
    if height < 0.0 {
        return mix(HORIZON, GROUND, sqrt(-height));
    }
    return mix(HORIZON, ZENITH, sqrt(height));
}

// Whether an image pixel without water of its own lies in a hole of the fluid's depth:
// water within `HOLE` pixels on both sides of it, along x or along y (a ray that passed
// between the spheres).
fn in_hole(pixel: vec2<i32>) -> bool {
    let last = vec2<i32>(frame.size) - 1;
    for (var axis = 0; axis < 2; axis++) {
        let step = vec2<i32>(1 - axis, axis);
        var before = false;
        var after = false;
        for (var i = 1; i <= HOLE; i++) {
            before = before || textureLoad(depth, max(pixel - i * step, vec2<i32>(0)), 0).r > 0.0;
            after = after || textureLoad(depth, min(pixel + i * step, last), 0).r > 0.0;
        }
        if before && after {
            return true;
        }
    }
    return false;
}

// The smoothed surface at an image pixel, from the coarse pixels about it
// (`surface_normals.wgsl`): their normals and depths weighted bilinearly, each only where it
// lies within `depth_range` of the pixel's own water, so that the image's edges stay its
// own and do not mix sheets. Normal and depth, or depth 0 where there is no water: the
// pixel has none and is in no hole (`in_hole`).
fn surface_at(pixel: vec2<i32>) -> vec4<f32> {
    let own = textureLoad(depth, pixel, 0).r;
    let at = (vec2<f32>(pixel) + 0.5) / frame.coarse - 0.5;
    let first = vec2<i32>(floor(at));
    let t = at - floor(at);
    let last = vec2<i32>(textureDimensions(surface)) - 1;
    // A hole lies in smoothed water: the coarse pixel holding the pixel (which the
    // smoothing's own filling closes over small holes) is looked at first, as most dry
    // pixels of a wet tile lie far from the water.
    let holding = textureLoad(surface, min(pixel / i32(frame.coarse), last), 0).w;
    if own <= 0.0 && (holding <= 0.0 || !in_hole(pixel)) {
        return vec4<f32>(0.0);
    }
    var sum = vec4<f32>(0.0);
    var weights = 0.0;
    for (var i = 0; i < 4; i++) {
        let corner = vec2<i32>(i & 1, i >> 1);
        let s = textureLoad(surface, clamp(first + corner, vec2<i32>(0), last), 0);
        let w = mix(1.0 - t, t, vec2<f32>(corner));
        if s.w > 0.0 && (own <= 0.0 || abs(s.w - own) < frame.depth_range) {
            sum += w.x * w.y * s;
            weights += w.x * w.y;
        }
    }
    if weights <= 1e-6 {
        // Water whose coarse pixels all hold a nearer sheet: facing the eye, unsmoothed (or,
        // in a hole, none).
        return select(vec4<f32>(0.0), vec4<f32>(0.0, 0.0, 1.0, own), own > 0.0);
    }
    return vec4<f32>(normalize(sum.xyz), sum.w / weights);
}

fn grey_depth(z: f32) -> vec3<f32> {
    if z <= 0.0 {
        return vec3<f32>(0.0);
    }
    return vec3<f32>(clamp((frame.depth_far - z) / (frame.depth_far - frame.depth_near), 0.0, 1.0));
}

// What `stage` asks for, as the bytes to store (sRGB-encoded here, so the image holds the
// values themselves).
fn stage_value(pixel: vec2<i32>, uv: vec2<f32>) -> vec3<f32> {
    let smoothed = surface_at(pixel);
    switch frame.stage {
        case 1u: {
            return linear(grey_depth(textureLoad(depth, pixel, 0).r));
        }
        case 2u: {
            return linear(grey_depth(smoothed.w));
        }
        case 3u: {
            let t = textureSampleLevel(thickness, bilinear, uv, 0.0).r;
            return linear(vec3<f32>(1.0 - exp(-t / THICKNESS_SCALE)));
        }
        default: {
            if smoothed.w <= 0.0 {
                return vec3<f32>(0.0);
            }
            let eye_to_world = transpose(mat3x3<f32>(
                frame.world_to_eye[0].xyz,
                frame.world_to_eye[1].xyz,
                frame.world_to_eye[2].xyz,
            ));
            return linear(eye_to_world * smoothed.xyz * 0.5 + 0.5);
        }
    }
}

fn water(at: vec2<f32>, smoothed: vec4<f32>) -> vec3<f32> {
    let n = smoothed.xyz;
    let z = smoothed.w;
    let to_eye = normalize(-eye_position(at, z));
    let layer = textureSampleLevel(thickness, bilinear, at / frame.size, 0.0);
    // What lies behind, seen through the tilted surface, at most `MOST_BENT` away.
    let bent = min(layer.r * frame.refraction, MOST_BENT * frame.smoothing_radius);
    let shift = n.xy * bent * frame.focal / z;
    let behind_uv = (at + vec2<f32>(shift.x, -shift.y)) / frame.size;
    let behind = textureSampleLevel(scene, bilinear, behind_uv, 0.0).rgb;
    let transmitted = exp(-frame.absorption * layer.r);
    var body = mix(frame.water * 0.6, behind, transmitted);
    let white = clamp(layer.g / max(layer.r, 1e-6), 0.0, 1.0);
    body = mix(body, linear(WHITE_WATER), white);
    let cosine = max(dot(n, to_eye), 0.0);
    let fresnel = F0 + (1.0 - F0) * pow(1.0 - cosine, 5.0);
    let reflected = sky(reflect(-to_eye, n));
    let light = (frame.world_to_eye * vec4<f32>(frame.light, 0.0)).xyz;
    let highlight = SPECULAR * pow(max(dot(n, normalize(light + to_eye)), 0.0), SHININESS);
    return mix(body, reflected, fresnel * (1.0 - white)) + highlight;
}

@fragment
fn fs_main(@builtin(position) at: vec4<f32>) -> @location(0) vec4<f32> {
    let pixel = vec2<i32>(at.xy);
    if frame.stage != 0u {
        return vec4<f32>(stage_value(pixel, at.xy / frame.size), 1.0);
    }
    let smoothed = surface_at(pixel);
    if smoothed.w <= 0.0 {
        return vec4<f32>(textureLoad(scene, pixel, 0).rgb, 1.0);
    }
    return vec4<f32>(water(at.xy, smoothed), 1.0);
}
