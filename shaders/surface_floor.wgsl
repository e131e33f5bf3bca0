// Surface style, pass 1 (with the wheel's spheres and the tank's outline): the tank's floor,
// a lit checkerboard that shows what the water bends.

struct Floor {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec2<f32>,
}

// Vertices 0..4 as a strip over the floor at y = 0.
@vertex
fn vs_floor(@builtin(vertex_index) index: u32) -> Floor {
    let corner = vec2<f32>(f32(index & 1u), f32(index >> 1u));
    let xz = mix(frame.floor_min, frame.floor_max, corner);
    var out: Floor;
    out.clip = frame.view_proj * vec4<f32>(xz.x, 0.0, xz.y, 1.0);
    out.world = xz;
    return out;
}

const LIGHT_TILE: vec3<f32> = vec3<f32>(0.80, 0.80, 0.77);
const DARK_TILE: vec3<f32> = vec3<f32>(0.55, 0.57, 0.58);
const AMBIENT: f32 = 0.45;

@fragment
fn fs_floor(in: Floor) -> @location(0) vec4<f32> {
    let cell = vec2<i32>(floor(in.world / frame.tile));
    let tile = select(DARK_TILE, LIGHT_TILE, ((cell.x + cell.y) & 1) == 0);
    let lit = AMBIENT + (1.0 - AMBIENT) * max(frame.light.y, 0.0);
    return vec4<f32>(linear(tile) * lit, 1.0);
}
