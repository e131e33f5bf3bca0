// Surface style, pass 3a: the fluid's depth at 1 / `coarse` of the image's width and height,
// for the smoothing to take dense taps from (its kernel spans tens of pixels; sparse taps
// over the full image left a ripple that the normals showed as hatching). Each coarse pixel
// is the mean of its block's water that lies within `depth_range` behind the block's
// nearest, so a block on an edge takes the sheet in front, not a mix of two.

@group(1) @binding(0) var depth_in: texture_2d<f32>;

@fragment
fn fs_main(@builtin(position) at: vec4<f32>) -> @location(0) f32 {
    let scale = i32(frame.coarse);
    let first = vec2<i32>(at.xy) * scale;
    let last = vec2<i32>(frame.size) - 1;
    var nearest = 0.0;
    for (var i = 0; i < scale * scale; i++) {
        let z = textureLoad(depth_in, min(first + vec2<i32>(i % scale, i / scale), last), 0).r;
        nearest = select(nearest, z, z > 0.0 && (nearest <= 0.0 || z < nearest));
    }
    var sum = 0.0;
    var count = 0.0;
    for (var i = 0; i < scale * scale; i++) {
        let z = textureLoad(depth_in, min(first + vec2<i32>(i % scale, i / scale), last), 0).r;
        if z > 0.0 && z < nearest + frame.depth_range {
            sum += z;
            count += 1.0;
        }
    }
    return select(0.0, sum / count, count > 0.0);
}
