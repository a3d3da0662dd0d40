//! # viscut-view
//!
//! `viscut view`: the interactive viewer (eframe/egui on wgpu).
//!
//! - Orbit (left-drag on the background), pan (right- or middle-drag), zoom (wheel).
//! - Click an object to select it; drag it along the ground (translation only, as the
//!   method allows), or type its position.
//! - A material panel for the selected object (the model and its parameters, through
//!   the BRDFs' parameter visitor) and an environment panel (map file, rotation,
//!   intensity, background), all live.
//! - Edits go to the engine's thread ([`worker`]): BRDF, view and lighting edits
//!   re-shade from the cached merged cuts, a move re-merges only the vertices it
//!   touches; the interface never waits and shows the last complete result until the
//!   next one is ready.
//! - A status line with the last merge, shade and draw times, vertex count and mean
//!   cut size; the screenshot (PNG) and the edited scene (TOML) can be saved; errors
//!   (a bad map, a missing model) show as messages in the window.

pub mod gpu;
pub mod pick;
pub mod worker;

use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Instant;

use eframe::egui;
use glam::Vec3;
use viscut_core::brdf::{Brdf, ParamVisitor, ScalarParam};
use viscut_core::light::EnvMap;
use viscut_render::camera::Camera;
use viscut_render::image_io::Tonemap;
use viscut_scene::build::BuildOptions;
use viscut_scene::scene::Scene;

use crate::gpu::{DrawObject, ViewFrame, ViewGpu};
use crate::worker::{Command, Event, SceneInfo, Shaded, Worker};

/// How the viewer starts.
#[derive(Clone, Debug)]
pub struct ViewOptions {
    /// The scene (already loaded).
    pub scene: Scene,
    /// Where the scene came from, for "save".
    pub scene_path: Option<PathBuf>,
    /// Build options (back end, method).
    pub build: BuildOptions,
    /// Render one frame, save it here and exit.
    pub screenshot: Option<PathBuf>,
    /// Window size in points.
    pub size: [f32; 2],
    /// Measure interactivity (frames per second while a BRDF slider moves, time from
    /// releasing a dragged object to its shadows updated), write JSON here and exit.
    pub measure: Option<PathBuf>,
}

/// What `--measure` records.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Measurement {
    /// Frames drawn while the exponent changed every frame.
    pub slider_frames: u32,
    /// Their frames per second.
    pub slider_fps: f64,
    /// Median frame time, ms.
    pub slider_median_frame_ms: f64,
    /// Results (re-shades) delivered meanwhile.
    pub slider_results: u64,
    /// Times from releasing a dragged object to the result at its final position, s.
    pub release_to_shadows: Vec<f64>,
    /// Median of those, s.
    pub release_to_shadows_median: f64,
    /// Vertices of the scene.
    pub vertices: usize,
    /// Size of the 3-D view in pixels.
    pub view_pixels: [u32; 2],
}

#[derive(Default)]
struct Measuring {
    phase: u32,
    frame: u32,
    t0: Option<Instant>,
    frames: Vec<f64>,
    results0: u64,
    release: Option<(Instant, Vec3)>,
    drags: u32,
    m: Measurement,
}

/// How a screenshot run ended.
pub type Outcome = Arc<Mutex<Option<Result<PathBuf, String>>>>;

struct Drag {
    object: usize,
    plane_y: f32,
    offset: Vec3,
}

