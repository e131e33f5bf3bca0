// Surface style, pass 5: the thickness blurred by a separable Gaussian of `thickness_radius`
// thickness-resolution pixels, horizontally, then vertically.

@group(1) @binding(0) var thickness_in: texture_2d<f32>;

const MAX_TAPS: i32 = 4;

fn gaussian(pixel: vec2<i32>, step: vec2<i32>) -> vec4<f32> {
    let radius = max(frame.thickness_radius, 1.0);
    let taps = min(i32(ceil(radius)), MAX_TAPS);
    let spacing = radius / f32(taps);
    let two_sigma_squared = 2.0 * (0.5 * radius) * (0.5 * radius);
    let last = vec2<i32>(textureDimensions(thickness_in)) - 1;
    var sum = textureLoad(thickness_in, pixel, 0);
    var weights = 1.0;
    for (var i = 1; i <= taps; i++) {
        let d = f32(i) * spacing;
        let shift = vec2<i32>(round(vec2<f32>(step) * d));
        let w = exp(-d * d / two_sigma_squared);
        sum += w * textureLoad(thickness_in, clamp(pixel + shift, vec2<i32>(0), last), 0);
        sum += w * textureLoad(thickness_in, clamp(pixel - shift, vec2<i32>(0), last), 0);
        weights += 2.0 * w;
    }
    return sum / weights;
}

@fragment
fn fs_horizontal(@builtin(position) at: vec4<f32>) -> @location(0) vec4<f32> {
    return gaussian(vec2<i32>(at.xy), vec2<i32>(1, 0));
}

@fragment
fn fs_vertical(@builtin(position) at: vec4<f32>) -> @location(0) vec4<f32> {
    return gaussian(vec2<i32>(at.xy), vec2<i32>(0, 1));
}
