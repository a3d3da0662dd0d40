//! Neighbour queries on the unit sphere: a uniform 3-D grid of buckets
//! ([`SphereGrid`], a counting sort; a query visits 27 cells) and the exact nearest
//! direction of a fixed set ([`NearestDirection`]).

use glam::{DVec3, Vec3};

/// Mean spacing a = √(4π/N) of N evenly spread points on the unit sphere.
pub fn mean_spacing(n: usize) -> f64 {
    (4.0 * std::f64::consts::PI / n as f64).sqrt()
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

    pub(super) fn new_f64(points: &[DVec3], cell: f64) -> Self {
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

    pub(super) fn for_each_near_f64(&self, p: DVec3, mut f: impl FnMut(u32)) {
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