/// The viewer's state.
pub struct ViewerApp {
    scene: Scene,
    worker: Worker,
    info: Option<SceneInfo>,
    shaded: Option<Arc<Shaded>>,
    colors: Vec<Arc<Vec<Vec3>>>,
    translations: Vec<Vec3>,
    brdfs: Vec<Brdf>,
    camera: Camera,
    home: Camera,
    selected: Option<usize>,
    drag: Option<Drag>,
    rotation_deg: f32,
    intensity: f32,
    background: bool,
    exposure: f32,
    tonemap: Tonemap,
    map: Option<(Arc<EnvMap>, u64)>,
    map_path: String,
    save_scene_path: String,
    screenshot_path: String,
    messages: VecDeque<String>,
    geometry_version: u64,
    frame_times: VecDeque<f64>,
    last_frame: Option<Instant>,
    draw_ms: f64,
    has_gpu: bool,
    screenshot_mode: Option<PathBuf>,
    screenshot_pending: bool,
    frames_since_result: u32,
    outcome: Outcome,
    shot_inbox: Arc<Mutex<Vec<Arc<egui::ColorImage>>>>,
    view_rect: egui::Rect,
    measure: Option<(PathBuf, Measuring)>,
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
        let camera = Camera {
            position: Vec3::new(3.0, 2.0, 3.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y: opts.scene.file.camera.fov.to_radians(),
        };
        let im = &opts.scene.file.image;
        Self {
            save_scene_path: opts
                .scene_path
                .as_ref()
                .map(|p| p.with_extension("edited.toml").display().to_string())
                .unwrap_or_else(|| "scene.toml".into()),
            screenshot_path: "screenshot.png".into(),
            map_path: env
                .map
                .as_ref()
                .map(|m| opts.scene.resolve(m).display().to_string())
                .unwrap_or_default(),
            rotation_deg: env.rotation,
            intensity: env.intensity,
            background: env.background,
            exposure: im.exposure,
            tonemap: im.tonemap,
            scene: opts.scene,
            worker,
            info: None,
            shaded: None,
            colors: Vec::new(),
            translations: Vec::new(),
            brdfs: Vec::new(),
            camera,
            home: camera,
            selected: None,
            drag: None,
            map: None,
            messages: VecDeque::new(),
            geometry_version: 1,
            frame_times: VecDeque::new(),
            last_frame: None,
            draw_ms: 0.0,
            has_gpu,
            screenshot_mode: opts.screenshot,
            screenshot_pending: false,
            frames_since_result: 0,
            outcome,
            shot_inbox: Arc::new(Mutex::new(Vec::new())),
            view_rect: egui::Rect::NOTHING,
            measure: opts.measure.map(|p| (p, Measuring::default())),
            results: 0,
        }
    }

    /// Sets the text of the environment map field (as typing into it does).
    pub fn set_map_path(&mut self, p: &str) {
        self.map_path = p.to_string();
    }

    /// Where the 3-D view was last drawn (points).
    pub fn view_rect(&self) -> egui::Rect {
        self.view_rect
    }

    /// The screen position (points) of a world point in the 3-D view, if in front.
    pub fn project(&self, p: Vec3) -> Option<egui::Pos2> {
        let r = self.view_rect;
        let vp = self.camera.projection(
            r.width() / r.height(),
            self.info.as_ref().map_or(1.0, |i| i.bounds.1 * 4.0),
        ) * self.camera.view();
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
        self.shaded.is_some()
    }

    /// Current translations of the objects.
    pub fn translations(&self) -> &[Vec3] {
        &self.translations
    }

    /// Current materials.
    pub fn brdfs(&self) -> &[Brdf] {
        &self.brdfs
    }

    /// Current environment rotation, degrees.
    pub fn rotation(&self) -> f32 {
        self.rotation_deg
    }

    /// The last complete result.
    pub fn shaded(&self) -> Option<&Arc<Shaded>> {
        self.shaded.as_ref()
    }

    /// Messages shown to the user.
    pub fn messages(&self) -> impl Iterator<Item = &String> {
        self.messages.iter()
    }

    /// The camera.
    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    fn say(&mut self, m: String) {
        self.messages.push_back(m);
        while self.messages.len() > 6 {
            self.messages.pop_front();
        }
    }

    fn receive(&mut self) {
        for e in self.worker.poll() {
            match e {
                Event::Ready(info) => {
                    self.translations = info.objects.iter().map(|o| o.translation).collect();
                    self.brdfs = info.objects.iter().map(|o| o.brdf.clone()).collect();
                    self.camera = info.camera;
                    self.home = info.camera;
                    self.map = Some((info.map.clone(), 1));
                    self.selected = info.objects.iter().position(|o| !o.is_ground);
                    self.info = Some(*info);
                    self.geometry_version += 1;
                }
                Event::Shaded(s) => {
                    self.colors = s.colors.iter().map(|c| Arc::new(c.clone())).collect();
                    self.shaded = Some(s);
                    self.results += 1;
                    self.frames_since_result = 0;
                }
                Event::Map(m, name) => {
                    let v = self.map.as_ref().map_or(1, |x| x.1) + 1;
                    self.map = Some((m, v));
                    self.say(format!("environment: {name}"));
                }
                Event::Error(m) => {
                    if self.screenshot_mode.is_some() && !m.starts_with("warning") {
                        *self.outcome.lock().expect("not poisoned") = Some(Err(m.clone()));
                    }
                    self.say(m);
                }
            }
        }
    }

