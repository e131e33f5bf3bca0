//! The camera: where the eye is, the perspective that frames the tank, and the key light.

use glam::{Mat4, Vec3};

/// From the target towards the default eye: in front (+z), to the left (-x) and above (+y).
const DEFAULT_DIRECTION: Vec3 = Vec3::new(-0.6, 0.55, 1.0);

/// Share of the image's half-width and half-height the fitted box may fill.
const FILL: f32 = 0.92;

/// The axis-aligned box the camera frames.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub min: Vec3,
    pub max: Vec3,
}

impl Bounds {
    /// Corner `i` (0..8) takes `max` on the axes whose bit (x 1, y 2, z 4) is set.
    pub fn corner(&self, i: usize) -> Vec3 {
        let bits = glam::BVec3::new(i & 1 != 0, i & 2 != 0, i & 4 != 0);
        Vec3::select(bits, self.max, self.min)
    }

    /// The box grown by `margin` on every side.
    pub fn grown(&self, margin: f32) -> Bounds {
        Bounds {
            min: self.min - margin,
            max: self.max + margin,
        }
    }

    fn corners(&self) -> [Vec3; 8] {
        std::array::from_fn(|i| self.corner(i))
    }

    fn centre(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }
}

/// The world's up (y), unless the view looks straight along it.
fn up_for(forward: Vec3) -> Vec3 {
    if forward.normalize().y.abs() > 0.999 {
        Vec3::NEG_Z
    } else {
        Vec3::Y
    }
}

/// The nearest eye on the line from `target` along the default direction that keeps every
/// corner of `bounds` inside the image, with a margin.
pub fn fitted_eye(target: Vec3, bounds: Bounds, fov_y: f32, aspect: f32) -> Vec3 {
    let back = DEFAULT_DIRECTION.normalize();
    let right = up_for(-back).cross(back).normalize();
    let up = back.cross(right);
    let tan_y = (fov_y * 0.5).tan() * FILL;
    let tan_x = tan_y * aspect;
    let distance = bounds
        .corners()
        .iter()
        .map(|&corner| {
            let q = corner - target;
            let towards_eye = q.dot(back);
            towards_eye + (q.dot(right).abs() / tan_x).max(q.dot(up).abs() / tan_y)
        })
        .fold(0.0, f32::max);
    target + back * distance
}

/// World to the eye's frame, which looks along its -z with y up.
pub fn world_to_eye(eye: Vec3, target: Vec3) -> Mat4 {
    Mat4::look_at_rh(eye, target, up_for(target - eye))
}

/// World to clip space for an eye looking at `target`, with near and far planes that hold
/// `bounds` and as much again around it (splashes above the rim).
pub fn view_projection(eye: Vec3, target: Vec3, fov_y: f32, aspect: f32, bounds: Bounds) -> Mat4 {
    let view = world_to_eye(eye, target);
    let reach = (bounds.max - bounds.min).length();
    let distance = (bounds.centre() - eye).length();
    let far = distance + reach;
    let near = (distance - reach).max(far * 1e-3);
    Mat4::perspective_rh(fov_y, aspect, near, far) * view
}

/// Unit vector towards the key light: above and to the left of the viewer, and behind them,
/// so the visible side of every sphere is lit whatever the camera.
pub fn key_light(view_proj: Mat4, eye: Vec3) -> Vec3 {
    let clip_to_world = view_proj.inverse();
    let centre = clip_to_world.project_point3(Vec3::new(0.0, 0.0, 0.5));
    let right = (clip_to_world.project_point3(Vec3::new(1.0, 0.0, 0.5)) - centre).normalize();
    let up = (clip_to_world.project_point3(Vec3::new(0.0, 1.0, 0.5)) - centre).normalize();
    let back = (eye - centre).normalize();
    (-0.45 * right + 0.7 * up + 0.55 * back).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    const TANK: Bounds = Bounds {
        min: Vec3::ZERO,
        max: Vec3::new(1.2, 0.5, 0.4),
    };

    #[test]
    fn the_default_eye_frames_every_corner_with_a_margin() {
        let (fov, aspect) = (35f32.to_radians(), 16.0 / 9.0);
        let target = TANK.centre();
        let eye = fitted_eye(target, TANK, fov, aspect);
        let view_proj = view_projection(eye, target, fov, aspect, TANK);
        let mut widest = Vec3::ZERO;
        for corner in TANK.corners() {
            let ndc = view_proj.project_point3(corner);
            assert!(
                ndc.x.abs() <= FILL + 1e-4 && ndc.y.abs() <= FILL + 1e-4,
                "{ndc}"
            );
            assert!((0.0..1.0).contains(&ndc.z), "{ndc}");
            widest = widest.max(ndc.abs());
        }
        // Fitted, not merely inside: one extent touches the margin.
        assert!(widest.x.max(widest.y) > FILL - 1e-3, "{widest}");
    }

    #[test]
    fn the_default_eye_is_in_front_left_and_above() {
        let target = TANK.centre();
        let eye = fitted_eye(target, TANK, 0.6, 1.5);
        assert!(
            eye.x < TANK.min.x && eye.y > TANK.max.y && eye.z > TANK.max.z,
            "{eye}"
        );
    }

    #[test]
    fn the_key_light_faces_the_viewer_from_the_upper_left() {
        let eye = Vec3::new(0.0, 0.0, 5.0);
        let view_proj = view_projection(eye, Vec3::ZERO, 0.6, 1.0, TANK);
        let light = key_light(view_proj, eye);
        assert!(light.x < 0.0 && light.y > 0.0 && light.z > 0.0, "{light}");
        assert!((light.length() - 1.0).abs() < 1e-5);
    }
}
