//! Error near contact: how the vertices where two objects touch fare against the rest.
//!
//! Contact is where fields are weakest (METHOD.md, "Rendering"; the ground issue): a
//! vertex of object i is *near contact* when its distance to the surface of some other
//! object j is below δ. The distance is the exact point–triangle distance (closest point
//! on a triangle, Ericson, *Real-Time Collision Detection* §5.1.5) to j's triangles at
//! j's current position. For each δ the report gives the mean absolute error of those
//! vertices over the mean absolute error of all vertices: the claim to check is that it
//! stays below 2.
//!
//! The closest-point routine is `viscut_mesh::distance`'s; the box prefilter is ours,
//! run once per report.

use glam::Vec3;
use rayon::prelude::*;
use serde::Serialize;

use crate::engine::Object;

/// Error of the vertices near contact against the error of all vertices.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct ContactError {
    /// The distance δ below which a vertex is near contact (scene units).
    pub delta: f32,
    /// Vertices near contact.
    pub vertices: usize,
    /// Their mean absolute error ‖a − b‖.
    pub mean_abs: f64,
    /// The mean absolute error of all vertices.
    pub mean_abs_all: f64,
    /// `mean_abs / mean_abs_all` (the claim: ≤ 2).
    pub ratio: f64,
    /// Relative RMS error of the vertices near contact.
    pub rel_rms: f64,
}

pub use viscut_mesh::distance::point_triangle_distance;

/// For every object and vertex, the distance to the nearest other object's surface,
/// when it is below `max_distance` (`f32::INFINITY` otherwise).
pub fn contact_distances(objects: &[Object], max_distance: f32) -> Vec<Vec<f32>> {
    let world: Vec<Vec<Vec3>> = objects.iter().map(Object::world_positions).collect();
    let boxes: Vec<(Vec3, Vec3)> = objects.iter().map(crate::engine::world_box).collect();
    let d = Vec3::splat(max_distance);
    let mut out: Vec<Vec<f32>> = world.iter().map(|w| vec![f32::INFINITY; w.len()]).collect();
    for (i, wi) in world.iter().enumerate() {
        for (j, wj) in world.iter().enumerate() {
            if i == j {
                continue;
            }
            let (lo, hi) = (boxes[j].0 - d, boxes[j].1 + d);
            let candidates: Vec<usize> = (0..wi.len())
                .filter(|&v| wi[v].cmpge(lo).all() && wi[v].cmple(hi).all())
                .collect();
            if candidates.is_empty() {
                continue;
            }
            let (clo, chi) = candidates.iter().fold(
                (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
                |(a, b), &v| (a.min(wi[v]), b.max(wi[v])),
            );
            let (clo, chi) = (clo - d, chi + d);
            let tris: Vec<[Vec3; 3]> = objects[j]
                .mesh
                .triangles
                .iter()
                .map(|t| t.map(|k| wj[k as usize]))
                .filter(|t| {
                    let tlo = t[0].min(t[1]).min(t[2]);
                    let thi = t[0].max(t[1]).max(t[2]);
                    tlo.cmple(chi).all() && thi.cmpge(clo).all()
                })
                .collect();
            let dist: Vec<f32> = candidates
                .par_iter()
                .map(|&v| {
                    let p = wi[v];
                    tris.iter()
                        .map(|t| point_triangle_distance(p, t[0], t[1], t[2]))
                        .fold(f32::INFINITY, f32::min)
                })
                .collect();
            for (&v, x) in candidates.iter().zip(dist) {
                if x < max_distance {
                    out[i][v] = out[i][v].min(x);
                }
            }
        }
    }
    out
}

/// Error near contact for each δ in `deltas`, from per-object colours `a` against the
/// reference `b`.
pub fn contact_errors(
    objects: &[Object],
    a: &[Vec<Vec3>],
    b: &[Vec<Vec3>],
    deltas: &[f32],
) -> Vec<ContactError> {
    let dmax = deltas.iter().copied().fold(0.0f32, f32::max);
    contact_errors_at(&contact_distances(objects, dmax), a, b, deltas)
}

/// [`contact_errors`] from distances already found by [`contact_distances`] (with a
/// `max_distance` of at least every δ).
pub fn contact_errors_at(
    dist: &[Vec<f32>],
    a: &[Vec<Vec3>],
    b: &[Vec<Vec3>],
    deltas: &[f32],
) -> Vec<ContactError> {
    let all: Vec<f64> = a
        .iter()
        .zip(b)
        .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (*p - *q).as_dvec3().length()))
        .collect();
    let mean_all = all.iter().sum::<f64>() / all.len().max(1) as f64;
    deltas
        .iter()
        .map(|&delta| {
            let (mut n, mut eabs, mut e2, mut r2) = (0usize, 0.0f64, 0.0f64, 0.0f64);
            for ((ds, x), y) in dist.iter().zip(a).zip(b) {
                for ((d, p), q) in ds.iter().zip(x).zip(y) {
                    if *d < delta {
                        let e = (*p - *q).as_dvec3().length();
                        n += 1;
                        eabs += e;
                        e2 += e * e;
                        r2 += q.as_dvec3().length_squared();
                    }
                }
            }
            let mean_abs = eabs / n.max(1) as f64;
            ContactError {
                delta,
                vertices: n,
                mean_abs,
                mean_abs_all: mean_all,
                ratio: if mean_all > 0.0 {
                    mean_abs / mean_all
                } else {
                    0.0
                },
                rel_rms: if r2 > 0.0 { (e2 / r2).sqrt() } else { 0.0 },
            }
        })
        .collect()
}

