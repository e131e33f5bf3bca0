// A sphere impostor's camera-facing quad, shared by the particles style (`sprite.wgsl`) and
// the surface style's fluid passes (`surface_common.wgsl`): the offset from the sphere's
// centre of corner `corner_index` (a triangle strip's (-1,-1), (1,-1), (-1,1), (1,1)), for
// a sphere of radius r seen from `to_eye` (the eye minus the centre) at `distance` > r.
fn impostor_corner(to_eye: vec3<f32>, distance: f32, r: f32, corner_index: u32) -> vec3<f32> {
    let back = to_eye / distance;
    var helper = vec3<f32>(0.0, 1.0, 0.0);
    if abs(back.y) > 0.99 {
        helper = vec3<f32>(1.0, 0.0, 0.0);
    }
    let right = normalize(cross(helper, back));
    let up = cross(back, right);
    // The sphere's silhouette cone cuts the plane through its centre in this radius.
    let half_size = r / sqrt(1.0 - (r / distance) * (r / distance));
    let corner = vec2<f32>(f32(corner_index & 1u), f32(corner_index >> 1u)) * 2.0 - 1.0;
    return (right * corner.x + up * corner.y) * half_size;
}