    fn set_eye(&mut self, cam: Camera) {
        set_eye(&mut self.camera, &self.worker, cam);
    }

    fn side_panel(&mut self, ui: &mut egui::Ui) {
        let Some(info) = &self.info else {
            ui.spinner();
            ui.label("building the scene (precomputing what is missing)…");
            return;
        };
        let names: Vec<(String, bool)> = info
            .objects
            .iter()
            .map(|o| (o.name.clone(), o.is_ground))
            .collect();
        ui.heading("Objects");
        for (i, (name, ground)) in names.iter().enumerate() {
            let label = if *ground {
                format!("{name} (ground)")
            } else {
                name.clone()
            };
            if ui
                .selectable_label(self.selected == Some(i), label)
                .clicked()
            {
                self.selected = Some(i);
            }
        }
        if let Some(i) = self.selected {
            ui.separator();
            ui.label(format!("Position of {}", names[i].0));
            let mut t = self.translations[i];
            let mut changed = false;
            ui.horizontal(|ui| {
                for (axis, v) in ["x", "y", "z"].iter().zip(t.as_mut().iter_mut()) {
                    ui.label(*axis);
                    changed |= ui
                        .add(egui::DragValue::new(v).speed(0.01).max_decimals(3))
                        .changed();
                }
            });
            if changed && t.is_finite() {
                self.translations[i] = t;
                self.worker.send(Command::Move(i, t));
            }
            ui.separator();
            ui.heading("Material");
            let mut brdf = self.brdfs[i].clone();
            let mut changed = false;
            egui::ComboBox::from_label("model")
                .selected_text(brdf.name())
                .show_ui(ui, |ui| {
                    for m in Brdf::MODELS {
                        if ui.selectable_label(brdf.name() == m, m).clicked()
                            && brdf.name() != m
                            && let Ok(b) = brdf.with_model(m)
                        {
                            brdf = b;
                            changed = true;
                        }
                    }
                });
            let mut v = UiParams { ui, changed: false };
            brdf.visit(&mut v);
            changed |= v.changed;
            if changed {
                self.brdfs[i] = brdf.clone();
                self.worker.send(Command::Brdf(i, brdf));
            }
        }
        ui.separator();
        ui.heading("Environment");
        ui.horizontal(|ui| {
            ui.add(
                egui::TextEdit::singleline(&mut self.map_path)
                    .desired_width(150.0)
                    .hint_text("map.hdr or .exr"),
            );
            if ui.button("Load").clicked() {
                let p = PathBuf::from(self.map_path.trim());
                self.worker.send(Command::Map(p));
            }
        });
        if ui
            .add(
                egui::Slider::new(&mut self.rotation_deg, -180.0..=180.0)
                    .text("rotation")
                    .suffix("°"),
            )
            .changed()
        {
            self.worker
                .send(Command::Rotation(self.rotation_deg.to_radians()));
        }
        if ui
            .add(
                egui::Slider::new(&mut self.intensity, 0.0..=8.0)
                    .logarithmic(true)
                    .text("intensity"),
            )
            .changed()
        {
            self.worker.send(Command::Intensity(self.intensity));
        }
        if ui
            .checkbox(&mut self.background, "show background")
            .changed()
        {
            self.worker.send(Command::Background(self.background));
        }
        ui.separator();
        ui.heading("Image");
        ui.add(
            egui::Slider::new(&mut self.exposure, -8.0..=8.0)
                .text("exposure")
                .suffix(" EV"),
        );
        egui::ComboBox::from_label("tone map")
            .selected_text(format!("{:?}", self.tonemap))
            .show_ui(ui, |ui| {
                for t in [Tonemap::Aces, Tonemap::Reinhard, Tonemap::Clamp] {
                    ui.selectable_value(&mut self.tonemap, t, format!("{t:?}"));
                }
            });
        if ui.button("Reset camera").clicked() {
            let home = self.home;
            self.set_eye(home);
        }
    }

