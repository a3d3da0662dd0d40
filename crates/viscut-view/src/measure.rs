//! Measurement mode (`--measure`): the viewer drives its own interface and times it.
//!
//! 1. Slider: the exponent of the first draggable object changes every frame for 200
//!    frames (as a dragged slider does); frames per second, the median frame time and
//!    the re-shades delivered meanwhile are recorded.
//! 2. Drags: 5 drags of that object, each 12 frames of small preview moves
//!    ([`Command::Drag`]) and a release ([`Command::Release`]). The frames per second
//!    while dragging, the share of those frames whose shown result was computed with
//!    the object where it is drawn (its shadows with it), the time from the release to
//!    the exact result at the final position, and the last preview's relative RMS
//!    difference to that exact result are recorded.
//!
//! The record is written as JSON and the window closes.

use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::time::Instant;

use eframe::egui;
use glam::Vec3;
use viscut_core::brdf::Brdf;

use crate::worker::{Command, SceneInfo, Shaded, Worker};
use crate::{Outcome, ViewerApp};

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
    /// Frames drawn while dragging (5 drags of 12 frames).
    pub drag_frames: u32,
    /// Their frames per second.
    pub drag_fps: f64,
    /// Of those frames, the share whose shown result had the dragged object where it
    /// was drawn.
    pub drag_frames_with_shadows: f64,
    /// Results delivered from the first drag frame to the last release's result.
    pub drag_results: u64,
    /// Relative RMS difference of the last preview shown before each release to the
    /// exact result after it (median over the drags).
    pub preview_vs_exact_median: f64,
    /// Vertices of the scene.
    pub vertices: usize,
    /// Size of the 3-D view in pixels.
    pub view_pixels: [u32; 2],
}

/// Which part of the measurement runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
enum Phase {
    /// The exponent changes every frame.
    #[default]
    Slider,
    /// Drags and releases.
    Drags,
    /// Written; nothing more to do.
    Done,
}

/// A released drag, waiting for its result.
#[derive(Clone, Copy)]
struct Release {
    /// When the object was released.
    at: Instant,
    /// Where.
    translation: Vec3,
}

/// A measurement in progress.
pub struct Measuring {
    /// Where the record goes.
    path: PathBuf,
    phase: Phase,
    frame: u32,
    t0: Option<Instant>,
    frames: Vec<f64>,
    results0: u64,
    release: Option<Release>,
    drags: u32,
    drag: DragRecord,
    m: Measurement,
}

/// What the drags record as they go.
#[derive(Default)]
struct DragRecord {
    /// Seconds spent in drag frames.
    seconds: f64,
    /// Drag frames, and those whose result had the object where it was drawn.
    frames: u32,
    matched: u32,
    /// When the last drag frame started.
    last: Option<Instant>,
    /// Results delivered when the drags began, and at the last frame seen.
    results: (Option<u64>, u64),
    /// The last preview seen before the release's exact result.
    preview: Option<std::sync::Arc<Shaded>>,
    /// Preview-to-exact differences, one per drag.
    differences: Vec<f64>,
}

/// What one measurement step reads and drives of the viewer.
struct Driven<'a> {
    ctx: &'a egui::Context,
    now: Instant,
    info: &'a SceneInfo,
    obj: usize,
    worker: &'a Worker,
    results: u64,
    frame_times: &'a VecDeque<f64>,
    view_rect: egui::Rect,
}

impl Measuring {
    /// A measurement to be written to `path`.
    pub fn new(path: PathBuf) -> Self {
        Self {
            path,
            phase: Phase::default(),
            frame: 0,
            t0: None,
            frames: Vec::new(),
            results0: 0,
            release: None,
            drags: 0,
            drag: DragRecord::default(),
            m: Measurement::default(),
        }
    }

    /// One frame of the slider phase.
    fn slider_step(&mut self, d: &Driven<'_>, brdfs: &mut [Brdf]) {
        let (now, obj) = (d.now, d.obj);
        if self.frame == 0 {
            self.t0 = Some(now);
            self.results0 = d.results;
            self.m.vertices = d.info.vertices;
            let ppp = d.ctx.pixels_per_point();
            self.m.view_pixels = [
                (d.view_rect.width() * ppp) as u32,
                (d.view_rect.height() * ppp) as u32,
            ];
        }
        let alpha = 10.0 + (self.frame % 150) as f32;
        let mut b = brdfs[obj].clone();
        if b.set("exponent", viscut_core::brdf::ParamValue::Scalar(alpha))
            .is_err()
        {
            b = Brdf::BlinnPhong(viscut_core::brdf::BlinnPhong {
                diffuse: b.diffuse(),
                exponent: alpha,
                ..Default::default()
            });
        }
        brdfs[obj] = b.clone();
        d.worker.send(Command::Brdf(obj, b));
        if let Some(&dt) = d.frame_times.back()
            && self.frame > 0
        {
            self.frames.push(dt);
        }
        self.frame += 1;
        if self.frame == 201 {
            let el = self.t0.map_or(0.0, |t| (now - t).as_secs_f64());
            self.m.slider_frames = 200;
            self.m.slider_fps = 200.0 / el;
            let mut f = self.frames.clone();
            f.sort_by(f64::total_cmp);
            self.m.slider_median_frame_ms = 1e3 * f.get(f.len() / 2).copied().unwrap_or(0.0);
            self.m.slider_results = d.results - self.results0;
            self.phase = Phase::Drags;
            self.frame = 0;
        }
    }

