//! The subcommands.

pub mod common;
pub mod compare;
pub mod convert;
pub mod demo;
pub mod edits;
pub mod inspect;
pub mod precompute;
pub mod reference;
pub mod render;
