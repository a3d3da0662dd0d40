//! The side panel: the object list (click to select), the selected object's position
//! and material (the model and its parameters, through the BRDFs' parameter visitor),
//! the environment and image settings, and "Reset camera".

use eframe::egui;
use viscut_core::brdf::{Brdf, ParamVisitor, ScalarParam};

use crate::ViewerApp;
use crate::worker::Command;

impl ViewerApp {
    /// The side panel's contents (a spinner until the engine is built).
    pub(crate) fn side_panel(&mut self, ui: &mut egui::Ui) {
        let Some(info) = &self.engine.info else {
            ui.spinner();
            ui.label("building the scene (precomputing what is missing)…");
            return;
        };
        let names: Vec<(String, bool)> = info
            .objects
            .iter()
            .map(|o| (o.name.clone(), o.is_ground))
            .collect();
        self.object_list(ui, &names);
        if let Some(i) = self.selection.selected {
            ui.separator();
            self.position_editor(ui, i, &names[i].0);
            self.rotation_editor(ui, i, names[i].1);
            ui.separator();
            self.material_editor(ui, i);
        }
        ui.separator();
        self.lighting.panel(ui, &self.worker);
        ui.separator();
        self.image.panel(ui);
        if ui.button("Reset camera").clicked() {
            let home = self.orbit.home;
            self.orbit.set_eye(&self.worker, home);
        }
    }

    /// "Objects": one selectable line per object, grounds marked.
    fn object_list(&mut self, ui: &mut egui::Ui, names: &[(String, bool)]) {
        ui.heading("Objects");
        for (i, (name, ground)) in names.iter().enumerate() {
            let label = if *ground {
                format!("{name} (ground)")
            } else {
                name.clone()
            };
            if ui
                .selectable_label(self.selection.selected == Some(i), label)
                .clicked()
            {
                self.selection.selected = Some(i);
            }
        }
    }

    /// The position of object `i` as three typed numbers.
    fn position_editor(&mut self, ui: &mut egui::Ui, i: usize, name: &str) {
        ui.label(format!("Position of {name}"));
        let mut t = self.edits.translations[i];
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
            self.edits.translations[i] = t;
            self.worker.send(Command::Move(i, t));
        }
    }

    /// The rotation of object `i` as three typed angles (degrees about the world's X,
    /// then Y, then Z); a ground turns about Y only.
    fn rotation_editor(&mut self, ui: &mut egui::Ui, i: usize, ground: bool) {
        ui.label("Rotation (° about X, then Y, then Z)");
        let mut e = self.edits.eulers[i];
        let mut changed = false;
        ui.horizontal(|ui| {
            for (k, (axis, v)) in ["x", "y", "z"].iter().zip(e.iter_mut()).enumerate() {
                ui.label(*axis);
                let enabled = !ground || k == 1;
                changed |= ui
                    .add_enabled(enabled, egui::DragValue::new(v).speed(0.5).max_decimals(2))
                    .changed();
            }
        });
        if changed && e.iter().all(|a| a.is_finite()) {
            self.edits.eulers[i] = e;
            self.worker
                .send(Command::Turn(i, crate::angles::rotation_of(e)));
        }
    }

    /// "Material": the model of object `i` and its parameters.
    fn material_editor(&mut self, ui: &mut egui::Ui, i: usize) {
        ui.heading("Material");
        let mut brdf = self.edits.brdfs[i].clone();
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
            self.edits.brdfs[i] = brdf.clone();
            self.worker.send(Command::Brdf(i, brdf));
        }
    }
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
