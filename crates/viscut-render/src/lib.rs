//! # viscut-render
//!
//! The program users run, as a library: scene files ([`scene`]), environment maps
//! ([`envmap`]), the run-time engine of fields, merged cuts and shading ([`engine`]),
//! building an engine from a scene with precomputation on demand ([`build`]), a
//! software rasteriser ([`raster`]), image output ([`image_io`]), the brute-force
//! reference ([`reference`]) and error figures ([`compare`]).

#![warn(missing_docs)]

pub mod build;
pub mod camera;
pub mod compare;
pub mod contact;
pub mod engine;
pub mod envmap;
pub mod image_io;
pub mod options;
pub mod raster;
pub mod reference;
pub mod scene;

use std::path::PathBuf;

/// Errors of rendering.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// A scene file is wrong.
    #[error(transparent)]
    Scene(#[from] scene::SceneError),
    /// A mesh file is wrong.
    #[error(transparent)]
    Mesh(#[from] viscut_mesh::MeshError),
    /// An environment map is wrong.
    #[error(transparent)]
    Env(#[from] envmap::EnvError),
    /// The core refused something.
    #[error(transparent)]
    Core(#[from] viscut_core::CoreError),
    /// Precomputation failed.
    #[error(transparent)]
    Precompute(#[from] viscut_precompute::PrecomputeError),
    /// The ray tracer failed.
    #[error(transparent)]
    Trace(#[from] viscut_trace::TraceError),
    /// An image could not be written or read.
    #[error(transparent)]
    Image(#[from] image_io::ImageError),
    /// A colour file could not be written or read.
    #[error(transparent)]
    Compare(#[from] compare::CompareError),
    /// I/O on a path.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// The error.
        #[source]
        source: std::io::Error,
    },
    /// Anything else, said in words.
    #[error("{0}")]
    Other(String),
}
