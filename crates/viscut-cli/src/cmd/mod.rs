//! The subcommands.

pub mod bench;
pub mod check_image;
pub mod common;
pub mod compare;
pub mod convert;
pub mod demo;
pub mod edits;
pub mod import;
pub mod inspect;
pub mod precompute;
pub mod reference;
pub mod render;
#[cfg(feature = "viewer")]
pub mod view;
