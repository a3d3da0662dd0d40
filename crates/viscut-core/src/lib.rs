//! # viscut-core
//!
//! The machinery of *visibility cuts* for rendering dynamic scenes under all-frequency
//! environment lighting, as `METHOD.md` restates the paper (Wakayama University,
//! "Fast Rendering of Dynamic Scenes using Visibility Cuts"):
//!
//! | module | what | METHOD.md |
//! |---|---|---|
//! | [`sphere`] | N directions by point repulsion, uniformity figures | "Shading" |
//! | [`tree`] | the complete binary direction tree, level-order indices | "The direction tree" |
//! | [`cut`] | cuts, height and index coding, value quantisation, byte accounting | "Cuts", "The compact cut" |
//! | [`select`] | choosing a cut for a function under error and solid-angle thresholds | "Cuts" |
//! | [`merge`] | the counter merge with zero skip, and the overlap-search baseline | "The cut merge" |
//! | [`light`] | projecting an environment map onto the directions, the light tree | "Rendering" 1 |
//! | [`brdf`] | BRDF models with a parameter visitor | "Shading" |
//! | [`shade`] | vertex colour from a merged cut, equation (3) | "Rendering" 3 |
//! | [`lanes`] | f32 lane groups and vectorisable log2, exp2, pow for shading | "Shading" |
//! | [`field`] | VCF sample points, lookup and trilinear weights; ground fields for ground receivers | "Cuts", "Rendering" 2; issue 4 §5 |
//! | [`occluder`] | exact cuts of planar occluders (the ground) | issue 4 §5 |
//! | [`gnomonic`] | the tree's leaves and nodes projected onto a horizontal plane | issue 12 |
//! | [`rotate`] | cuts of a turned object's frame brought onto the fixed tree | issue 15 |
//! | [`svc`] | what an SVC is a cut of, its leaf function (the ground's analytic SVC) | "Shading" (2), "Cuts" |
//! | [`format`](mod@format) | the cut data file | "The compact cut" |
//! | [`atomic`] | atomic file writes (temporary file, sync, rename) | — |
//!
//! The crate depends on no GPU, window or ray-tracing library. Test data lookup and
//! synthetic cuts for tests and benchmarks are in `viscut-testkit`.

#![warn(missing_docs)]

pub mod atomic;
pub mod brdf;
pub mod cut;
pub mod error;
pub mod field;
pub mod format;
pub mod gnomonic;
pub mod lanes;
pub mod light;
pub mod merge;
pub mod occluder;
pub mod rotate;
pub mod select;
pub mod shade;
pub mod sphere;
pub mod svc;
pub mod tree;

pub use error::{CoreError, FormatError};
