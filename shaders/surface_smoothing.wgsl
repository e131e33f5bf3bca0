// Surface style, pass 3: the fluid depth smoothed by a separable narrow-range filter
// (Truong & Yuksel 2018, "A Narrow-Range Filter for Screen-Space Fluid Rendering"): a
// Gaussian whose radius is `smoothing_radius` projected at the pixel's depth, that leaves
// out samples farther than `depth_range` behind the pixel (another sheet of water, or no
// water) and clamps nearer ones to `depth_range` in front (eq. 4), so edges stay sharp.
// Run horizontally, then vertically, on the coarse depth (`surface_coarse.wgsl`), with a tap
// on every coarse pixel up to `SMOOTHING_TAPS` a side. Either pass also fills a hole of up
// to `HOLE` image pixels between water on both sides (a ray that passed between the
// spheres, to no water or to water farther than `depth_range` behind), so the surface has
// none.

@group(1) @binding(0) var depth_in: texture_2d<f32>;

// Taps on each side, at most: a kernel wider than this many coarse pixels spaces them out.
const SMOOTHING_TAPS: i32 = 16;

fn depth_at(pixel: vec2<i32>) -> f32 {
    let last = vec2<i32>(textureDimensions(depth_in)) - 1;
    return textureLoad(depth_in, clamp(pixel, vec2<i32>(0), last), 0).r;
}

// Whether a depth is water in front of `behind` by more than the range.
fn in_front(z: f32, behind: f32) -> bool {
    return z > 0.0 && (behind <= 0.0 || z < behind - frame.depth_range);
}

// The depth at a pixel, or in a hole between water on both sides along `step`, theirs.
fn filled(pixel: vec2<i32>, step: vec2<i32>) -> f32 {
    let z = depth_at(pixel);
    var before = 0.0;
    var after = 0.0;
    for (var i = 1; f32(i) <= ceil(f32(HOLE) / frame.coarse); i++) {
        let b = depth_at(pixel - i * step);
        let a = depth_at(pixel + i * step);
        before = select(before, b, before <= 0.0 && in_front(b, z));
        after = select(after, a, after <= 0.0 && in_front(a, z));
    }
    if before > 0.0 && after > 0.0 && abs(before - after) < frame.depth_range {
        return 0.5 * (before + after);
    }
    return z;
}

fn narrow_range(pixel: vec2<i32>, step: vec2<i32>) -> f32 {
    let z = filled(pixel, step);
    let radius = smoothing_radius_at(z);
    if z <= 0.0 || radius < 1.0 {
        return z;
    }
    let taps = min(i32(ceil(radius)), SMOOTHING_TAPS);
    let spacing = radius / f32(taps);
    let two_sigma_squared = 2.0 * (0.5 * radius) * (0.5 * radius);
    var sum = z;
    var weights = 1.0;
    for (var i = 1; i <= taps; i++) {
        let d = f32(i) * spacing;
        let shift = vec2<i32>(round(vec2<f32>(step) * d));
        let w = exp(-d * d / two_sigma_squared);
        for (var side = -1; side <= 1; side += 2) {
            let sample = depth_at(pixel + side * shift);
            if sample > 0.0 && sample <= z + frame.depth_range {
                sum += w * max(sample, z - frame.depth_range);
                weights += w;
            }
        }
    }
    return sum / weights;
}

@fragment
fn fs_horizontal(@builtin(position) at: vec4<f32>) -> @location(0) f32 {
    return narrow_range(vec2<i32>(at.xy), vec2<i32>(1, 0));
}

@fragment
fn fs_vertical(@builtin(position) at: vec4<f32>) -> @location(0) f32 {
    return narrow_range(vec2<i32>(at.xy), vec2<i32>(0, 1));
}
