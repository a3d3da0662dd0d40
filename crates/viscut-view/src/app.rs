//! The viewer's state ([`ViewerApp`]), grouped by concept, and its frame: take the
//! engine's events, save arrived screenshots, lay out the menu, status line, side panel
//! and 3-D view, then drive measurement or screenshot mode.

use std::sync::Arc;
use std::time::Instant;

use eframe::egui;
use glam::Vec3;
use viscut_core::brdf::Brdf;
use viscut_render::camera::Camera;
use viscut_scene::scene::Scene;

use crate::gpu::{VersionedMap, ViewGpu};
use crate::lighting::{ImageLook, Lighting};
use crate::measure::Measuring;
use crate::message::{Message, Messages, Severity};
use crate::orbit::{Orbit, initial_camera};
use crate::quit::Quit;
use crate::screenshot::Screenshots;
use crate::status::FrameStats;
use crate::view3d::Selection;
use crate::worker::{Event, SceneInfo, Shaded, Worker};
use crate::{Outcome, ViewOptions};

/// What the engine has reported: the scene as built and the last complete result.
#[derive(Default)]
pub struct EngineView {
    /// The scene as built, once it is.
    pub info: Option<SceneInfo>,
    /// The last complete result.
    pub shaded: Option<Arc<Shaded>>,
    /// Its colours per object, shared with the GPU frame.
    pub colors: Vec<Arc<Vec<Vec3>>>,
    /// Version of the geometry (the GPU re-uploads meshes when it changes).
    pub geometry_version: u64,
}

/// The user's per-object edits.
#[derive(Default)]
pub struct Edits {
    /// Current translations of the objects.
    pub translations: Vec<Vec3>,
    /// Current rotations, as typed: degrees about the world's X, then Y, then Z (the
    /// scene file's `euler`).
    pub eulers: Vec<[f32; 3]>,
    /// Current materials.
    pub brdfs: Vec<Brdf>,
}

/// The viewer's state.
pub struct ViewerApp {
    pub(crate) scene: Scene,
    pub(crate) worker: Worker,
    pub(crate) engine: EngineView,
    pub(crate) edits: Edits,
    pub(crate) orbit: Orbit,
    pub(crate) selection: Selection,
    pub(crate) lighting: Lighting,
    pub(crate) image: ImageLook,
    pub(crate) save_scene_path: String,
    pub(crate) messages: Messages,
    pub(crate) stats: FrameStats,
    pub(crate) has_gpu: bool,
    pub(crate) shots: Screenshots,
    pub(crate) outcome: Outcome,
    pub(crate) view_rect: egui::Rect,
    pub(crate) measure: Option<Measuring>,
    pub(crate) quit: Quit,
    /// Results received so far (for tests).
    pub results: u64,
}

impl ViewerApp {
    /// A viewer on `opts.scene`, building its engine in the background.
    pub fn new(cc: &eframe::CreationContext<'_>, opts: ViewOptions, outcome: Outcome) -> Self {
        let has_gpu = match &cc.wgpu_render_state {
            Some(rs) => {
                ViewGpu::install(rs);
                true
            }
            None => false,
        };
        let ctx = cc.egui_ctx.clone();
        let worker = Worker::spawn(opts.scene.clone(), opts.build.clone(), move || {
            ctx.request_repaint()
        });
        let env = &opts.scene.file.environment;
        let camera = initial_camera(opts.scene.file.camera.fov);
        let im = &opts.scene.file.image;
        Self {
            save_scene_path: opts
                .scene_path
                .as_ref()
                .map(|p| p.with_extension("edited.toml").display().to_string())
                .unwrap_or_else(|| "scene.toml".into()),
            lighting: Lighting {
                map_path: env
                    .map
                    .as_ref()
                    .map(|m| opts.scene.resolve(m).display().to_string())
                    .unwrap_or_default(),
                rotation_deg: env.rotation,
                intensity: env.intensity,
                background: env.background,
                map: None,
            },
            image: ImageLook {
                exposure: im.exposure,
                tonemap: im.tonemap,
            },
            scene: opts.scene,
            worker,
            engine: EngineView {
                geometry_version: 1,
                ..Default::default()
            },
            edits: Edits::default(),
            orbit: Orbit::new(camera),
            selection: Selection::default(),
            messages: Messages::default(),
            stats: FrameStats::default(),
            has_gpu,
            shots: Screenshots::new(opts.screenshot),
            outcome,
            view_rect: egui::Rect::NOTHING,
            measure: opts.measure.map(Measuring::new),
            quit: Quit::default(),
            results: 0,
        }
    }

