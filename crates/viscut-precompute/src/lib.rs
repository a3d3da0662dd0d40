//! # viscut-precompute
//!
//! The precomputation of METHOD.md ("Cuts"): for one rigid object,
//!
//! - an **SVC** per vertex: Ṽ_s(ω) = V(ω) · max(0, n·ω) over the N directions, V the
//!   visibility against the object itself, cut with the SVC thresholds ([`svc`]);
//! - a **VCF**: at the 6 G² S sample points around the object, V_j(ω) against the object,
//!   cut with the VCF thresholds (zero error: only equal regions merge) ([`vcf`]).
//!
//! Work is split into chunks (a run of vertices, or one sphere of the field), computed
//! in parallel with rayon, each written atomically to `<output>.partial/` as soon as it
//! is done. A run that is killed at any point and started again skips the chunks it
//! finds and finishes with a file byte-identical to an uninterrupted run: chunks are
//! deterministic and assembled in order ([`run`]).

pub mod chunks;
pub mod params;
pub mod run;
pub mod svc;
pub mod vcf;

pub use params::PrecomputeParams;
pub use run::{PrecomputeReport, Precomputer, find_vcf_donor, source_hash, vcf_hash};

/// Errors of the precomputation.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PrecomputeError {
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// The error.
        #[source]
        source: std::io::Error,
    },
    /// The core refused something (parameters, the data file).
    #[error(transparent)]
    Core(#[from] viscut_core::CoreError),
    /// The ray tracer failed.
    #[error(transparent)]
    Trace(#[from] viscut_trace::TraceError),
    /// Parameters are out of range.
    #[error("invalid precomputation parameters: {0}")]
    Params(String),
}
