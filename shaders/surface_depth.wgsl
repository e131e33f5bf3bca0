// Surface style, pass 2: the fluid's sphere impostors, nearest first (depth-tested against
// the solids), as eye-frame depth (m) in a float target; 0 where there is no fluid.

struct Depth {
    @location(0) eye_depth: f32,
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_main(in: Impostor) -> Depth {
    let hit = ray_hit(in);
    if hit.y < 0.0 {
        discard;
    }
    let ray = normalize(in.centre + in.offset - frame.eye);
    let surface = frame.eye + ray * hit.x;
    var out: Depth;
    out.eye_depth = -(frame.world_to_eye * vec4<f32>(surface, 1.0)).z;
    let clip = frame.view_proj * vec4<f32>(surface, 1.0);
    out.depth = clip.z / clip.w;
    return out;
}
