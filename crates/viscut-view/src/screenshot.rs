//! Screenshots: the "Save screenshot" button and screenshot mode (`--screenshot`:
//! once a result has been on screen for three frames, capture the window, save it as
//! PNG and close). egui delivers the captured image to a callback; it waits in an inbox
//! until the next frame saves it.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use eframe::egui;

use crate::ViewerApp;
use crate::message::Message;

/// Screenshot state.
pub struct Screenshots {
    /// Screenshot mode: where the one screenshot goes.
    pub mode: Option<PathBuf>,
    /// Whether a capture was asked for and has not arrived.
    pub pending: bool,
    /// Frames drawn since the last result (screenshot mode captures at the third).
    pub frames_since_result: u32,
    /// Captured images waiting to be saved.
    pub inbox: Arc<Mutex<Vec<Arc<egui::ColorImage>>>>,
    /// The text of the screenshot path field.
    pub path: String,
}

impl Screenshots {
    /// No capture yet; screenshot mode if `mode` is given.
    pub fn new(mode: Option<PathBuf>) -> Self {
        Self {
            mode,
            pending: false,
            frames_since_result: 0,
            inbox: Arc::new(Mutex::new(Vec::new())),
            path: "screenshot.png".into(),
        }
    }
}

impl ViewerApp {
    /// Asks egui for a capture of the window.
    pub(crate) fn request_screenshot(&mut self, ctx: &egui::Context) {
        self.shots.pending = true;
        let inbox = self.shots.inbox.clone();
        let c = ctx.clone();
        ctx.send_viewport_cmd(egui::ViewportCommand::Screenshot(
            egui::ScreenshotCallback::new(move |img| {
                inbox.lock().expect("not poisoned").push(img);
                c.request_repaint();
            }),
        ));
    }

    /// Saves the captures that arrived; in screenshot mode, records the outcome and
    /// closes the window.
    pub(crate) fn screenshots(&mut self, ctx: &egui::Context) {
        let shots: Vec<Arc<egui::ColorImage>> =
            std::mem::take(&mut *self.shots.inbox.lock().expect("not poisoned"));
        for img in shots {
            let path = match &self.shots.mode {
                Some(p) => p.clone(),
                None => PathBuf::from(self.shots.path.trim()),
            };
            let r = save_color_image(&path, &img);
            match (&r, self.shots.mode.is_some()) {
                (Ok(()), true) => {
                    *self.outcome.lock().expect("not poisoned") = Some(Ok(path.clone()));
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
                (Err(e), true) => {
                    *self.outcome.lock().expect("not poisoned") = Some(Err(e.clone()));
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
                (Ok(()), false) => self.messages.say(Message::info(format!(
                    "screenshot saved to {}",
                    path.display()
                ))),
                (Err(e), false) => self
                    .messages
                    .say(Message::error(format!("cannot save the screenshot: {e}"))),
            }
            self.shots.pending = false;
        }
    }

    /// Screenshot mode, at the end of a frame: capture once a result has been on
    /// screen three frames; close on a failure.
    pub(crate) fn screenshot_mode_step(&mut self, ctx: &egui::Context) {
        if self.shots.mode.is_none() {
            return;
        }
        if self.engine.shaded.is_some() {
            self.shots.frames_since_result += 1;
            if self.shots.frames_since_result == 3 && !self.shots.pending {
                self.request_screenshot(ctx);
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
