// Surface style, after pass 2: the tiles of TILE x TILE pixels that hold water in the fluid's
// depth, listed and counted for the smoothing and the shading (`vs_fluid_tile` in
// `surface_common.wgsl`: an instance per tile of the image, those past the count drawn
// as nothing; an indirect draw would need no such instances, but wgpu's validation of its
// arguments raced the pass that wrote them on lavapipe, drawing some tiles only). The
// smoothing makes a pixel nonzero only where it has water, or water on both sides within
// `HOLE` (3) pixels along its axis, one of which then lies in the pixel's own tile; the
// shading changes only such pixels. So the listed tiles hold every pixel those passes
// change, and outside them the smoothed depth is zero and the image the scene, as passes
// over the whole screen would leave them.

@group(0) @binding(0) var depth: texture_2d<f32>;
// `WetTiles` in `surface_common.wgsl`, its count atomic here and zeroed before.
@group(0) @binding(1) var<storage, read_write> wet: Listing;

struct Listing {
    count: atomic<u32>,
    tiles: array<u32>,
}

// One thread per tile, reading its pixels until it finds water (a dry tile reads all of
// them); the tile is listed as (y << 16) | x. On lavapipe this costs a third of a workgroup
// per tile with a barrier (docs/RENDERING.md).
@compute @workgroup_size(8, 8)
fn list_wet_tiles(@builtin(global_invocation_id) tile: vec3<u32>) {
    let size = textureDimensions(depth);
    if any(tile.xy * TILE >= size) {
        return;
    }
    let first = tile.xy * TILE;
    let last = min(first + TILE, size);
    for (var y = first.y; y < last.y; y++) {
        for (var x = first.x; x < last.x; x++) {
            if textureLoad(depth, vec2<u32>(x, y), 0).r > 0.0 {
                wet.tiles[atomicAdd(&wet.count, 1u)] = (tile.y << 16u) | tile.x;
                return;
            }
        }
    }
}
