//! The menu bar: save a screenshot (PNG) or the edited scene (TOML), each to the path
//! typed beside its button.

use std::path::PathBuf;

use eframe::egui;

use crate::ViewerApp;
use crate::message::Message;

impl ViewerApp {
    /// The menu bar's contents.
    pub(crate) fn menu(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.label("viscut");
            ui.separator();
            ui.add(egui::TextEdit::singleline(&mut self.shots.path).desired_width(160.0));
            if ui.button("Save screenshot").clicked() {
                self.request_screenshot(ui.ctx());
            }
            ui.separator();
            ui.add(egui::TextEdit::singleline(&mut self.save_scene_path).desired_width(160.0));
            if ui.button("Save scene").clicked() {
                let p = PathBuf::from(self.save_scene_path.trim());
                let m = match self.save_scene(&p) {
                    Ok(()) => {
                        self.mark_saved();
                        Message::info(format!("scene saved to {}", p.display()))
                    }
                    Err(e) => Message::error(format!("cannot save the scene: {e}")),
                };
                self.messages.say(m);
            }
        });
    }
}
