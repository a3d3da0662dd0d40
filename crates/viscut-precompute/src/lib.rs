//! # viscut-precompute
//!
//! The precomputation of METHOD.md ("Cuts"): for one rigid object,
//!
//! - an **SVC** per vertex: Ṽ_s(ω) = V(ω) · max(0, n·ω) over the N directions, V the
//!   visibility against the object itself, cut with the SVC thresholds ([`svc`]);
//! - a **VCF**: at the 6 G² S sample points around the object, V_j(ω) against the object,
//!   cut with the VCF thresholds (zero error: only equal regions merge) ([`vcf`]);
//! - a **ground field**: VCF cuts at points on the object's ground plane, the lower
//!   hemisphere left untraced ([`vcf`]).
//!
//! Each of the three is a stage of a run (module `stage`; its tracers in `tracers`): work
//! is split into chunks (a run of vertices, or one sphere of the field), computed in
//! parallel with rayon, each written atomically ([`chunks`]) to `<output>.partial/`
//! ([`partial`]) as soon as it is done. A run that is killed at any point and started
//! again skips the chunks it finds and finishes with a file byte-identical to an
//! uninterrupted run: chunks are deterministic and assembled in order ([`run`]). The
//! data's identity — which mesh and parameters it was made from — is in [`identity`].
//!
//! | module | what it implements |
//! |---|---|
//! | [`params`] | the parameters, their defaults and validation |
//! | [`svc`], [`vcf`] | the cut of one vertex or point (per-thread workers) |
//! | `stage`, `tracers` | a stage: its chunks, its tracer, its section; the chunk loop |
//! | [`chunks`], [`partial`] | chunk files and the partial folder (resumption) |
//! | [`identity`] | source and VCF hashes, staleness, VCF donors |
//! | [`estimate`] | the memory and disk a run needs, checked before it starts |
//! | [`run`] | the job: the stages in order, then the data file |
//! | [`report`] | what a run did |

pub mod chunks;
mod contact;
pub mod estimate;
pub mod identity;
pub mod params;
pub mod partial;
pub mod report;
pub mod run;
mod stage;
pub mod svc;
mod tracers;
pub mod vcf;

pub use identity::{find_vcf_donor, source_hash, vcf_hash};
pub use params::PrecomputeParams;
pub use report::PrecomputeReport;
pub use run::Precomputer;
pub use tracers::GROUND_LIFT;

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
    /// The output cannot be written there (checked before any work).
    #[error("cannot write the output: {0}")]
    Output(#[source] std::io::Error),
    /// The core refused something (parameters, the data file).
    #[error(transparent)]
    Core(#[from] viscut_core::CoreError),
    /// The ray tracer failed.
    #[error(transparent)]
    Trace(#[from] viscut_trace::TraceError),
    /// Parameters are out of range.
    #[error("invalid precomputation parameters: {0}")]
    Params(String),
    /// The machine lacks the memory or disk space the run was estimated to need
    /// ([`estimate`]); checked before the long work.
    #[error(
        "this precomputation needs about {} of {resource} (a data file of about {}), but {} {} available; lower the direction count (log2_n, --log2-n) or the field's size (spheres, grid, ground_rings, ground_sectors; --spheres …), or pass --no-resource-check to run anyway",
        estimate::gib(*needed),
        estimate::gib(*data),
        estimate::gib(*available),
        if *resource == estimate::Resource::Memory { "are" } else { "are free" }
    )]
    Resources {
        /// What is lacking.
        resource: estimate::Resource,
        /// Bytes the run needs.
        needed: u64,
        /// Bytes there are.
        available: u64,
        /// The data file's estimated bytes.
        data: u64,
    },
}