    /// Sets the text of the environment map field (as typing into it does).
    pub fn set_map_path(&mut self, p: &str) {
        self.lighting.map_path = p.to_string();
    }

    /// Where the 3-D view was last drawn (points).
    pub fn view_rect(&self) -> egui::Rect {
        self.view_rect
    }

    /// The screen position (points) of a world point in the 3-D view, if in front.
    pub fn project(&self, p: Vec3) -> Option<egui::Pos2> {
        let r = self.view_rect;
        let vp = self.orbit.camera.projection(
            r.width() / r.height(),
            self.engine.info.as_ref().map_or(1.0, |i| i.bounds.1 * 4.0),
        ) * self.orbit.camera.view();
        let c = vp * p.extend(1.0);
        (c.w > 0.0).then(|| {
            egui::pos2(
                r.min.x + (c.x / c.w + 1.0) * 0.5 * r.width(),
                r.min.y + (1.0 - c.y / c.w) * 0.5 * r.height(),
            )
        })
    }

    /// Whether the engine has delivered a result.
    pub fn ready(&self) -> bool {
        self.engine.shaded.is_some()
    }

    /// Current translations of the objects.
    pub fn translations(&self) -> &[Vec3] {
        &self.edits.translations
    }

    /// Current rotation of object i.
    pub fn rotation_of(&self, i: usize) -> glam::Quat {
        self.edits.rotation(i)
    }

    /// Current materials.
    pub fn brdfs(&self) -> &[Brdf] {
        &self.edits.brdfs
    }

    /// Current environment rotation, degrees.
    pub fn rotation(&self) -> f32 {
        self.lighting.rotation_deg
    }

    /// The last complete result.
    pub fn shaded(&self) -> Option<&Arc<Shaded>> {
        self.engine.shaded.as_ref()
    }

    /// Messages shown to the user.
    pub fn messages(&self) -> impl Iterator<Item = &String> {
        self.messages.texts()
    }

    /// The camera.
    pub fn camera(&self) -> &Camera {
        &self.orbit.camera
    }

    /// Takes the engine's events.
    fn receive(&mut self) {
        for e in self.worker.poll() {
            match e {
                Event::Ready(info) => {
                    self.edits.translations = info.objects.iter().map(|o| o.translation).collect();
                    self.edits.eulers = info
                        .objects
                        .iter()
                        .map(|o| crate::angles::euler_of(o.rotation))
                        .collect();
                    self.edits.brdfs = info.objects.iter().map(|o| o.brdf.clone()).collect();
                    self.orbit.camera = info.camera;
                    self.orbit.home = info.camera;
                    self.lighting.map = Some(VersionedMap {
                        map: info.map.clone(),
                        version: 1,
                    });
                    self.selection.selected = info.objects.iter().position(|o| !o.is_ground);
                    self.engine.info = Some(*info);
                    self.engine.geometry_version += 1;
                    self.mark_saved();
                }
                Event::Shaded(s) => {
                    self.engine.colors = s.colors.iter().map(|c| Arc::new(c.clone())).collect();
                    self.engine.shaded = Some(s);
                    self.results += 1;
                    self.shots.frames_since_result = 0;
                }
                Event::Map(m, name) => {
                    self.lighting.new_map(m);
                    self.messages
                        .say(Message::info(format!("environment: {name}")));
                }
                Event::Message(m) => {
                    if self.shots.mode.is_some() && m.severity == Severity::Error {
                        *self.outcome.lock().expect("not poisoned") = Some(Err(m.text.clone()));
                    }
                    self.messages.say(m);
                }
            }
        }
    }
}

impl eframe::App for ViewerApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.stats.tick(Instant::now());
        self.receive();
        self.screenshots(&ctx);
        egui::Panel::top("menu").show(ui, |ui| self.menu(ui));
        egui::Panel::bottom("status").show(ui, |ui| self.status(ui));
        egui::Panel::left("panel")
            .resizable(true)
            .default_size(260.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.side_panel(ui));
            });
        egui::CentralPanel::default().show(ui, |ui| self.view(ui));
        self.measure_step(&ctx);
        // Screenshot mode: once a result has been on screen, capture and close.
        self.screenshot_mode_step(&ctx);
        self.quit_step(&ctx);
    }
}

impl Edits {
    /// Object i's rotation.
    pub fn rotation(&self, i: usize) -> glam::Quat {
        self.eulers
            .get(i)
            .map_or(glam::Quat::IDENTITY, |e| crate::angles::rotation_of(*e))
    }
}
