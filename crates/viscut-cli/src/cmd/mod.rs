//! The subcommands.

pub mod convert;
pub mod inspect;
pub mod options;
pub mod precompute;
