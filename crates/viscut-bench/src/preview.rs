//! A drag's preview, measured (issue 12): ours moved along the bench's 10 translations
//! under [`Fidelity::Preview`] (each field lookup's nearest sample point alone), the
//! preview's error against the brute-force reference at the last of them, the time to
//! the exact result after the release, and the exact result's error there.

use std::time::Instant;

use glam::Vec3;
use serde::Serialize;
use viscut_precompute::PrecomputeParams;
use viscut_render::compare::{ErrorStats, error_stats};
use viscut_render::engine::{Engine, Fidelity};

use crate::engines::{colors, reference};
use crate::scenes::Moves;
use crate::stats::{median, median_count};
use crate::{BenchError, BenchOptions};

/// What the preview measured.
#[derive(Clone, Debug, Serialize)]
pub struct PreviewResult {
    /// Median time of a preview move, from the move to every colour updated (s).
    pub move_seconds: f64,
    /// Median vertices merged per preview move.
    pub merged_vertices: f64,
    /// From the release (back to exact) to every colour exact (s).
    pub release_seconds: f64,
    /// Vertices merged at the release.
    pub release_merged: usize,
    /// The preview's error against the reference at the last position.
    pub error: ErrorStats,
    /// The exact result's error there.
    pub exact_error: ErrorStats,
}

/// Drags `moves.object` of `e` (ours, standing at the path's end after the timed runs)
/// along the bench's path under the preview, then releases it; it ends where it began,
/// exact.
pub(crate) fn measure_preview(
    e: &mut Engine,
    at: (&Moves, Vec3),
    params: &PrecomputeParams,
    opts: &BenchOptions,
) -> Result<PreviewResult, BenchError> {
    let (moves, eye) = at;
    let back = e.objects()[moves.object].translation;
    e.set_fidelity(Fidelity::Preview);
    let (mut times, mut merged) = (Vec::new(), Vec::new());
    for t in &moves.path {
        let start = Instant::now();
        e.move_object(moves.object, *t);
        let u = e.update(eye);
        times.push(start.elapsed().as_secs_f64());
        merged.push(u.merged);
    }
    let preview = colors(e);
    let start = Instant::now();
    e.set_fidelity(Fidelity::Exact);
    let u = e.update(eye);
    let release_seconds = start.elapsed().as_secs_f64();
    let r = reference(e, eye, params.ray_offset, opts)?;
    let result = PreviewResult {
        move_seconds: median(&times),
        merged_vertices: median_count(&merged),
        release_seconds,
        release_merged: u.merged,
        error: error_stats(&preview, &r),
        exact_error: error_stats(&colors(e), &r),
    };
    e.move_object(moves.object, back);
    e.update(eye);
    Ok(result)
}
