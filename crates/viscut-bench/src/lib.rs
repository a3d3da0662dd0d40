//! # viscut-bench
//!
//! `viscut bench`: the paper's Table 1 and Figs. 8 and 9, measured here.
//!
//! For each scene (teapot, bunny; `scenes/*.toml`), on the same precomputed data and the
//! same sequence of edits, three engines run side by side:
//!
//! | method | cuts | merge |
//! |---|---|---|
//! | baseline \[2\] + \[6\] | index-coded, f32 values | overlap search |
//! | paper | height-coded, 1-bit values | the counter merge, step by step |
//! | ours | height-coded, 1-bit values | counter merge with runs |
//!
//! The baseline's data is ours re-encoded losslessly (`viscut convert`), so the three
//! shade the same cuts; the bench checks they give the same colours within rounding.
//! Each run times a BRDF edit (the Blinn-Phong exponent), a view change, a lighting
//! rotation and 10 object moves (time from the move to all colours updated, and the
//! merge alone); the engines take turns in a rotating order, and medians over the runs
//! are reported. Errors are against the brute-force reference.
//!
//! The modules, in the order a run uses them:
//!
//! - [`scenes`]: the two scenes, their Table 1 rows, loading, the moves;
//! - [`methods`]: the three methods and [`PerMethod`], one value per method;
//! - `engines`: the three engines on the same data, their data sizes and colours;
//! - [`timing`]: the timed sequence of edits and its [`Samples`];
//! - [`stats`]: medians, and how far the methods' colours and images are apart;
//! - `bench_scene`: one scene measured, step by step; `sweep`: the threshold sweep;
//! - [`report`]: the report's types; [`markdown`](mod@markdown), [`json`], `plots` and
//!   `figures`: its outputs.

mod bench_scene;
mod contact_scenes;
mod engines;
mod error;
mod figures;
pub mod json;
pub mod markdown;
pub mod methods;
mod options;
mod plots;
pub mod preview;
pub mod report;
pub mod scaling;
pub mod scenes;
pub mod stats;
mod sweep;
pub mod timing;

#[cfg(test)]
mod fixture;

pub use bench_scene::bench_scene;
pub use contact_scenes::{ContactScene, contact_scene};
pub use error::BenchError;
pub use figures::{FigureImage, write_figures};
pub use json::write_json;
pub use markdown::markdown;
pub use methods::{BASELINE, METHODS, OURS, PAPER, PerMethod, method_name};
pub use options::BenchOptions;
pub use plots::write_plots;
pub use report::{BenchReport, MethodResult, Ratios, SceneResult, SweepPoint, machine};
pub use scenes::{BenchScene, PaperRow, SceneSelection, camera_of, load_scene};
pub use sweep::sweep;
pub use timing::Samples;

/// Runs the bench.
pub fn run(opts: &BenchOptions) -> Result<BenchReport, BenchError> {
    std::fs::create_dir_all(&opts.out).map_err(|e| BenchError::Io(opts.out.clone(), e))?;
    let mut scenes = Vec::new();
    for s in &opts.scenes {
        scenes.push(bench_scene(*s, opts)?);
    }
    let sweep = if opts.sweep { sweep(opts)? } else { Vec::new() };
    let contact_scenes = opts
        .contact_scenes
        .iter()
        .map(|p| contact_scene(p, opts))
        .collect::<Result<_, _>>()?;
    Ok(BenchReport {
        machine: machine(),
        runs: opts.runs,
        quick: opts.quick,
        backend: opts.backend.name().into(),
        scenes,
        sweep,
        contact_scenes,
    })
}
