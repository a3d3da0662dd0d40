//! What a bench run is asked to do: scenes, runs, size, output, back end.

use std::path::PathBuf;

use viscut_render::engine::MergeMethod;
use viscut_scene::build::BuildOptions;
use viscut_scene::folders::Folders;
use viscut_trace::Backend;

/// Options of a bench run.
#[derive(Clone, Debug)]
pub struct BenchOptions {
    /// Scenes to run.
    pub scenes: Vec<crate::BenchScene>,
    /// Runs per method (at least 5 for the report).
    pub runs: usize,
    /// Small version: N = 2^10, fields of 4 spheres × 6 × 4 × 4 and 24 rings × 32 sectors,
    /// small images.
    pub quick: bool,
    /// Output folder (data cache, figures, plots, JSON).
    pub out: PathBuf,
    /// Folder of the scene files.
    pub scenes_dir: PathBuf,
    /// Folders the scenes' paths may lead into besides their own.
    pub folders: Folders,
    /// Ray tracing back end.
    pub backend: Backend,
    /// Render Figs. 8 and 9 and their references.
    pub figures: bool,
    /// Sweep SVC thresholds on the bunny for the error-against-size plot.
    pub sweep: bool,
    /// Progress on standard error.
    pub progress: bool,
    /// Further scene files whose error near contact is reported (`contact_scenes`).
    pub contact_scenes: Vec<PathBuf>,
}

impl BenchOptions {
    /// How the bench builds every engine from a scene: our counter merge, precomputing
    /// what the cache lacks (never forced).
    pub(crate) fn build_options(&self) -> BuildOptions {
        BuildOptions {
            backend: self.backend,
            progress: self.progress,
            method: MergeMethod::Counter,
            force: false,
            ..BuildOptions::default()
        }
    }
}
