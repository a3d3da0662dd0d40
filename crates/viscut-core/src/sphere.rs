//! Sample directions on the unit sphere: point repulsion, neighbour grids and
//! uniformity figures (METHOD.md, "Shading": N directions "spread evenly over the
//! unit sphere by point repulsion [5]; each stands for 4π/N steradians").
//!
//! # Generation
//!
//! The N = 2^k points start from a Fibonacci lattice (golden-angle spiral), turned by a
//! random rotation and jittered by a fifth of the mean spacing, both drawn from the seed.
//! They are then relaxed by repulsion. Each pair closer than the cut-off radius
//! `r_c = cutoff · a` (a = √(4π/N), the mean spacing) repels with the potential
//!
//! ```text
//!     φ(d) = r_c/d + d/r_c − 2        (d < r_c),   φ(d) = 0 otherwise,
//! ```
//!
//! which is zero with zero slope at the cut-off, so the truncation adds no
//! discontinuity. The force on p_i is
//!
//! ```text
//!     F_i = Σ_j (r_c/d_ij² − 1/r_c) · (p_i − p_j)/d_ij .
//! ```
//!
//! Each iteration moves every point by `τ · F_i` projected on the tangent plane
//! (τ = η a³ / r_c, the displacement capped at a/4) and renormalises it. The update is a
//! Jacobi step (every point from the previous positions), so the result does not depend
//! on how rayon splits the work: the same seed gives the same bits on every run.
//! Neighbours come from a uniform 3-D grid of cell size r_c ([`SphereGrid`]), so an
//! iteration costs O(N); 65,536 points take about a second on two cores.
//!
//! # Uniformity
//!
//! [`Uniformity`] reports the ratio of the smallest to the mean nearest-neighbour angle
//! and the spread of the exact spherical Voronoi cell areas around 4π/N. The Voronoi
//! cell of p is computed in p's gnomonic (central) projection, where great circles are
//! straight lines: the bisector of p and q, {x : x·(q − p) = 0}, becomes the line
//! a·u + b·v + c = 0 with a = t₁·(q−p), b = t₂·(q−p), c = p·q − 1, and the cell is the
//! intersection of half-planes, clipped exactly. Its area is the sum of the spherical
//! triangles (p, x_i, x_{i+1}), each from Van Oosterom and Strackee's formula
//! tan(E/2) = |a·(b×c)| / (1 + a·b + b·c + c·a).

use glam::{DVec3, Vec3};
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;

use crate::error::CoreError;

/// Smallest supported log2 of the direction count.
pub const MIN_LOG2_N: u32 = 6;
/// Largest supported log2 of the direction count.
pub const MAX_LOG2_N: u32 = 16;

/// Parameters of the point-repulsion generator.
///
/// | name | default | meaning |
/// |---|---|---|
/// | `log2_n` | 15 | N = 2^log2_n directions (6..=16; the paper uses 15 or 16) |
/// | `seed` | 1 | seed of the initial rotation and jitter |
/// | `iterations` | 30 | repulsion iterations (more makes lattice defects sharper, not the set more even: see `docs/BENCHMARKS.md`) |
/// | `cutoff` | 2.5 | cut-off radius of the repulsion, in mean spacings |
/// | `step` | 0.12 | step factor η |
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RepulsionParams {
    /// N = 2^log2_n directions.
    pub log2_n: u32,
    /// Seed of the initial rotation and jitter.
    pub seed: u64,
    /// Number of repulsion iterations.
    pub iterations: u32,
    /// Cut-off radius in mean spacings a = √(4π/N).
    pub cutoff: f64,
    /// Step factor η of the gradient step.
    pub step: f64,
}

impl Default for RepulsionParams {
    fn default() -> Self {
        Self {
            log2_n: 15,
            seed: 1,
            iterations: 30,
            cutoff: 2.5,
            step: 0.12,
        }
    }
}

impl RepulsionParams {
    /// Default parameters for N = 2^log2_n directions.
    pub fn with_log2_n(log2_n: u32) -> Self {
        Self {
            log2_n,
            ..Self::default()
        }
    }

    /// Number of directions N.
    pub fn count(&self) -> usize {
        1usize << self.log2_n
    }

