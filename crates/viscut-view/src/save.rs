//! The edited scene: the loaded scene with the user's positions, materials, lighting,
//! exposure and camera written back, and its saving as TOML.

use std::path::PathBuf;

use viscut_scene::scene::Scene;

use crate::ViewerApp;

impl ViewerApp {
    /// The scene as edited (positions, materials, lighting, exposure).
    pub fn edited_scene(&self) -> Scene {
        let mut s = self.scene.clone();
        for (i, o) in s.file.objects.iter_mut().enumerate() {
            if let Some(t) = self.edits.translations.get(i) {
                o.translation = t.to_array();
            }
            if self.edits.eulers.get(i).is_some() {
                o.rotation =
                    viscut_scene::rotation::RotationSpec::from_quat(self.edits.rotation(i));
            }
            if let Some(b) = self.edits.brdfs.get(i) {
                o.material = b.clone();
            }
        }
        let env = &mut s.file.environment;
        env.rotation = self.lighting.rotation_deg;
        env.intensity = self.lighting.intensity;
        env.background = self.lighting.background;
        if !self.lighting.map_path.trim().is_empty() {
            env.map = Some(PathBuf::from(self.lighting.map_path.trim()));
        }
        s.file.image.exposure = self.image.exposure;
        s.file.image.tonemap = self.image.tonemap;
        s.file.camera.position = Some(self.orbit.camera.position.to_array());
        s.file.camera.target = Some(self.orbit.camera.target.to_array());
        s
    }

    /// Sets the path the edited scene is saved to (as typing it beside "Save scene"
    /// does).
    pub fn set_save_path(&mut self, p: &str) {
        self.save_scene_path = p.to_string();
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
        viscut_core::atomic::write_atomic(path, text.as_bytes())
            .map_err(|e| format!("{}: {e}", path.display()))
    }
}
