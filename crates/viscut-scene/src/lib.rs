//! # viscut-scene
//!
//! Scene files and what makes them run: parse a scene ([`scene`], its tables in
//! [`spec`] and [`object`], its precomputation overrides in [`overrides`], the
//! folders its paths may lead into in [`folders`]), find or precompute its data files
//! ([`data_files`]), build an engine ([`build`]) and trace the brute-force reference
//! ([`reference`](mod@reference)).
//!
//! This crate is where the precomputation part of `../shared/design/METHOD.md` (SVCs,
//! VCFs, cut selection: `viscut-precompute`, rays: `viscut-trace`) meets the run-time
//! part (`viscut-render`), so that the run-time engine builds without a ray tracer.

#![warn(missing_docs)]

pub mod bake;
pub mod build;
pub mod data_files;
pub mod folders;
pub mod gltf_import;
pub mod object;
pub mod overrides;
pub mod reference;
pub mod rotation;
pub mod scene;
pub mod spec;

use viscut_render::RenderError;

/// Errors of making a scene run: reading it, making its data, building its engine,
/// tracing its reference. The run-time engine's own errors stay [`RenderError`]s.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BuildError {
    /// A scene file is wrong.
    #[error(transparent)]
    Scene(#[from] scene::SceneError),
    /// The run-time engine (or a mesh, map, image or the core) refused something.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// Precomputation failed.
    #[error(transparent)]
    Precompute(#[from] viscut_precompute::PrecomputeError),
    /// The ray tracer failed.
    #[error(transparent)]
    Trace(#[from] viscut_trace::TraceError),
}

/// Errors that reach a [`BuildError`] through the [`RenderError`] that holds them.
macro_rules! through_render_error {
    ($($error:ty),* $(,)?) => {
        $(impl From<$error> for BuildError {
            fn from(e: $error) -> Self {
                BuildError::Render(RenderError::from(e))
            }
        })*
    };
}

through_render_error!(
    viscut_mesh::MeshError,
    viscut_render::envmap::EnvError,
    viscut_core::CoreError,
    viscut_render::image_io::ImageError,
    viscut_render::compare::CompareError,
);