    fn validate(&self) -> Result<(), CoreError> {
        if !(MIN_LOG2_N..=MAX_LOG2_N).contains(&self.log2_n) {
            return Err(CoreError::InvalidParameter(format!(
                "log2 of the direction count must be in {MIN_LOG2_N}..={MAX_LOG2_N}, got {}",
                self.log2_n
            )));
        }
        if !(self.cutoff >= 1.0 && self.cutoff <= 6.0) {
            return Err(CoreError::InvalidParameter(format!(
                "repulsion cut-off must be within 1..=6 mean spacings, got {}",
                self.cutoff
            )));
        }
        if !(self.step > 0.0 && self.step <= 1.0) {
            return Err(CoreError::InvalidParameter(format!(
                "repulsion step must be within (0, 1], got {}",
                self.step
            )));
        }
        Ok(())
    }
}

/// Mean spacing a = √(4π/N) of N evenly spread points on the unit sphere.
pub fn mean_spacing(n: usize) -> f64 {
    (4.0 * std::f64::consts::PI / n as f64).sqrt()
}

/// Generates N = 2^k evenly spread unit directions by point repulsion.
///
/// Deterministic: the same parameters give the same directions, bit for bit.
pub fn generate_directions(params: &RepulsionParams) -> Result<Vec<Vec3>, CoreError> {
    params.validate()?;
    let n = params.count();
    let a = mean_spacing(n);
    let rc = params.cutoff * a;
    let mut rng = rand_pcg::Pcg64::seed_from_u64(params.seed);

    // Fibonacci lattice, turned by a random rotation, jittered by a/5.
    let rotation = random_rotation(&mut rng);
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let mut pts: Vec<DVec3> = (0..n)
        .map(|i| {
            let y = 1.0 - (2.0 * i as f64 + 1.0) / n as f64;
            let r = (1.0 - y * y).max(0.0).sqrt();
            let phi = golden * i as f64;
            let p = DVec3::new(r * phi.cos(), y, r * phi.sin());
            let jitter = DVec3::new(
                rng.random::<f64>() - 0.5,
                rng.random::<f64>() - 0.5,
                rng.random::<f64>() - 0.5,
            ) * (0.4 * a);
            (rotation * p + jitter).normalize()
        })
        .collect();

    let tau = params.step * a * a * a / rc;
    let cap = 0.25 * a;
    let mut next = vec![DVec3::ZERO; n];
    for _ in 0..params.iterations {
        let grid = SphereGrid::new_f64(&pts, rc);
        next.par_iter_mut().enumerate().for_each(|(i, out)| {
            let p = pts[i];
            let mut f = DVec3::ZERO;
            grid.for_each_near_f64(p, |j| {
                if j as usize == i {
                    return;
                }
                let d = p - pts[j as usize];
                let dist2 = d.length_squared();
                if dist2 >= rc * rc || dist2 == 0.0 {
                    return;
                }
                let dist = dist2.sqrt();
                f += d * ((rc / dist2 - 1.0 / rc) / dist);
            });
            let f_tan = f - p * f.dot(p);
            let mut step = f_tan * tau;
            let len = step.length();
            if len > cap {
                step *= cap / len;
            }
            *out = (p + step).normalize();
        });
        std::mem::swap(&mut pts, &mut next);
    }
    Ok(pts.into_iter().map(|p| p.as_vec3().normalize()).collect())
}

fn random_rotation(rng: &mut rand_pcg::Pcg64) -> glam::DMat3 {
    // Uniform random rotation from a uniform unit quaternion (Shoemake).
    let u1: f64 = rng.random();
    let u2: f64 = rng.random::<f64>() * std::f64::consts::TAU;
    let u3: f64 = rng.random::<f64>() * std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let q = glam::DQuat::from_xyzw(a * u2.sin(), a * u2.cos(), b * u3.sin(), b * u3.cos());
    glam::DMat3::from_quat(q.normalize())
}

/// A uniform 3-D grid over the cube [−1, 1]³ that buckets points of the unit sphere,
/// for neighbour queries within one cell size.
///
/// Complexity: building is a counting sort, O(N + cells); a query visits the 27 cells
/// around the query point.
#[derive(Clone, Debug)]
pub struct SphereGrid {
    dim: usize,
    inv_cell: f64,
    cell_start: Vec<u32>,
    items: Vec<u32>,
}