/// For each object, its vertices nearer than `delta` to another object: their number and
/// mean absolute error of `a` against `b`.
pub fn near_contact_by_object(
    dist: &[Vec<f32>],
    a: &[Vec<Vec3>],
    b: &[Vec<Vec3>],
    delta: f32,
) -> Vec<(usize, f64)> {
    dist.iter()
        .zip(a)
        .zip(b)
        .map(|((ds, x), y)| {
            let (n, sum) = ds
                .iter()
                .zip(x.iter().zip(y))
                .filter(|(d, _)| **d < delta)
                .fold((0usize, 0.0f64), |(n, s), (_, (p, q))| {
                    (n + 1, s + (*p - *q).as_dvec3().length())
                });
            (n, sum / n.max(1) as f64)
        })
        .collect()
}

/// Relative RMS error of `a` against `b` of one object's vertices nearer than `delta`
/// to another object, and how many there are (the near-contact figure, taken
/// object by object: the ground's apart from the objects').
#[derive(Clone, Debug, Serialize)]
pub struct ObjectContact {
    /// The object's name.
    pub object: String,
    /// The distance δ (scene units).
    pub delta: f32,
    /// Its vertices near contact.
    pub vertices: usize,
    /// Their relative RMS error.
    pub rel_rms: f64,
}

/// [`ObjectContact`] of every object at distance `delta`, from the distances of
/// [`contact_distances`].
pub fn contact_by_object(
    objects: &[Object],
    dist: &[Vec<f32>],
    a: &[Vec<Vec3>],
    b: &[Vec<Vec3>],
    delta: f32,
) -> Vec<ObjectContact> {
    objects
        .iter()
        .zip(dist)
        .zip(a.iter().zip(b))
        .map(|((o, ds), (x, y))| {
            let (n, e2, r2) = ds
                .iter()
                .zip(x.iter().zip(y))
                .filter(|(d, _)| **d < delta)
                .fold((0usize, 0.0f64, 0.0f64), |(n, e, r), (_, (p, q))| {
                    (
                        n + 1,
                        e + (*p - *q).as_dvec3().length_squared(),
                        r + q.as_dvec3().length_squared(),
                    )
                });
            ObjectContact {
                object: o.name.clone(),
                delta,
                vertices: n,
                rel_rms: if r2 > 0.0 { (e2 / r2).sqrt() } else { 0.0 },
            }
        })
        .collect()
}