    fn menu(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.label("viscut");
            ui.separator();
            ui.add(egui::TextEdit::singleline(&mut self.screenshot_path).desired_width(160.0));
            if ui.button("Save screenshot").clicked() {
                self.request_screenshot(ui.ctx());
            }
            ui.separator();
            ui.add(egui::TextEdit::singleline(&mut self.save_scene_path).desired_width(160.0));
            if ui.button("Save scene").clicked() {
                let p = PathBuf::from(self.save_scene_path.trim());
                let m = match self.save_scene(&p) {
                    Ok(()) => format!("scene saved to {}", p.display()),
                    Err(e) => format!("cannot save the scene: {e}"),
                };
                self.say(m);
            }
        });
    }

    /// The scene as edited (positions, materials, lighting, exposure).
    pub fn edited_scene(&self) -> Scene {
        let mut s = self.scene.clone();
        for (i, o) in s.file.objects.iter_mut().enumerate() {
            if let Some(t) = self.translations.get(i) {
                o.translation = t.to_array();
            }
            if let Some(b) = self.brdfs.get(i) {
                o.material = b.clone();
            }
        }
        let env = &mut s.file.environment;
        env.rotation = self.rotation_deg;
        env.intensity = self.intensity;
        env.background = self.background;
        if !self.map_path.trim().is_empty() {
            env.map = Some(PathBuf::from(self.map_path.trim()));
        }
        s.file.image.exposure = self.exposure;
        s.file.image.tonemap = self.tonemap;
        s.file.camera.position = Some(self.camera.position.to_array());
        s.file.camera.target = Some(self.camera.target.to_array());
        s
    }

    /// Writes the edited scene (TOML) atomically, map and mesh paths made absolute.
    pub fn save_scene(&self, path: &std::path::Path) -> Result<(), String> {
        let mut s = self.edited_scene();
        for o in &mut s.file.objects {
            if let Some(m) = &o.mesh {
                o.mesh = Some(std::path::absolute(s.base.join(m)).map_err(|e| e.to_string())?);
            }
        }
        if let Some(m) = &s.file.environment.map {
            s.file.environment.map = Some(
                std::path::absolute(if m.is_absolute() {
                    m.clone()
                } else {
                    std::env::current_dir().map_err(|e| e.to_string())?.join(m)
                })
                .map_err(|e| e.to_string())?,
            );
        }
        if let Some(c) = &s.file.precompute.data_dir {
            s.file.precompute.data_dir =
                Some(std::path::absolute(s.base.join(c)).map_err(|e| e.to_string())?);
        } else {
            s.file.precompute.data_dir =
                Some(std::path::absolute(s.data_dir()).map_err(|e| e.to_string())?);
        }
        let text = s.to_toml();
        viscut_core::format::write_atomic(path, text.as_bytes())
            .map_err(|e| format!("{}: {e}", path.display()))
    }

    fn status(&self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            match (&self.shaded, &self.info) {
                (Some(s), Some(info)) => {
                    let fps = if self.frame_times.len() > 1 { self.frame_times.len() as f64 / self.frame_times.iter().sum::<f64>() } else { 0.0 };
                    ui.label(format!(
                        "merge {:.1} ms ({} vertices) · shade {:.1} ms · draw {:.2} ms · {} vertices · mean cut {:.0} nodes · {:.0} fps",
                        1e3 * s.times.merge,
                        s.times.merged,
                        1e3 * s.times.shade,
                        self.draw_ms,
                        info.vertices,
                        s.mean_cut,
                        fps
                    ));
                }
                _ => {
                    ui.label("building…");
                }
            }
            if let Some(m) = self.messages.back() {
                ui.separator();
                ui.colored_label(if m.starts_with("warning") || m.starts_with("scene saved") || m.starts_with("screenshot") || m.starts_with("environment") { ui.visuals().text_color() } else { egui::Color32::from_rgb(230, 90, 70) }, m);
            }
        });
    }

    fn view(&mut self, ui: &mut egui::Ui) {
        let (rect, response) =
            ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());
        self.view_rect = rect;
        let Some(info) = &self.info else {
            ui.painter()
                .rect_filled(rect, 0.0, egui::Color32::from_gray(40));
            return;
        };
        let (w, h) = (rect.width().max(1.0), rect.height().max(1.0));
        let ray_at = |cam: &Camera, p: egui::Pos2| -> (Vec3, Vec3) {
            (
                cam.position,
                cam.ray_dir(p.x - rect.min.x, p.y - rect.min.y, w, h),
            )
        };
        // Input: pick and drag objects, orbit, pan, zoom.
        if response.drag_started_by(egui::PointerButton::Primary)
            && let Some(p) = response.interact_pointer_pos()
        {
            let (o, d) = ray_at(&self.camera, p);
            let hit = pick::pick(&info.objects, &self.translations, o, d);
            if let Some((i, t)) = hit {
                let at = o + d * t;
                self.selected = Some(i);
                self.drag = Some(Drag {
                    object: i,
                    plane_y: at.y,
                    offset: self.translations[i] - at,
                });
            }
        }
        if response.dragged_by(egui::PointerButton::Primary) {
            match &self.drag {
                Some(dr) => {
                    if let Some(p) = response.interact_pointer_pos() {
                        let (o, d) = ray_at(&self.camera, p);
                        if d.y.abs() > 1e-4 {
                            let t = (dr.plane_y - o.y) / d.y;
                            if t > 0.0 {
                                let q = o + d * t;
                                let mut tr = q + dr.offset;
                                tr.y = self.translations[dr.object].y;
                                let i = dr.object;
                                if tr.is_finite() && (tr - self.translations[i]).length() > 1e-6 {
                                    self.translations[i] = tr;
                                    self.worker.send(Command::Move(i, tr));
                                }
                            }
                        }
                    }
                }
                None => {
                    let dl = response.drag_delta();
                    let cam = self.camera.orbit(dl.x * 0.008, dl.y * 0.008);
                    set_eye(&mut self.camera, &self.worker, cam);
                }
            }
        }
        if response.drag_stopped() {
            self.drag = None;
        }
        if response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
        {
            let dl = response.drag_delta();
            let c = self.camera;
            let fwd = (c.target - c.position).normalize();
            let right = fwd.cross(c.up).normalize();
            let up = right.cross(fwd);
            let k = (c.target - c.position).length() * 2.0 * (c.fov_y * 0.5).tan() / h;
            let shift = (-right * dl.x + up * dl.y) * k;
            set_eye(
                &mut self.camera,
                &self.worker,
                Camera {
                    position: c.position + shift,
                    target: c.target + shift,
                    ..c
                },
            );
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                let c = self.camera;
                let off = (c.position - c.target) * (-scroll * 0.002).exp();
                if off.length() > 1e-3 {
                    set_eye(
                        &mut self.camera,
                        &self.worker,
                        Camera {
                            position: c.target + off,
                            ..c
                        },
                    );
                }
            }
        }
        if response.clicked()
            && let Some(p) = response.interact_pointer_pos()
        {
            let (o, d) = ray_at(&self.camera, p);
            self.selected = pick::pick(&info.objects, &self.translations, o, d)
                .map(|(i, _)| i)
                .or(self.selected);
        }
        let ppp = ui.ctx().pixels_per_point();
        let size = [(w * ppp).round() as u32, (h * ppp).round() as u32];
        let t = Instant::now();
        if self.has_gpu && !self.colors.is_empty() {
            let frame = ViewFrame {
                camera: self.camera,
                scene_radius: info.bounds.1 * 4.0,
                objects: info
                    .objects
                    .iter()
                    .enumerate()
                    .map(|(i, o)| DrawObject {
                        mesh: o.mesh.clone(),
                        colors: self.colors.get(i).cloned().unwrap_or_default(),
                        translation: self.translations[i],
                    })
                    .collect(),
                colors_version: self.shaded.as_ref().map_or(0, |s| s.version),
                geometry_version: self.geometry_version,
                env: self.map.clone(),
                env_params: (
                    self.rotation_deg.to_radians(),
                    self.intensity,
                    self.background,
                ),
                exposure: self.exposure,
                tonemap: match self.tonemap {
                    Tonemap::Aces => 0,
                    Tonemap::Reinhard => 1,
                    Tonemap::Clamp => 2,
                },
                size,
            };
            ui.painter()
                .add(eframe::egui_wgpu::Callback::new_paint_callback(rect, frame));
        } else if !self.has_gpu {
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
        self.draw_ms = 1e3 * t.elapsed().as_secs_f64();
        if let Some(i) = self.selected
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

    /// Drives the interface itself for `--measure`: the exponent of the first object
    /// changed every frame (as a dragged slider does), then 5 drags of an object, each
    /// 12 frames of small moves and a release, timing release → result.
    fn measure_step(&mut self, ctx: &egui::Context) {
        let Some((path, ms)) = &mut self.measure else {
            return;
        };
        ctx.request_repaint();
        if self.shaded.is_none() || self.info.is_none() {
            return;
        }
        let now = Instant::now();
        let info = self.info.as_ref().expect("checked");
        let obj = info.objects.iter().position(|o| !o.is_ground).unwrap_or(0);
        match ms.phase {
            0 => {
                // Slider: 200 frames.
                if ms.frame == 0 {
                    ms.t0 = Some(now);
                    ms.results0 = self.results;
                    ms.m.vertices = info.vertices;
                    let ppp = ctx.pixels_per_point();
                    ms.m.view_pixels = [
                        (self.view_rect.width() * ppp) as u32,
                        (self.view_rect.height() * ppp) as u32,
                    ];
                }
                let alpha = 10.0 + (ms.frame % 150) as f32;
                let mut b = self.brdfs[obj].clone();
                if b.set("exponent", viscut_core::brdf::ParamValue::Scalar(alpha))
                    .is_err()
                {
                    b = Brdf::BlinnPhong(viscut_core::brdf::BlinnPhong {
                        diffuse: b.diffuse(),
                        exponent: alpha,
                        ..Default::default()
                    });
                }
                self.brdfs[obj] = b.clone();
                self.worker.send(Command::Brdf(obj, b));
                if let Some(&dt) = self.frame_times.back()
                    && ms.frame > 0
                {
                    ms.frames.push(dt);
                }
                ms.frame += 1;
                if ms.frame == 201 {
                    let el = ms.t0.map_or(0.0, |t| (now - t).as_secs_f64());
                    ms.m.slider_frames = 200;
                    ms.m.slider_fps = 200.0 / el;
                    let mut f = ms.frames.clone();
                    f.sort_by(f64::total_cmp);
                    ms.m.slider_median_frame_ms = 1e3 * f.get(f.len() / 2).copied().unwrap_or(0.0);
                    ms.m.slider_results = self.results - ms.results0;
                    ms.phase = 1;
                    ms.frame = 0;
                }
            }
            1 => {
                // Drags: 12 frames of moves, then a release; wait for the result.
                if let Some((t, at)) = ms.release {
                    if self
                        .shaded
                        .as_ref()
                        .is_some_and(|s| s.translations[obj] == at)
                    {
                        ms.m.release_to_shadows.push((now - t).as_secs_f64());
                        ms.release = None;
                        ms.drags += 1;
                        ms.frame = 0;
                    }
                    return;
                }
                if ms.drags == 5 {
                    let mut r = ms.m.release_to_shadows.clone();
                    r.sort_by(f64::total_cmp);
                    ms.m.release_to_shadows_median = r[r.len() / 2];
                    let json = serde_json::to_string_pretty(&ms.m).expect("serialises");
                    let r = viscut_core::format::write_atomic(path, json.as_bytes())
                        .map_err(|e| format!("{}: {e}", path.display()));
                    *self.outcome.lock().expect("not poisoned") = Some(r.map(|_| path.clone()));
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                    ms.phase = 2;
                    return;
                }
                let dir = if ms.drags % 2 == 0 { 1.0 } else { -1.0 };
                let t = self.translations[obj] + Vec3::new(0.01 * dir, 0.0, 0.005);
                self.translations[obj] = t;
                self.worker.send(Command::Move(obj, t));
                ms.frame += 1;
                if ms.frame == 12 {
                    ms.release = Some((now, t));
                }
            }
            _ => {}
        }
    }

    fn request_screenshot(&mut self, ctx: &egui::Context) {
        self.screenshot_pending = true;
        let inbox = self.shot_inbox.clone();
        let c = ctx.clone();
        ctx.send_viewport_cmd(egui::ViewportCommand::Screenshot(
            egui::ScreenshotCallback::new(move |img| {
                inbox.lock().expect("not poisoned").push(img);
                c.request_repaint();
            }),
        ));
    }

    fn screenshots(&mut self, ctx: &egui::Context) {
        let shots: Vec<Arc<egui::ColorImage>> =
            std::mem::take(&mut *self.shot_inbox.lock().expect("not poisoned"));
        for img in shots {
            let path = match &self.screenshot_mode {
                Some(p) => p.clone(),
                None => PathBuf::from(self.screenshot_path.trim()),
            };
            let r = save_color_image(&path, &img);
            match (&r, self.screenshot_mode.is_some()) {
                (Ok(()), true) => {
                    *self.outcome.lock().expect("not poisoned") = Some(Ok(path.clone()));
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
                (Err(e), true) => {
                    *self.outcome.lock().expect("not poisoned") = Some(Err(e.clone()));
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
                (Ok(()), false) => self.say(format!("screenshot saved to {}", path.display())),
                (Err(e), false) => self.say(format!("cannot save the screenshot: {e}")),
            }
            self.screenshot_pending = false;
        }
    }
}

/// Moves the camera and tells the engine (view-dependent shading).
fn set_eye(camera: &mut Camera, worker: &Worker, cam: Camera) {
    *camera = cam;
    worker.send(Command::Eye(cam.position));
}

/// Saves an egui image as PNG, atomically.
pub fn save_color_image(path: &std::path::Path, img: &egui::ColorImage) -> Result<(), String> {
    let rgb: Vec<u8> = img
        .pixels
        .iter()
        .flat_map(|p| [p.r(), p.g(), p.b()])
        .collect();
    viscut_render::image_io::write_rgb8_png(path, img.size[0] as u32, img.size[1] as u32, &rgb)
        .map_err(|e| e.to_string())
}

/// Egui widgets for a BRDF's parameters, through its visitor.
struct UiParams<'a> {
    ui: &'a mut egui::Ui,
    changed: bool,
}

impl ParamVisitor for UiParams<'_> {
    fn scalar(&mut self, p: ScalarParam<'_>) {
        let r = self.ui.add(
            egui::Slider::new(p.value, p.min..=p.max)
                .logarithmic(p.logarithmic)
                .text(p.name),
        );
        self.changed |= r.changed();
    }

    fn color(&mut self, name: &'static str, value: &mut [f32; 3]) {
        self.ui.horizontal(|ui| {
            self.changed |= ui.color_edit_button_rgb(value).changed();
            ui.label(name);
        });
    }
}

