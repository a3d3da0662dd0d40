//! The bench's error type: what can go wrong building, rendering, plotting or writing.

use std::path::PathBuf;

use viscut_render::RenderError;

/// Errors of the bench.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BenchError {
    /// Rendering failed.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// Reading a scene, making its data, building its engine or tracing its reference
    /// failed.
    #[error(transparent)]
    Build(#[from] viscut_scene::BuildError),
    /// The core refused something.
    #[error(transparent)]
    Core(#[from] viscut_core::CoreError),
    /// A plot could not be drawn.
    #[error("plot {0}: {1}")]
    Plot(PathBuf, String),
    /// I/O.
    #[error("{0}: {1}")]
    Io(PathBuf, std::io::Error),
}
