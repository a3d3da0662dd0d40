//! The lighting and image settings the user edits: the environment map (file,
//! rotation, intensity, background shown) and the exposure and tone map, with their
//! panels. Lighting edits go to the engine (they re-shade from the cached merged cuts:
//! `../shared/design/METHOD.md`, "Rendering", steps 1 and 3); exposure and tone map are
//! applied by the 3-D view's shader alone.

use std::path::PathBuf;
use std::sync::Arc;

use eframe::egui;
use viscut_core::light::EnvMap;
use viscut_render::image_io::Tonemap;

use crate::gpu::VersionedMap;
use crate::worker::{Command, Worker};

/// The environment as edited.
pub struct Lighting {
    /// Rotation about the vertical, degrees.
    pub rotation_deg: f32,
    /// Intensity scale.
    pub intensity: f32,
    /// Whether the map is shown behind the objects.
    pub background: bool,
    /// The map in use and its version (for the GPU upload), once known.
    pub map: Option<VersionedMap>,
    /// The text of the map field.
    pub map_path: String,
}

impl Lighting {
    /// Records a new map in use, with the next version.
    pub fn new_map(&mut self, m: Arc<EnvMap>) {
        let v = self.map.as_ref().map_or(1, |x| x.version) + 1;
        self.map = Some(VersionedMap { map: m, version: v });
    }

    /// The "Environment" panel: map file, rotation, intensity, background.
    pub fn panel(&mut self, ui: &mut egui::Ui, worker: &Worker) {
        ui.heading("Environment");
        ui.horizontal(|ui| {
            ui.add(
                egui::TextEdit::singleline(&mut self.map_path)
                    .desired_width(150.0)
                    .hint_text("map.hdr or .exr"),
            );
            if ui.button("Load").clicked() {
                let p = PathBuf::from(self.map_path.trim());
                worker.send(Command::Map(p));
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
            worker.send(Command::Rotation(self.rotation_deg.to_radians()));
        }
        if ui
            .add(
                egui::Slider::new(&mut self.intensity, 0.0..=8.0)
                    .logarithmic(true)
                    .text("intensity"),
            )
            .changed()
        {
            worker.send(Command::Intensity(self.intensity));
        }
        if ui
            .checkbox(&mut self.background, "show background")
            .changed()
        {
            worker.send(Command::Background(self.background));
        }
    }
}

/// How the view turns radiance into pixels.
pub struct ImageLook {
    /// Exposure, EV.
    pub exposure: f32,
    /// Tone map.
    pub tonemap: Tonemap,
}

impl ImageLook {
    /// The "Image" panel: exposure and tone map.
    pub fn panel(&mut self, ui: &mut egui::Ui) {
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
    }
}
