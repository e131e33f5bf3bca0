// The tank's inner box as 12 depth-tested lines.

struct Outline {
    view_proj: mat4x4<f32>,
    // Linear RGB (w unused).
    colour: vec4<f32>,
}

@group(0) @binding(0) var<uniform> outline: Outline;

@vertex
fn vs_main(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return outline.view_proj * vec4<f32>(position, 1.0);
}

@fragment
fn fs_main() -> @location(0) vec4<f32> {
    return vec4<f32>(outline.colour.rgb, 1.0);
}
