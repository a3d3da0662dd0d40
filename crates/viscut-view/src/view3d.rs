//! The 3-D view: the pointer input on it (click to select, drag an object along the
//! ground, orbit, pan, zoom) and the frame handed to the GPU paint callback
//! ([`crate::gpu`]), or a notice where there is no wgpu device.
//!
//! A dragged object moves in the horizontal plane through the point where it was
//! grabbed: the pointer's view ray is intersected with that plane and the grab offset
//! added. With Shift held, the drag turns it about +Y instead (half a degree per
//! point of horizontal movement; issue 15); the panel types any rotation.

use std::time::Instant;

use eframe::egui;
use glam::{Quat, Vec3};
use viscut_render::camera::Camera;

use crate::ViewerApp;
use crate::gpu::{DrawObject, EnvDraw, ViewFrame};
use crate::orbit::Orbit;
use crate::pick;
use crate::worker::{Command, ObjectInfo, SceneInfo, Worker};

/// An object being dragged.
pub struct Drag {
    /// Its index.
    pub object: usize,
    /// Height of the horizontal plane it moves in (that of the grabbed point).
    pub plane_y: f32,
    /// Translation minus the grabbed point.
    pub offset: Vec3,
    /// Set once the drag turns the object (Shift held): its Y angle when it started.
    pub turn: Option<f32>,
}

/// The selected object and the drag in progress.
#[derive(Default)]
pub struct Selection {
    /// The selected object.
    pub selected: Option<usize>,
    /// The object being dragged.
    pub drag: Option<Drag>,
}

/// Where the view is on screen, for turning pointer positions into view rays.
#[derive(Clone, Copy)]
struct Viewport {
    rect: egui::Rect,
    w: f32,
    h: f32,
}

impl Viewport {
    /// The view ray (origin, direction) through screen point `p`.
    fn ray_at(&self, cam: &Camera, p: egui::Pos2) -> (Vec3, Vec3) {
        (
            cam.position,
            cam.ray_dir(p.x - self.rect.min.x, p.y - self.rect.min.y, self.w, self.h),
        )
    }
}

/// What the pointer input changes.
struct Controls<'a> {
    worker: &'a Worker,
    orbit: &'a mut Orbit,
    selection: &'a mut Selection,
    translations: &'a mut Vec<Vec3>,
    /// The typed rotations (degrees about X, then Y, then Z).
    eulers: &'a mut Vec<[f32; 3]>,
}

impl Controls<'_> {
    /// Pointer input on the view: pick and drag objects, orbit, pan, zoom.
    fn handle(
        &mut self,
        ui: &egui::Ui,
        response: &egui::Response,
        vp: Viewport,
        objects: &[ObjectInfo],
    ) {
        if response.drag_started_by(egui::PointerButton::Primary)
            && let Some(p) = response.interact_pointer_pos()
        {
            self.grab(vp, p, objects);
        }
        if response.dragged_by(egui::PointerButton::Primary) {
            if self.selection.drag.is_some() {
                if ui.input(|i| i.modifiers.shift) {
                    self.turn_by(response.drag_delta().x);
                } else if let Some(p) = response.interact_pointer_pos() {
                    self.drag_to(vp, p);
                }
            } else {
                self.orbit.orbit(self.worker, response.drag_delta());
            }
        }
        if response.drag_stopped() && self.selection.drag.take().is_some() {
            self.worker.send(Command::Release);
        }
        if response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
        {
            self.orbit.pan(self.worker, response.drag_delta(), vp.h);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.orbit.zoom(self.worker, scroll);
            }
        }
        if response.clicked()
            && let Some(p) = response.interact_pointer_pos()
        {
            let (o, d) = vp.ray_at(&self.orbit.camera, p);
            let rotations = self.rotations();
            self.selection.selected = pick::pick(objects, (self.translations, &rotations), o, d)
                .map(|(i, _)| i)
                .or(self.selection.selected);
        }
    }

    /// A primary drag starts at `p`: the object hit, if any, is selected and grabbed.
    fn grab(&mut self, vp: Viewport, p: egui::Pos2, objects: &[ObjectInfo]) {
        let (o, d) = vp.ray_at(&self.orbit.camera, p);
        let rotations = self.rotations();
        let hit = pick::pick(objects, (self.translations, &rotations), o, d);
        if let Some((i, t)) = hit {
            let at = o + d * t;
            self.selection.selected = Some(i);
            self.selection.drag = Some(Drag {
                object: i,
                plane_y: at.y,
                offset: self.translations[i] - at,
                turn: None,
            });
        }
    }

    /// The objects' rotations as typed.
    fn rotations(&self) -> Vec<glam::Quat> {
        self.eulers
            .iter()
            .map(|e| crate::angles::rotation_of(*e))
            .collect()
    }

    /// Shift held: the grabbed object turns about the world's +Y with the pointer's
    /// horizontal movement, half a degree per point (composed as a quaternion, so a
    /// tipped object turns about +Y too; the typed angles follow).
    fn turn_by(&mut self, dx: f32) {
        let Some(dr) = &mut self.selection.drag else {
            return;
        };
        let i = dr.object;
        dr.turn.get_or_insert(self.eulers[i][1]);
        if dx == 0.0 || !dx.is_finite() {
            return;
        }
        let q = Quat::from_rotation_y((0.5 * dx).to_radians())
            * crate::angles::rotation_of(self.eulers[i]);
        let q = q.normalize();
        self.eulers[i] = crate::angles::euler_of(q);
        self.worker.send(Command::TurnDrag(i, q));
    }

    /// The grabbed object follows the pointer at `p` in its horizontal plane.
    fn drag_to(&mut self, vp: Viewport, p: egui::Pos2) {
        let Some(dr) = &self.selection.drag else {
            return;
        };
        let (o, d) = vp.ray_at(&self.orbit.camera, p);
        if d.y.abs() > 1e-4 {
            let t = (dr.plane_y - o.y) / d.y;
            if t > 0.0 {
                let q = o + d * t;
                let mut tr = q + dr.offset;
                tr.y = self.translations[dr.object].y;
                let i = dr.object;
                if tr.is_finite() && (tr - self.translations[i]).length() > 1e-6 {
                    self.translations[i] = tr;
                    self.worker.send(Command::Drag(i, tr));
                }
            }
        }
    }
}