impl SphereGrid {
    /// Buckets `points` into cells of side at least `cell`.
    pub fn new(points: &[Vec3], cell: f64) -> Self {
        let p: Vec<DVec3> = points.iter().map(|p| p.as_dvec3()).collect();
        Self::new_f64(&p, cell)
    }

    fn new_f64(points: &[DVec3], cell: f64) -> Self {
        let dim = ((2.0 / cell).floor() as usize).clamp(1, 512);
        let inv_cell = dim as f64 / 2.0;
        let mut counts = vec![0u32; dim * dim * dim + 1];
        let keys: Vec<u32> = points
            .iter()
            .map(|p| Self::key(dim, inv_cell, *p) as u32)
            .collect();
        for &k in &keys {
            counts[k as usize + 1] += 1;
        }
        for i in 1..counts.len() {
            counts[i] += counts[i - 1];
        }
        let mut fill = counts.clone();
        let mut items = vec![0u32; points.len()];
        for (i, &k) in keys.iter().enumerate() {
            let slot = &mut fill[k as usize];
            items[*slot as usize] = i as u32;
            *slot += 1;
        }
        Self {
            dim,
            inv_cell,
            cell_start: counts,
            items,
        }
    }

    fn coord(dim: usize, inv_cell: f64, x: f64) -> usize {
        (((x + 1.0) * inv_cell).floor().max(0.0) as usize).min(dim - 1)
    }

    fn key(dim: usize, inv_cell: f64, p: DVec3) -> usize {
        let (x, y, z) = (
            Self::coord(dim, inv_cell, p.x),
            Self::coord(dim, inv_cell, p.y),
            Self::coord(dim, inv_cell, p.z),
        );
        x + dim * (y + dim * z)
    }

    fn for_each_near_f64(&self, p: DVec3, mut f: impl FnMut(u32)) {
        let d = self.dim;
        let c = [
            Self::coord(d, self.inv_cell, p.x),
            Self::coord(d, self.inv_cell, p.y),
            Self::coord(d, self.inv_cell, p.z),
        ];
        let lo = |v: usize| v.saturating_sub(1);
        let hi = |v: usize| (v + 1).min(d - 1);
        for z in lo(c[2])..=hi(c[2]) {
            for y in lo(c[1])..=hi(c[1]) {
                let row = d * (y + d * z);
                let (a, b) = (row + lo(c[0]), row + hi(c[0]));
                let (s, e) = (self.cell_start[a], self.cell_start[b + 1]);
                for &i in &self.items[s as usize..e as usize] {
                    f(i);
                }
            }
        }
    }

    /// Calls `f` with the index of every point in the 27 cells around `p`; this
    /// includes every point within one cell size of `p`.
    pub fn for_each_near(&self, p: Vec3, f: impl FnMut(u32)) {
        self.for_each_near_f64(p.as_dvec3(), f)
    }
}

/// Nearest-direction queries over a fixed direction set.
///
/// The grid's cells are larger than the covering radius of the set, so the nearest
/// direction of any query always lies in the 27 cells around it; if the covering radius
/// is larger than assumed the query falls back to a wider search, so the answer is exact
/// for every input.
#[derive(Clone, Debug)]
pub struct NearestDirection {
    dirs: Vec<Vec3>,
    grid: SphereGrid,
    cell: f64,
}

impl NearestDirection {
    /// Builds the lookup over `dirs` (unit vectors).
    pub fn new(dirs: &[Vec3]) -> Self {
        let cell = 1.6 * mean_spacing(dirs.len().max(1));
        Self {
            dirs: dirs.to_vec(),
            grid: SphereGrid::new(dirs, cell),
            cell,
        }
    }

