//! A perspective pinhole camera: eye, target, up and vertical field of view, with
//! glam's right-handed look-at and perspective matrices (depth in [0, 1]).

use glam::{Mat4, Vec3};

/// A perspective camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position.
    pub position: Vec3,
    /// Point looked at.
    pub target: Vec3,
    /// Up direction.
    pub up: Vec3,
    /// Vertical field of view, radians.
    pub fov_y: f32,
}

impl Camera {
    /// World → view.
    pub fn view(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.position, self.target, self.up)
    }

    /// View → clip for an aspect ratio, with near and far planes fitted to a scene
    /// radius around the target.
    pub fn projection(&self, aspect: f32, scene_radius: f32) -> Mat4 {
        let d = (self.position - self.target).length();
        let far = (d + 4.0 * scene_radius).max(1e-3);
        let near = (far * 1e-4)
            .max((d - 4.0 * scene_radius) * 0.5)
            .max(far * 1e-5);
        glam::camera::rh::proj::directx::perspective(self.fov_y, aspect, near, far)
    }

    /// The world direction through pixel centre (x, y) of a w × h image (y down).
    pub fn ray_dir(&self, x: f32, y: f32, w: f32, h: f32) -> Vec3 {
        let fwd = (self.target - self.position).normalize();
        let right = fwd.cross(self.up).normalize();
        let up = right.cross(fwd);
        let t = (self.fov_y * 0.5).tan();
        let px = (2.0 * x / w - 1.0) * t * (w / h);
        let py = (1.0 - 2.0 * y / h) * t;
        (fwd + right * px + up * py).normalize()
    }

    /// The camera with an up that is not along the line of sight (where it is, the
    /// world axis most across the line of sight replaces it), and a message saying so;
    /// `None` when nothing needed correcting. A camera whose eye is its target is
    /// refused before it gets here (the scene check).
    pub fn upright(self) -> (Self, Option<String>) {
        let fwd = (self.target - self.position).normalize_or_zero();
        let up = self.up.normalize_or_zero();
        if fwd == Vec3::ZERO || fwd.cross(up).length() > 1e-4 {
            return (self, None);
        }
        let axis = [Vec3::Y, Vec3::NEG_Z, Vec3::X]
            .into_iter()
            .min_by(|a, b| fwd.dot(*a).abs().total_cmp(&fwd.dot(*b).abs()))
            .expect("three axes");
        let message = format!(
            "camera.up {:?} lies along the line of sight; using {:?} instead",
            self.up.to_array(),
            axis.to_array()
        );
        (Self { up: axis, ..self }, Some(message))
    }

    /// A camera that frames a bounding sphere from a three-quarter view above.
    pub fn framing(centre: Vec3, radius: f32, fov_y: f32) -> Self {
        let dir = Vec3::new(0.55, 0.42, 0.72).normalize();
        let dist = radius / (fov_y * 0.5).sin() * 1.1;
        Self {
            position: centre + dir * dist,
            target: centre,
            up: Vec3::Y,
            fov_y,
        }
    }

    /// The camera turned about the target: `yaw` about +Y, `pitch` up, radians.
    pub fn orbit(&self, yaw: f32, pitch: f32) -> Self {
        let off = self.position - self.target;
        let r = off.length();
        let mut theta = (off.y / r).clamp(-1.0, 1.0).acos();
        let mut phi = off.z.atan2(off.x);
        phi -= yaw;
        theta = (theta - pitch).clamp(0.02, std::f32::consts::PI - 0.02);
        let p = Vec3::new(
            theta.sin() * phi.cos(),
            theta.cos(),
            theta.sin() * phi.sin(),
        ) * r;
        Self {
            position: self.target + p,
            ..*self
        }
    }
}
