//! The status line: whether the shown result is exact or a drag's preview, the last
//! merge, shade and draw times, vertex count, mean cut size
//! and frame rate, and the newest message (failures in red).

use std::collections::VecDeque;
use std::time::Instant;

use eframe::egui;

use crate::ViewerApp;
use crate::message::Severity;

/// How many frame times the frame rate is averaged over.
const FRAMES_KEPT: usize = 30;

/// Frame timing for the status line.
#[derive(Default)]
pub struct FrameStats {
    /// The last frame times, s.
    pub frame_times: VecDeque<f64>,
    /// When the last frame started.
    pub last_frame: Option<Instant>,
    /// Time to prepare the last 3-D view, ms.
    pub draw_ms: f64,
}

impl FrameStats {
    /// A frame starts at `now`.
    pub fn tick(&mut self, now: Instant) {
        if let Some(l) = self.last_frame.replace(now) {
            self.frame_times.push_back((now - l).as_secs_f64());
            while self.frame_times.len() > FRAMES_KEPT {
                self.frame_times.pop_front();
            }
        }
    }

    /// Frames per second over the kept frame times (0 with fewer than two).
    fn fps(&self) -> f64 {
        if self.frame_times.len() > 1 {
            self.frame_times.len() as f64 / self.frame_times.iter().sum::<f64>()
        } else {
            0.0
        }
    }
}

impl ViewerApp {
    /// The status line's contents.
    pub(crate) fn status(&self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            match (&self.engine.shaded, &self.engine.info) {
                (Some(s), Some(info)) => {
                    let fps = self.stats.fps();
                    let kind = if s.exact { "exact" } else { "preview" };
                    ui.label(format!(
                        "{kind} · merge {:.1} ms ({} vertices) · shade {:.1} ms · draw {:.2} ms · {} vertices · mean cut {:.0} nodes · {:.0} fps",
                        1e3 * s.times.merge,
                        s.times.merged,
                        1e3 * s.times.shade,
                        self.stats.draw_ms,
                        info.vertices,
                        s.mean_cut,
                        fps
                    ));
                }
                _ => {
                    ui.label("building…");
                }
            }
            if let Some(m) = self.messages.last() {
                ui.separator();
                let color = match m.severity {
                    Severity::Info | Severity::Warning => ui.visuals().text_color(),
                    Severity::Error => egui::Color32::from_rgb(230, 90, 70),
                };
                ui.colored_label(color, &m.text);
            }
        });
    }
}
