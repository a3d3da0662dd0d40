//! The ground near contact on scenes beyond Table 1's (issue 13): `viscut bench
//! --contact-scene FILE`, for shapes with thin parts touching the ground (the thin
//! contact shapes of docs/BENCHMARKS.md §28–§29). Each scene is built as a user gets it
//! (its own settings, its data cached beside it as its file says), shaded once for its
//! camera and compared with the brute-force reference: the relative RMS error of each
//! object's vertices within δ = 2% of the smallest mesh object's extent of another
//! object, as Table 1's scenes report it. Nothing is timed.

use std::path::{Path, PathBuf};

use serde::Serialize;
use viscut_render::contact::ObjectContact;
use viscut_scene::build::{build_engine, scene_camera};
use viscut_scene::reference::{ReferenceOptions, reference_colors};
use viscut_scene::scene::Scene;

use crate::{BenchError, BenchOptions};

/// One further scene's error near contact.
#[derive(Clone, Debug, Serialize)]
pub struct ContactScene {
    /// The scene file.
    pub path: PathBuf,
    /// Each object's vertices near contact and their error.
    pub objects: Vec<ObjectContact>,
    /// Bytes of the scene's data files.
    pub data_bytes: u64,
    /// Seconds of precomputation, where its data was made by this run.
    pub precompute_seconds: Option<f64>,
}

/// Builds the scene at `path` and measures its error near contact.
pub fn contact_scene(path: &Path, opts: &BenchOptions) -> Result<ContactScene, BenchError> {
    let scene = Scene::load(path, &opts.folders).map_err(viscut_scene::BuildError::from)?;
    let (mut e, built) = build_engine(&scene, &opts.build_options())?;
    let eye = scene_camera(&scene, &e).position;
    e.update(eye);
    let (reference, _) = reference_colors(
        &e,
        eye,
        &ReferenceOptions {
            backend: opts.backend,
            ray_offset: scene.precompute_params().ray_offset,
            progress: opts.progress,
        },
    )?;
    let data_bytes = built
        .data_files
        .iter()
        .filter_map(|(p, _)| std::fs::metadata(p).ok())
        .map(|m| m.len())
        .sum();
    let made: Vec<f64> = built.precomputed.iter().map(|p| p.total_seconds).collect();
    Ok(ContactScene {
        path: path.to_path_buf(),
        objects: crate::bench_scene::contact_objects(&e, &reference),
        data_bytes,
        precompute_seconds: (!made.is_empty()).then(|| made.iter().sum()),
    })
}