    /// The index of the direction closest to `d` (a unit vector); ties go to the lower
    /// index.
    pub fn nearest(&self, d: Vec3) -> u32 {
        let mut best = (f32::NEG_INFINITY, u32::MAX);
        self.grid.for_each_near(d, |i| {
            let dot = self.dirs[i as usize].dot(d);
            if dot > best.0 || (dot == best.0 && i < best.1) {
                best = (dot, i);
            }
        });
        // The nearest is certain when it lies within one cell of d.
        let certain = best.1 != u32::MAX && {
            let chord2 = 2.0 - 2.0 * best.0 as f64;
            chord2 <= self.cell * self.cell
        };
        if certain {
            return best.1;
        }
        self.dirs
            .iter()
            .enumerate()
            .fold((f32::NEG_INFINITY, u32::MAX), |acc, (i, v)| {
                let dot = v.dot(d);
                if dot > acc.0 { (dot, i as u32) } else { acc }
            })
            .1
    }
}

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
            let mut nb: Vec<(f64, DVec3)> = Vec::with_capacity(64);
            grid.for_each_near_f64(pts[i], |j| {
                if j as usize != i {
                    let q = pts[j as usize];
                    nb.push(((pts[i] - q).length_squared(), q));
                }
            });
            nb.sort_by(|x, y| x.0.total_cmp(&y.0));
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

/// Exact spherical Voronoi cell areas (steradians) of unit directions `dirs`.
pub fn voronoi_areas(dirs: &[Vec3]) -> Vec<f64> {
    let n = dirs.len();
    let pts: Vec<DVec3> = dirs.iter().map(|d| d.as_dvec3().normalize()).collect();
    let grid = SphereGrid::new_f64(&pts, 3.0 * mean_spacing(n));
    (0..n)
        .into_par_iter()
        .map(|i| {
            let mut nb: Vec<(f64, DVec3)> = Vec::with_capacity(64);
            grid.for_each_near_f64(pts[i], |j| {
                if j as usize != i {
                    let q = pts[j as usize];
                    nb.push(((pts[i] - q).length_squared(), q));
                }
            });
            nb.sort_by(|x, y| x.0.total_cmp(&y.0));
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deterministic_for_a_seed() {
        let p = RepulsionParams {
            log2_n: 10,
            iterations: 20,
            ..Default::default()
        };
        let a = generate_directions(&p).unwrap();
        let b = generate_directions(&p).unwrap();
        assert_eq!(a, b);
        let c = generate_directions(&RepulsionParams { seed: 2, ..p }).unwrap();
        assert_ne!(a, c);
    }

    #[test]
    fn repulsion_improves_uniformity() {
        let base = RepulsionParams {
            log2_n: 11,
            iterations: 0,
            ..Default::default()
        };
        let before = uniformity(&generate_directions(&base).unwrap());
        let after = uniformity(
            &generate_directions(&RepulsionParams {
                iterations: 60,
                ..base
            })
            .unwrap(),
        );
        assert!(after.nn_ratio > before.nn_ratio, "{before:?} -> {after:?}");
        assert!(after.nn_ratio > 0.75, "{after:?}");
        assert!(after.area_std < 0.05, "{after:?}");
    }

    #[test]
    fn voronoi_areas_tile_the_sphere() {
        let d = generate_directions(&RepulsionParams::with_log2_n(9)).unwrap();
        let total: f64 = voronoi_areas(&d).iter().sum();
        assert!((total - 4.0 * std::f64::consts::PI).abs() < 1e-9, "{total}");
        // Octahedron: six equal cells of 4π/6.
        let oct = [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
        for a in voronoi_areas(&oct) {
            assert!((a - 4.0 * std::f64::consts::PI / 6.0).abs() < 1e-9, "{a}");
        }
    }

    #[test]
    fn nearest_matches_brute_force() {
        let d = generate_directions(&RepulsionParams {
            log2_n: 10,
            iterations: 10,
            ..Default::default()
        })
        .unwrap();
        let nd = NearestDirection::new(&d);
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        for _ in 0..2000 {
            let q = Vec3::new(
                rng.random::<f32>() - 0.5,
                rng.random::<f32>() - 0.5,
                rng.random::<f32>() - 0.5,
            )
            .normalize();
            let brute = d
                .iter()
                .enumerate()
                .fold((f32::NEG_INFINITY, 0u32), |acc, (i, v)| {
                    let dot = v.dot(q);
                    if dot > acc.0 { (dot, i as u32) } else { acc }
                })
                .1;
            let got = nd.nearest(q);
            assert_eq!(d[got as usize].dot(q), d[brute as usize].dot(q));
        }
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(generate_directions(&RepulsionParams::with_log2_n(3)).is_err());
        assert!(generate_directions(&RepulsionParams::with_log2_n(17)).is_err());
    }
}
