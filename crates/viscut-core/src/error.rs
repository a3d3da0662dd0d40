//! Typed errors of the core crate.

use std::path::PathBuf;

/// Errors of the core crate.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CoreError {
    /// A parameter is out of its range.
    #[error("invalid parameter: {0}")]
    InvalidParameter(String),
    /// A direction tree broke one of its invariants.
    #[error("invalid direction tree: {0}")]
    InvalidTree(String),
    /// A cut is not a cut of the tree.
    #[error("invalid cut: {0}")]
    InvalidCut(String),
    /// An environment map could not be used.
    #[error("invalid environment map: {0}")]
    InvalidEnvironment(String),
    /// A data file could not be read or written.
    #[error("{path}: {kind}")]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        kind: FormatError,
    },
    /// An I/O error with the file it happened on.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
}

/// What is wrong with a data file.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
#[non_exhaustive]
pub enum FormatError {
    /// The file does not start with the magic bytes.
    #[error("not a viscut data file (bad magic bytes)")]
    BadMagic,
    /// The format version is not this program's.
    #[error("format version {found} is not supported (this program reads version {expected})")]
    WrongVersion {
        /// Version in the file.
        found: u32,
        /// Version this program reads.
        expected: u32,
    },
    /// The file is shorter than its header or sections say.
    #[error("file is truncated: {0}")]
    Truncated(String),
    /// A section's checksum does not match its bytes.
    #[error("section {section} is corrupted (checksum {found:08x}, expected {expected:08x})")]
    Corrupted {
        /// The section's name.
        section: &'static str,
        /// Checksum computed from the bytes.
        found: u32,
        /// Checksum stored in the file.
        expected: u32,
    },
    /// The file was made from another mesh or with other parameters.
    #[error("data is stale: it was computed from another mesh or with other parameters ({0})")]
    Stale(String),
    /// A structural field is inconsistent.
    #[error("inconsistent contents: {0}")]
    Inconsistent(String),
}
