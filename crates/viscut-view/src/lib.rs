//! # viscut-view
//!
//! `viscut view`: the interactive viewer (eframe/egui on wgpu).
//!
//! - Orbit (left-drag on the background), pan (right- or middle-drag), zoom (wheel).
//! - Click an object to select it; drag it along the ground, Shift-drag to turn it
//!   about +Y, or type its position and its rotation (degrees about X, then Y, then Z).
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
//!
//! Modules by concept: `app` ([`ViewerApp`], the state and its frame), `panel` (the side
//! panel), `view3d` (the 3-D view and its pointer input), `angles` (typed rotations), `orbit` (the camera),
//! `lighting` (environment and image settings), `menu`, `status`, `save` (the edited
//! scene), `screenshot`, `measure` (`--measure`), [`message`], [`worker`] (the engine's
//! thread), [`gpu`] (drawing), [`pick`].

mod angles;
mod app;
pub mod gpu;
mod lighting;
mod measure;
mod menu;
pub mod message;
mod orbit;
mod panel;
pub mod pick;
mod quit;
mod save;
mod screenshot;
mod status;
mod view3d;
pub mod worker;

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use eframe::egui;
use viscut_scene::build::BuildOptions;
use viscut_scene::scene::Scene;

pub use crate::app::ViewerApp;
pub use crate::measure::Measurement;
pub use crate::screenshot::save_color_image;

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

/// How a screenshot run ended.
pub type Outcome = Arc<Mutex<Option<Result<PathBuf, String>>>>;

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
