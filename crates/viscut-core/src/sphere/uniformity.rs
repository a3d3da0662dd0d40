//! Uniformity figures of a direction set (see [`crate::sphere`], "Uniformity"): nearest-
//! neighbour angles and exact spherical Voronoi cell areas, each cell clipped in the
//! gnomonic projection around its point and summed from spherical triangles
//! (Van Oosterom and Strackee: tan(E/2) = |a·(b×c)| / (1 + a·b + b·c + c·a)).

use glam::{DVec3, Vec3};
use rayon::prelude::*;

use super::grid::SphereGrid;
use super::grid::mean_spacing;

/// Uniformity figures of a direction set.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Uniformity {
    /// Number of directions.
    pub count: usize,
    /// Smallest nearest-neighbour angle, radians.
    pub min_nn_angle: f64,
    /// Mean nearest-neighbour angle, radians.
    pub mean_nn_angle: f64,
    /// `min_nn_angle / mean_nn_angle` (1 is a perfect lattice; random points give ~0).
    pub nn_ratio: f64,
    /// Smallest Voronoi cell area over 4π/N.
    pub area_min: f64,
    /// Largest Voronoi cell area over 4π/N.
    pub area_max: f64,
    /// Standard deviation of the Voronoi cell areas over 4π/N.
    pub area_std: f64,
    /// Sum of all Voronoi cell areas over 4π (1 up to rounding).
    pub area_total: f64,
}

/// Measures nearest-neighbour angles and Voronoi cell areas of `dirs`.
pub fn uniformity(dirs: &[Vec3]) -> Uniformity {
    let n = dirs.len();
    let pts: Vec<DVec3> = dirs.iter().map(|d| d.as_dvec3().normalize()).collect();
    let a = mean_spacing(n);
    let grid = SphereGrid::new_f64(&pts, 3.0 * a);
    let per_point: Vec<(f64, f64)> = (0..n)
        .into_par_iter()
        .map(|i| {
            let nb = sorted_neighbours(&grid, &pts, i);
            let nn = nb
                .first()
                .map(|(_, q)| pts[i].dot(*q).clamp(-1.0, 1.0).acos())
                .unwrap_or(std::f64::consts::PI);
            let area = voronoi_cell_area(pts[i], &nb, &pts, i);
            (nn, area)
        })
        .collect();
    let nn_min = per_point.iter().map(|x| x.0).fold(f64::INFINITY, f64::min);
    let nn_mean = per_point.iter().map(|x| x.0).sum::<f64>() / n as f64;
    let unit = 4.0 * std::f64::consts::PI / n as f64;
    let areas: Vec<f64> = per_point.iter().map(|x| x.1 / unit).collect();
    let mean = areas.iter().sum::<f64>() / n as f64;
    let var = areas.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
    Uniformity {
        count: n,
        min_nn_angle: nn_min,
        mean_nn_angle: nn_mean,
        nn_ratio: nn_min / nn_mean,
        area_min: areas.iter().copied().fold(f64::INFINITY, f64::min),
        area_max: areas.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        area_std: var.sqrt(),
        area_total: areas.iter().sum::<f64>() / n as f64,
    }
}

/// The points of `pts` in `grid`'s cells around point `i` (itself left out), with their
/// squared distances to it, nearest first.
fn sorted_neighbours(grid: &SphereGrid, pts: &[DVec3], i: usize) -> Vec<(f64, DVec3)> {
    let mut nb: Vec<(f64, DVec3)> = Vec::with_capacity(64);
    grid.for_each_near_f64(pts[i], |j| {
        if j as usize != i {
            let q = pts[j as usize];
            nb.push(((pts[i] - q).length_squared(), q));
        }
    });
    nb.sort_by(|x, y| x.0.total_cmp(&y.0));
    nb
}

/// Exact spherical Voronoi cell areas (steradians) of unit directions `dirs`.
pub fn voronoi_areas(dirs: &[Vec3]) -> Vec<f64> {
    let n = dirs.len();
    let pts: Vec<DVec3> = dirs.iter().map(|d| d.as_dvec3().normalize()).collect();
    let grid = SphereGrid::new_f64(&pts, 3.0 * mean_spacing(n));
    (0..n)
        .into_par_iter()
        .map(|i| {
            let nb = sorted_neighbours(&grid, &pts, i);
            voronoi_cell_area(pts[i], &nb, &pts, i)
        })
        .collect()
}

