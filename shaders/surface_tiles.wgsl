// Surface style, after pass 2: the tiles of TILE x TILE pixels that hold water in the fluid's
// depth, listed and counted for the smoothing and the shading (`vs_fluid_tile` in
// `surface_common.wgsl`: an instance per tile of the image, those past the count drawn as
// nothing; an indirect draw would need no such instances, but wgpu's validation of its
// arguments raced the pass that wrote them on lavapipe, drawing some tiles only). Only the
// tiles that a fluid sphere's quad covers (`vs_impostor`) are read, since water can lie
// nowhere else; of those, the ones whose spheres are all hidden hold none. The smoothing
// makes a pixel nonzero only where it has water, or water on both sides within `HOLE` (3)
// pixels along its axis, one of which then lies in the pixel's own tile; the shading changes
// only such pixels. So the listed tiles hold every pixel those passes change, and outside
// them the smoothed depth is zero and the image the scene, as passes over the whole screen
// would leave them.

// One mark per tile, zeroed before.
@group(1) @binding(0) var<storage, read_write> covered: array<atomic<u32>>;
// The moving particles, as the fluid's passes draw them.
@group(1) @binding(1) var<storage, read> position: array<vec4<f32>>;
// `WetTiles` in `surface_common.wgsl`, its count atomic here and zeroed before.
@group(2) @binding(0) var<storage, read_write> wet: Listing;
@group(2) @binding(1) var depth: texture_2d<f32>;

struct Listing {
    count: atomic<u32>,
    tiles: array<u32>,
}

fn tile_counts() -> vec2<u32> {
    return (vec2<u32>(frame.size) + TILE - 1u) / TILE;
}

// The pixels (x, y from the top) that the quad of sphere `centre` may cover: the box of its
// corners' projections, a pixel wider on each side for the rasteriser's rounding; the whole
// image when a corner lies behind the eye.
fn quad_pixels(centre: vec3<f32>, to_eye: vec3<f32>, distance: f32) -> vec4<f32> {
    var lo = vec2<f32>(3.4e38);
    var hi = vec2<f32>(-3.4e38);
    for (var corner = 0u; corner < 4u; corner++) {
        let offset = impostor_corner(to_eye, distance, frame.radius, corner);
        let clip = frame.view_proj * vec4<f32>(centre + offset, 1.0);
        if clip.w <= 0.0 {
            return vec4<f32>(vec2<f32>(0.0), frame.size);
        }
        let ndc = clip.xy / clip.w;
        let pixel = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5) * frame.size;
        lo = min(lo, pixel);
        hi = max(hi, pixel);
    }
    return vec4<f32>(lo - 1.0, hi + 1.0);
}

// One thread per particle: each fluid sphere marks the tiles its quad covers.
@compute @workgroup_size(64)
fn mark_covered_tiles(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&position) {
        return;
    }
    let p = position[i];
    let to_eye = frame.eye - p.xyz;
    let distance = length(to_eye);
    if u32(p.w + 0.5) != FLUID || distance <= frame.radius {
        return;
    }
    let box = quad_pixels(p.xyz, to_eye, distance);
    if any(box.zw < vec2<f32>(0.0)) || any(box.xy >= frame.size) {
        return;
    }
    let counts = tile_counts();
    let first = vec2<u32>(max(box.xy, vec2<f32>(0.0))) / TILE;
    let last = min(vec2<u32>(min(box.zw, frame.size - 1.0)) / TILE, counts - 1u);
    for (var y = first.y; y <= last.y; y++) {
        for (var x = first.x; x <= last.x; x++) {
            atomicStore(&covered[y * counts.x + x], 1u);
        }
    }
}

// One thread per tile: a covered one read until its first pixel with water, and then
// listed as (y << 16) | x.
@compute @workgroup_size(8, 8)
fn list_wet_tiles(@builtin(global_invocation_id) tile: vec3<u32>) {
    let counts = tile_counts();
    if any(tile.xy >= counts) || atomicLoad(&covered[tile.y * counts.x + tile.x]) == 0u {
        return;
    }
    let first = tile.xy * TILE;
    let last = min(first + TILE, vec2<u32>(frame.size));
    for (var y = first.y; y < last.y; y++) {
        for (var x = first.x; x < last.x; x++) {
            if textureLoad(depth, vec2<u32>(x, y), 0).r > 0.0 {
                wet.tiles[atomicAdd(&wet.count, 1u)] = (tile.y << 16u) | tile.x;
                return;
            }
        }
    }
}
