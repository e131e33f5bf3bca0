// Surface style, pass 4: the water's thickness along each ray at a quarter of the resolution,
// every sphere's chord added up to the solids (the scene's depth, read before the fluid's
// depth is drawn into it), so that the water in front of a blade is not thickened by the
// water hidden behind it; in the second channel the part of it that is white water
// (particles from 0.6 to 1 times `white_water_speed`, fading in).

@group(1) @binding(0) var solids: texture_depth_2d;

// Distance (m) from the eye to the solids along `ray` (unit, world frame) through the
// image's `pixel`; far beyond the tank where there are none.
fn solid_distance(pixel: vec2<i32>, ray: vec3<f32>) -> f32 {
    let last = vec2<i32>(frame.size) - 1;
    let d = textureLoad(solids, clamp(pixel, vec2<i32>(0), last), 0);
    let z = -frame.solid_depth.y / (d + frame.solid_depth.x);
    return z / (frame.world_to_eye * vec4<f32>(ray, 0.0)).z;
}

@fragment
fn fs_main(in: Impostor) -> @location(0) vec4<f32> {
    let hit = ray_hit(in);
    if hit.y < 0.0 {
        discard;
    }
    let on_quad = frame.view_proj * vec4<f32>(in.centre + in.offset, 1.0);
    let ndc = on_quad.xy / on_quad.w;
    let pixel = vec2<i32>((vec2<f32>(ndc.x, -ndc.y) * 0.5 + 0.5) * frame.size);
    let ray = normalize(in.centre + in.offset - frame.eye);
    let chord = clamp(solid_distance(pixel, ray) - hit.x, 0.0, 2.0 * hit.y);
    if chord <= 0.0 {
        discard;
    }
    var white = 0.0;
    if frame.white_water_speed > 0.0 {
        let v = frame.white_water_speed;
        white = smoothstep(0.6 * v, v, in.speed);
    }
    return vec4<f32>(chord, chord * white, 0.0, 0.0);
}
