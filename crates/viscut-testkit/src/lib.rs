//! # viscut-testkit
//!
//! Helpers for viscut's tests, benchmarks and examples, kept out of the libraries:
//!
//! | module | what |
//! |---|---|
//! | [`data_dir`] | where the shared test and benchmark assets (`../shared/data`) are |
//! | [`synth`] | SVC- and VCF-like synthetic cuts, for benchmarks and tests without a ray tracer |
//!
//! Only dev-dependencies name this crate; it is not published.

pub mod boxes;
pub mod data_dir;
pub mod synth;
