//! The viewer's camera: where it is, where "Reset camera" takes it back to, and the
//! three ways the mouse moves it (orbit, pan, zoom). Every move is also sent to the
//! engine, whose shading depends on the eye position.

use eframe::egui;
use glam::Vec3;
use viscut_render::camera::Camera;

use crate::worker::{Command, Worker};

/// The camera and its home position.
pub struct Orbit {
    /// The camera the view is drawn with.
    pub camera: Camera,
    /// Where "Reset camera" goes (the scene's camera once the engine is built).
    pub home: Camera,
}

impl Orbit {
    /// Both at `camera`.
    pub fn new(camera: Camera) -> Self {
        Self {
            camera,
            home: camera,
        }
    }

    /// Moves the camera and tells the engine (view-dependent shading).
    pub fn set_eye(&mut self, worker: &Worker, cam: Camera) {
        self.camera = cam;
        worker.send(Command::Eye(cam.position));
    }

    /// Orbits around the target by a mouse drag of `dl` points.
    pub fn orbit(&mut self, worker: &Worker, dl: egui::Vec2) {
        let cam = self.camera.orbit(dl.x * 0.008, dl.y * 0.008);
        self.set_eye(worker, cam);
    }

    /// Pans (camera and target together) by a mouse drag of `dl` points in a view
    /// `h` points high, so the point under the target follows the mouse.
    pub fn pan(&mut self, worker: &Worker, dl: egui::Vec2, h: f32) {
        let c = self.camera;
        let fwd = (c.target - c.position).normalize();
        let right = fwd.cross(c.up).normalize();
        let up = right.cross(fwd);
        let k = (c.target - c.position).length() * 2.0 * (c.fov_y * 0.5).tan() / h;
        let shift = (-right * dl.x + up * dl.y) * k;
        self.set_eye(
            worker,
            Camera {
                position: c.position + shift,
                target: c.target + shift,
                ..c
            },
        );
    }

    /// Zooms towards the target by a wheel scroll of `scroll` points (never closer
    /// than 1e-3).
    pub fn zoom(&mut self, worker: &Worker, scroll: f32) {
        let c = self.camera;
        let off = (c.position - c.target) * (-scroll * 0.002).exp();
        if off.length() > 1e-3 {
            self.set_eye(
                worker,
                Camera {
                    position: c.target + off,
                    ..c
                },
            );
        }
    }
}

/// The camera the viewer starts with, before the engine reports the scene's.
pub fn initial_camera(fov_deg: f32) -> Camera {
    Camera {
        position: Vec3::new(3.0, 2.0, 3.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y: fov_deg.to_radians(),
    }
}
