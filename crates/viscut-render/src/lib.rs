//! # viscut-render
//!
//! The run-time part of the method (`../shared/design/METHOD.md`), without a ray
//! tracer: environment maps ([`envmap`]), the engine of fields, merged cuts and shading
//! ([`engine`]), the camera ([`camera`]), a software rasteriser ([`raster`]), image
//! output and tone mapping ([`image_io`]), error figures ([`compare`]) and contact
//! errors ([`contact`]). Scene files, data-file precomputation and the brute-force
//! reference live in `viscut-scene`.

#![warn(missing_docs)]

pub mod blocks;
pub mod camera;
pub mod compare;
pub mod contact;
pub mod engine;
pub mod envmap;
pub mod image_io;
pub mod raster;

use std::path::PathBuf;

/// Errors of rendering.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// A mesh file is wrong.
    #[error(transparent)]
    Mesh(#[from] viscut_mesh::MeshError),
    /// An environment map is wrong.
    #[error(transparent)]
    Env(#[from] envmap::EnvError),
    /// The core refused something.
    #[error(transparent)]
    Core(#[from] viscut_core::CoreError),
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
    /// An object cannot be turned so.
    #[error("object {object}: {problem}")]
    Rotation {
        /// The object's name.
        object: String,
        /// What is wrong.
        problem: RotationProblem,
    },
    /// An object index out of range.
    #[error("no object {index}: the scene has {count}")]
    NoObject {
        /// The index asked for.
        index: usize,
        /// How many objects there are.
        count: usize,
    },
    /// A ground's points were asked of an object that is not a ground.
    #[error("object {object} is not a ground")]
    NotAGround {
        /// The object's name.
        object: String,
    },
    /// Anything else, said in words.
    #[error("{0}")]
    Other(String),
}

/// Why a rotation is refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum RotationProblem {
    /// Not a finite unit quaternion.
    #[error("the rotation is not a finite unit quaternion")]
    NotUnit,
    /// A ground turned about another axis than +Y.
    #[error("a ground turns about +Y only (its analytic SVC is the upper hemisphere)")]
    GroundOffAxis,
}
