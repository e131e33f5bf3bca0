// Surface style, pass 3b: the smoothed surface's unit normals (eye frame), on the coarse
// pixels the smoothing ran on, with the depth beside them (x, y, z: the normal; w: the depth,
// 0 where there is no water), for the shading to take both from, bilinearly.

@group(1) @binding(0) var smoothed: texture_2d<f32>;

// The image position (pixels) of a coarse pixel's centre.
fn image_at(pixel: vec2<i32>) -> vec2<f32> {
    return (vec2<f32>(pixel) + 0.5) * frame.coarse;
}

// The eye-frame difference across the pixel along `step`: central where both neighbours lie
// within `depth_range` of it, one-sided to the one that does at an edge (so edges are not
// bent), or `fallback` with neither.
fn difference(pixel: vec2<i32>, step: vec2<i32>, centre: vec3<f32>, fallback: vec3<f32>) -> vec3<f32> {
    let last = vec2<i32>(textureDimensions(smoothed)) - 1;
    let forward = textureLoad(smoothed, min(pixel + step, last), 0).r;
    let backward = textureLoad(smoothed, max(pixel - step, vec2<i32>(0)), 0).r;
    let z = -centre.z;
    let forward_ok = forward > 0.0 && abs(forward - z) < frame.depth_range;
    let backward_ok = backward > 0.0 && abs(backward - z) < frame.depth_range;
    if forward_ok && backward_ok {
        let ahead = eye_position(image_at(pixel + step), forward);
        return 0.5 * (ahead - eye_position(image_at(pixel - step), backward));
    }
    if forward_ok {
        return eye_position(image_at(pixel + step), forward) - centre;
    }
    if backward_ok {
        return centre - eye_position(image_at(pixel - step), backward);
    }
    return fallback;
}

@fragment
fn fs_main(@builtin(position) at: vec4<f32>) -> @location(0) vec4<f32> {
    let pixel = vec2<i32>(at.xy);
    let z = textureLoad(smoothed, pixel, 0).r;
    if z <= 0.0 {
        return vec4<f32>(0.0);
    }
    let centre = eye_position(image_at(pixel), z);
    let dx = difference(pixel, vec2<i32>(1, 0), centre, vec3<f32>(1.0, 0.0, 0.0));
    let dy = difference(pixel, vec2<i32>(0, 1), centre, vec3<f32>(0.0, -1.0, 0.0));
    return vec4<f32>(normalize(cross(dy, dx)), z);
}
