// Surface style, pass 4: the water's thickness along each ray at a quarter of the resolution, every
// sphere's chord added (no depth test), and in the second channel the part of it that is
// white water (particles from 0.6 to 1 times `white_water_speed`, fading in).

@fragment
fn fs_main(in: Impostor) -> @location(0) vec4<f32> {
    let hit = ray_hit(in);
    if hit.y < 0.0 {
        discard;
    }
    let chord = 2.0 * hit.y;
    var white = 0.0;
    if frame.white_water_speed > 0.0 {
        let v = frame.white_water_speed;
        white = smoothstep(0.6 * v, v, in.speed);
    }
    return vec4<f32>(chord, chord * white, 0.0, 0.0);
}