impl ViewerApp {
    /// The 3-D view: input, then the frame (or a grey until the engine is built).
    pub(crate) fn view(&mut self, ui: &mut egui::Ui) {
        let (rect, response) =
            ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());
        self.view_rect = rect;
        let Some(info) = &self.engine.info else {
            ui.painter()
                .rect_filled(rect, 0.0, egui::Color32::from_gray(40));
            return;
        };
        let (w, h) = (rect.width().max(1.0), rect.height().max(1.0));
        let vp = Viewport { rect, w, h };
        Controls {
            worker: &self.worker,
            orbit: &mut self.orbit,
            selection: &mut self.selection,
            translations: &mut self.edits.translations,
            eulers: &mut self.edits.eulers,
        }
        .handle(ui, &response, vp, &info.objects);
        let ppp = ui.ctx().pixels_per_point();
        let size = [(w * ppp).round() as u32, (h * ppp).round() as u32];
        let t = Instant::now();
        if self.has_gpu && !self.engine.colors.is_empty() {
            let frame = self.frame(info, size);
            ui.painter()
                .add(eframe::egui_wgpu::Callback::new_paint_callback(rect, frame));
        } else if !self.has_gpu {
            no_gpu_notice(ui, rect);
        }
        self.stats.draw_ms = 1e3 * t.elapsed().as_secs_f64();
        if let Some(i) = self.selection.selected
            && let Some(o) = info.objects.get(i)
        {
            ui.painter().text(
                rect.left_top() + egui::vec2(8.0, 8.0),
                egui::Align2::LEFT_TOP,
                format!("selected: {}", o.name),
                egui::FontId::proportional(13.0),
                egui::Color32::WHITE,
            );
        }
    }

    /// What the GPU draws this frame, `size` pixels.
    fn frame(&self, info: &SceneInfo, size: [u32; 2]) -> ViewFrame {
        ViewFrame {
            camera: self.orbit.camera,
            scene_radius: info.bounds.1 * 4.0,
            objects: info
                .objects
                .iter()
                .enumerate()
                .map(|(i, o)| DrawObject {
                    mesh: o.mesh.clone(),
                    colors: self.engine.colors.get(i).cloned().unwrap_or_default(),
                    translation: self.edits.translations[i],
                    rotation: self.edits.rotation(i),
                })
                .collect(),
            colors_version: self.engine.shaded.as_ref().map_or(0, |s| s.version),
            geometry_version: self.engine.geometry_version,
            env: self.lighting.map.clone(),
            env_params: EnvDraw {
                rotation: self.lighting.rotation_deg.to_radians(),
                intensity: self.lighting.intensity,
                background: self.lighting.background,
            },
            exposure: self.image.exposure,
            tonemap: self.image.tonemap,
            size,
        }
    }
}

/// The view where there is no wgpu device.
fn no_gpu_notice(ui: &egui::Ui, rect: egui::Rect) {
    ui.painter()
        .rect_filled(rect, 0.0, egui::Color32::from_gray(40));
    ui.painter().text(
        rect.center(),
        egui::Align2::CENTER_CENTER,
        "no wgpu device: the 3-D view needs a GPU or lavapipe",
        egui::FontId::proportional(14.0),
        egui::Color32::LIGHT_GRAY,
    );
}