    /// Whether a released drag is pending (its time recorded once its result has
    /// arrived); `false` when none is.
    fn waiting_for_release(
        &mut self,
        d: &Driven<'_>,
        shaded: Option<&std::sync::Arc<Shaded>>,
    ) -> bool {
        let Some(Release {
            at: t,
            translation: at,
        }) = self.release
        else {
            return false;
        };
        let Some(s) = shaded else {
            return true;
        };
        if s.translations[d.obj] != at {
            return true;
        }
        if !s.exact {
            self.drag.preview = Some(s.clone());
            return true;
        }
        self.m.release_to_shadows.push((d.now - t).as_secs_f64());
        if let Some(p) = self.drag.preview.take() {
            self.drag
                .differences
                .push(relative_rms(&p.colors, &s.colors));
        }
        self.release = None;
        self.drags += 1;
        self.frame = 0;
        true
    }

    /// After the 5th drag: the medians, the JSON written, the outcome recorded and the
    /// window closed.
    fn finish(&mut self, ctx: &egui::Context, outcome: &Outcome) {
        let path: &Path = &self.path;
        let mut r = self.m.release_to_shadows.clone();
        r.sort_by(f64::total_cmp);
        self.m.release_to_shadows_median = r[r.len() / 2];
        let dr = &mut self.drag;
        self.m.drag_frames = dr.frames;
        self.m.drag_fps = dr.frames as f64 / dr.seconds.max(1e-9);
        self.m.drag_frames_with_shadows = dr.matched as f64 / dr.frames.max(1) as f64;
        self.m.drag_results = dr.results.1 - dr.results.0.unwrap_or(dr.results.1);
        dr.differences.sort_by(f64::total_cmp);
        self.m.preview_vs_exact_median = dr
            .differences
            .get(dr.differences.len() / 2)
            .copied()
            .unwrap_or(f64::NAN);
        let json = serde_json::to_string_pretty(&self.m).expect("serialises");
        let r = viscut_core::atomic::write_atomic(path, json.as_bytes())
            .map_err(|e| format!("{}: {e}", path.display()));
        *outcome.lock().expect("not poisoned") = Some(r.map(|_| path.to_path_buf()));
        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        self.phase = Phase::Done;
    }

    /// One frame of a drag: a small preview move, the release after the 12th; the
    /// frame's time and whether its result had the object where it is drawn.
    fn drag_step(&mut self, d: &Driven<'_>, translations: &mut [Vec3], shaded: Option<&Shaded>) {
        let obj = d.obj;
        if self.frame > 0 {
            let dr = &mut self.drag;
            dr.seconds += dr.last.map_or(0.0, |l| (d.now - l).as_secs_f64());
            dr.frames += 1;
            if shaded.is_some_and(|s| s.translations[obj] == translations[obj]) {
                dr.matched += 1;
            }
        }
        self.drag.last = Some(d.now);
        let dir = if self.drags.is_multiple_of(2) {
            1.0
        } else {
            -1.0
        };
        if self.frame == 12 {
            d.worker.send(Command::Release);
            self.release = Some(Release {
                at: d.now,
                translation: translations[obj],
            });
            return;
        }
        let t = translations[obj] + Vec3::new(0.01 * dir, 0.0, 0.005);
        translations[obj] = t;
        d.worker.send(Command::Drag(obj, t));
        self.frame += 1;
    }
}

impl ViewerApp {
    /// Drives the interface itself for `--measure` (see the module's documentation).
    pub(crate) fn measure_step(&mut self, ctx: &egui::Context) {
        let Some(ms) = &mut self.measure else {
            return;
        };
        ctx.request_repaint();
        if self.engine.shaded.is_none() || self.engine.info.is_none() {
            return;
        }
        let info = self.engine.info.as_ref().expect("checked");
        let d = Driven {
            ctx,
            now: Instant::now(),
            info,
            obj: info.objects.iter().position(|o| !o.is_ground).unwrap_or(0),
            worker: &self.worker,
            results: self.results,
            frame_times: &self.stats.frame_times,
            view_rect: self.view_rect,
        };
        match ms.phase {
            Phase::Slider => ms.slider_step(&d, &mut self.edits.brdfs),
            Phase::Drags => {
                if ms.waiting_for_release(&d, self.engine.shaded.as_ref()) {
                    return;
                }
                if ms.drags == 5 {
                    ms.finish(ctx, &self.outcome);
                    return;
                }
                ms.drag.results.0.get_or_insert(self.results);
                ms.drag.results.1 = self.results;
                ms.drag_step(
                    &d,
                    &mut self.edits.translations,
                    self.engine.shaded.as_deref(),
                );
            }
            Phase::Done => {}
        }
    }
}

/// Relative RMS difference of colours `a` to `b` (all objects).
fn relative_rms(a: &[Vec<Vec3>], b: &[Vec<Vec3>]) -> f64 {
    let flat = |c: &[Vec<Vec3>]| c.iter().flatten().copied().collect::<Vec<_>>();
    viscut_render::compare::error_stats(&flat(a), &flat(b)).rel_rms
}