impl eframe::App for ViewerApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        let now = Instant::now();
        if let Some(l) = self.last_frame.replace(now) {
            self.frame_times.push_back((now - l).as_secs_f64());
            while self.frame_times.len() > 30 {
                self.frame_times.pop_front();
            }
        }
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
        if self.screenshot_mode.is_some() {
            if self.shaded.is_some() {
                self.frames_since_result += 1;
                if self.frames_since_result == 3 && !self.screenshot_pending {
                    self.request_screenshot(&ctx);
                }
            }
            if self
                .outcome
                .lock()
                .expect("not poisoned")
                .as_ref()
                .is_some_and(|o| o.is_err())
            {
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
            ctx.request_repaint();
        }
    }
}

/// Opens the viewer window; returns the screenshot's path in screenshot mode.
pub fn run(opts: ViewOptions) -> Result<Option<PathBuf>, String> {
    let outcome: Outcome = Arc::new(Mutex::new(None));
    let shot = opts.screenshot.is_some();
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size(opts.size)
            .with_title("viscut"),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    let measuring = opts.measure.is_some();
    let o = outcome.clone();
    eframe::run_native(
        "viscut",
        native,
        Box::new(move |cc| Ok(Box::new(ViewerApp::new(cc, opts, o)))),
    )
    .map_err(|e| format!("cannot open the window: {e}"))?;
    let result = outcome.lock().expect("not poisoned").take();
    match (shot || measuring, result) {
        (true, Some(Ok(p))) => Ok(Some(p)),
        (true, Some(Err(e))) => Err(e),
        (true, None) => {
            Err("the window closed before the screenshot or measurement was done".into())
        }
        (false, _) => Ok(None),
    }
}