/// Area of p's Voronoi cell given its neighbours sorted by distance (every point within
/// chord distance `3a` is among them). Falls back to all points when the local neighbours
/// cannot prove the cell complete.
fn voronoi_cell_area(p: DVec3, sorted_nb: &[(f64, DVec3)], all: &[DVec3], me: usize) -> f64 {
    let a = mean_spacing(all.len());
    if let Some(area) = clip_cell(p, sorted_nb, 9.0 * a * a) {
        return area;
    }
    let mut every: Vec<(f64, DVec3)> = all
        .iter()
        .enumerate()
        .filter(|(j, _)| *j != me)
        .map(|(_, q)| ((p - *q).length_squared(), *q))
        .collect();
    every.sort_by(|x, y| x.0.total_cmp(&y.0));
    clip_cell(p, &every, f64::INFINITY).unwrap_or(0.0)
}

/// Clips p's cell by the bisectors of neighbours (sorted by chord² distance; every point
/// within chord² `complete2` of p is among them) and returns its area, or `None` when
/// the neighbours given do not reach far enough to prove that no other point cuts it.
///
/// The bisector of p and q can only cut the cell if some cell vertex x is nearer to q
/// than to p; then |p − q| ≤ |p − x| + |x − q| < 2R, R the farthest vertex's chord
/// distance. So once the next neighbour is at least 2R away, the cell is final.
fn clip_cell(p: DVec3, nb: &[(f64, DVec3)], complete2: f64) -> Option<f64> {
    let helper = if p.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    let t1 = p.cross(helper).normalize();
    let t2 = p.cross(t1);
    // Any cell with at least four well-spread neighbours lies well within the
    // hemisphere around p; start from a large square of the gnomonic plane
    // (tan 80° ≈ 5.7) and require the final cell to be inside it.
    let big = 6.0;
    let mut poly: Vec<[f64; 2]> = vec![[-big, -big], [big, -big], [big, big], [-big, big]];
    let mut scratch = Vec::with_capacity(16);
    let mut reach2 = f64::INFINITY; // (2R)²
    let mut proven = false;
    for &(chord2, q) in nb {
        if chord2 >= reach2 {
            proven = true;
            break;
        }
        if chord2 > complete2 {
            return None;
        }
        let d = q - p;
        let (a, b, c) = (t1.dot(d), t2.dot(d), p.dot(q) - 1.0);
        // keep a·u + b·v + c ≤ 0
        scratch.clear();
        for k in 0..poly.len() {
            let s = poly[k];
            let e = poly[(k + 1) % poly.len()];
            let fs = a * s[0] + b * s[1] + c;
            let fe = a * e[0] + b * e[1] + c;
            if fs <= 0.0 {
                scratch.push(s);
            }
            if (fs <= 0.0) != (fe <= 0.0) {
                let t = fs / (fs - fe);
                scratch.push([s[0] + t * (e[0] - s[0]), s[1] + t * (e[1] - s[1])]);
            }
        }
        std::mem::swap(&mut poly, &mut scratch);
        if poly.len() < 3 {
            return Some(0.0);
        }
        let r2 = poly
            .iter()
            .map(|v| (p - (p + t1 * v[0] + t2 * v[1]).normalize()).length_squared())
            .fold(0.0, f64::max);
        reach2 = 4.0 * r2;
    }
    if !proven && reach2 > complete2 {
        return None;
    }
    // A vertex still on the starting square means the cell was not closed.
    if poly.iter().any(|v| v[0].abs() >= big || v[1].abs() >= big) {
        return None;
    }
    let verts: Vec<DVec3> = poly
        .iter()
        .map(|v| (p + t1 * v[0] + t2 * v[1]).normalize())
        .collect();
    let mut area = 0.0;
    for k in 0..verts.len() {
        area += spherical_triangle_area(p, verts[k], verts[(k + 1) % verts.len()]);
    }
    Some(area)
}

/// Area of the spherical triangle with unit vertices a, b, c (Van Oosterom and
/// Strackee, 1983).
pub fn spherical_triangle_area(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let num = a.dot(b.cross(c)).abs();
    let den = 1.0 + a.dot(b) + b.dot(c) + c.dot(a);
    2.0 * num.atan2(den)
}
