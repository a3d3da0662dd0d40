//! Quitting with unsaved changes: when the window is asked to close while the edited
//! scene differs from the one last loaded or saved, the close is held back and a prompt
//! offers to save (to the path in the menu bar), to quit without saving, or to go on.
//! Screenshot and measurement modes close by themselves and are never held.

use std::path::PathBuf;

use eframe::egui;
use viscut_scene::spec::SceneFile;

use crate::ViewerApp;
use crate::message::Message;

/// What quitting knows: the scene as last loaded or saved, and the prompt's state.
#[derive(Default)]
pub(crate) struct Quit {
    /// The edited scene when it was last loaded or saved (`None` before it is built).
    pub baseline: Option<SceneFile>,
    /// The prompt is open.
    pub prompt: bool,
    /// The user chose to quit: the next close goes through.
    pub confirmed: bool,
}

impl ViewerApp {
    /// Whether the scene has edits that no save holds.
    pub fn has_unsaved_changes(&self) -> bool {
        self.quit
            .baseline
            .as_ref()
            .is_some_and(|b| *b != self.edited_scene().file)
    }

    /// Whether the unsaved-changes prompt is open.
    pub fn quit_prompt_open(&self) -> bool {
        self.quit.prompt
    }

    /// Records the edited scene as saved (after loading, and after each save).
    pub(crate) fn mark_saved(&mut self) {
        self.quit.baseline = Some(self.edited_scene().file);
    }

    /// Holds back a close with unsaved changes and shows the prompt.
    pub(crate) fn quit_step(&mut self, ctx: &egui::Context) {
        if self.shots.mode.is_some() || self.measure.is_some() {
            return;
        }
        let asked = ctx.input(|i| i.viewport().close_requested());
        if asked && !self.quit.confirmed && self.has_unsaved_changes() {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.quit.prompt = true;
        }
        if !self.quit.prompt {
            return;
        }
        egui::Window::new("Unsaved changes")
            .collapsible(false)
            .resizable(false)
            .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO)
            .show(ctx, |ui| {
                ui.label(format!(
                    "The scene has changes that are not saved. Save them to {}?",
                    self.save_scene_path.trim()
                ));
                ui.horizontal(|ui| {
                    if ui.button("Save and quit").clicked() {
                        let p = PathBuf::from(self.save_scene_path.trim());
                        match self.save_scene(&p) {
                            Ok(()) => {
                                self.mark_saved();
                                self.close_now(ctx);
                            }
                            Err(e) => self
                                .messages
                                .say(Message::error(format!("cannot save the scene: {e}"))),
                        }
                    }
                    if ui.button("Quit without saving").clicked() {
                        self.close_now(ctx);
                    }
                    if ui.button("Cancel").clicked() {
                        self.quit.prompt = false;
                    }
                });
            });
    }

    fn close_now(&mut self, ctx: &egui::Context) {
        self.quit.confirmed = true;
        self.quit.prompt = false;
        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
    }
}
