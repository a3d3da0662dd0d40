//! The energy-preserving projection of an environment map onto the N leaves (METHOD.md,
//! "Rendering", step 1; see [`crate::light`], "Projection"): l_k = ∫_{cell_k} L(ω) dω
//! over the leaf's spherical Voronoi cell, by s × s sub-texels assigned whole to their
//! nearest leaf, precomputed as runs along each sub-row so that a rotation is a cyclic
//! shift and the projection a sum over runs of per-row prefix sums.

use glam::Vec3;
use rayon::prelude::*;

use super::env_map::{EnvMap, spherical_direction};
use super::tree::LightTree;
use crate::error::CoreError;
use crate::sphere::NearestDirection;
use crate::tree::DirectionTree;

/// One run of sub-texels assigned to a leaf: sub-columns [start, next run's start).
#[derive(Clone, Copy, Debug)]
struct Run {
    start: u32,
    leaf: u32,
}

/// One texel row read twice over (a full turn and more), with its prefix sums.
#[derive(Clone, Debug)]
struct RowSums {
    /// t[c]: texel c mod w.
    texel: Vec<[f64; 3]>,
    /// Q[c] = Σ_{c' < c} t[c'].
    prefix: Vec<[f64; 3]>,
}

impl RowSums {
    fn new(len: usize) -> Self {
        Self {
            texel: vec![[0.0; 3]; len],
            prefix: vec![[0.0; 3]; len + 1],
        }
    }

    /// Reads texel row `tr` of `map` twice over (the buffers hold two of its rows).
    fn fill(&mut self, map: &EnvMap, tr: usize) {
        let w = map.width();
        debug_assert_eq!(self.texel.len(), 2 * w);
        // The running sum stays in registers: read back from the array, each add
        // waited for the store before it.
        let mut sum = [0.0f64; 3];
        for c in 0..self.texel.len() {
            let t = map.texel(tr, if c < w { c } else { c - w });
            let t = [t[0] as f64, t[1] as f64, t[2] as f64];
            self.texel[c] = t;
            for k in 0..3 {
                sum[k] += t[k];
            }
            self.prefix[c + 1] = sum;
        }
    }

    /// The sum over sub-columns [0, j) with `sub` sub-columns per texel.
    #[inline]
    fn upto(&self, j: usize, sub: SubColumns) -> [f64; 3] {
        let (c, r) = sub.split(j);
        let (q, s) = (self.prefix[c], sub.count as f64);
        if r == 0 {
            // Also the end of the row, where texel c does not exist.
            return q.map(|v| v * s);
        }
        let (t, r) = (self.texel[c], r as f64);
        std::array::from_fn(|k| q[k] * s + r * t[k])
    }
}

/// Sub-columns per texel column, split by a shift where a power of two (the default):
/// two divisions per run were a third of the projection's time.
#[derive(Clone, Copy, Debug)]
struct SubColumns {
    count: usize,
    log2: Option<u32>,
}

impl SubColumns {
    fn new(count: usize) -> Self {
        let log2 = count.is_power_of_two().then(|| count.trailing_zeros());
        Self { count, log2 }
    }

    /// Sub-column j as (texel column, sub-column within it).
    #[inline]
    fn split(self, j: usize) -> (usize, usize) {
        match self.log2 {
            Some(b) => (j >> b, j & (self.count - 1)),
            None => (j / self.count, j % self.count),
        }
    }
}

/// The precomputed assignment of a W × H map's sub-texels to the leaves of a direction
/// tree (see the module docs).
#[derive(Clone, Debug)]
pub struct EnvProjector {
    width: usize,
    height: usize,
    sub: usize,
    big_h: u32,
    runs: Vec<Run>,
    row_start: Vec<u32>,
    band: Vec<f64>,
    leaf_dirs: Vec<Vec3>,
}

impl EnvProjector {
    /// Default sub-texels per texel edge.
    pub const DEFAULT_SUBSAMPLES: usize = 4;

    /// The assignment for maps of `width` × `height` with `sub` × `sub` sub-texels.
    pub fn new(
        tree: &DirectionTree,
        width: usize,
        height: usize,
        sub: usize,
    ) -> Result<Self, CoreError> {
        if width < 2 || height < 1 || !(1..=16).contains(&sub) {
            return Err(CoreError::InvalidEnvironment(format!(
                "cannot project a {width} × {height} map with {sub} subsamples"
            )));
        }
        let nearest = NearestDirection::new(tree.leaf_dirs());
        let (sw, sh) = (width * sub, height * sub);
        let rows: Vec<Vec<Run>> = (0..sh)
            .into_par_iter()
            .map(|r| {
                let theta = std::f32::consts::PI * (r as f32 + 0.5) / sh as f32;
                let mut runs: Vec<Run> = Vec::new();
                for c in 0..sw {
                    let phi = std::f32::consts::TAU * (c as f32 + 0.5) / sw as f32;
                    let leaf = nearest.nearest(spherical_direction(theta, phi));
                    if runs.last().is_none_or(|l| l.leaf != leaf) {
                        runs.push(Run {
                            start: c as u32,
                            leaf,
                        });
                    }
                }
                runs
            })
            .collect();
        let mut row_start = Vec::with_capacity(sh + 1);
        let mut all = Vec::new();
        for r in rows {
            row_start.push(all.len() as u32);
            all.extend(r);
        }
        row_start.push(all.len() as u32);
        let band = (0..sh)
            .map(|r| {
                let (t0, t1) = (
                    std::f64::consts::PI * r as f64 / sh as f64,
                    std::f64::consts::PI * (r + 1) as f64 / sh as f64,
                );
                std::f64::consts::TAU / sw as f64 * (t0.cos() - t1.cos())
            })
            .collect();
        Ok(Self {
            width,
            height,
            sub,
            big_h: tree.height(),
            runs: all,
            row_start,
            band,
            leaf_dirs: tree.leaf_dirs().to_vec(),
        })
    }

    /// The rotation step: rotations are rounded to whole multiples of it (radians).
    pub fn rotation_step(&self) -> f32 {
        std::f32::consts::TAU / (self.width * self.sub) as f32
    }

    /// Projects `map` (of this projector's size) rotated by `rotation` radians about
    /// +Y, right-handed (the module docs of [`crate::light`]): the light tree.
    pub fn project(&self, map: &EnvMap, rotation: f32) -> Result<LightTree, CoreError> {
        if map.width() != self.width || map.height() != self.height {
            return Err(CoreError::InvalidEnvironment(format!(
                "projector is for {} × {} maps, map is {} × {}",
                self.width,
                self.height,
                map.width(),
                map.height()
            )));
        }
        let n = 1usize << self.big_h;
        let sw = (self.width * self.sub) as i64;
        // A right-handed turn by ψ moves content from azimuth φ to φ − ψ: the rows
        // shift by −ψ in the direction of growing φ.
        let shift = ((-rotation / self.rotation_step()).round() as i64).rem_euclid(sw);
        let (w, sub) = (self.width, self.sub);
        let cols = SubColumns::new(sub);
        // Per texel row, the prefix sums over two turns of texels, so that any shifted
        // run is one difference. A run's ends fall inside texels:
        // sub-column j = c·sub + r shows texel c, so the sum over sub-columns [0, j) is
        // sub·Q[c] + r·t[c] with Q the texels' prefix sums. (One add per texel rather
        // than one per sub-texel: the chain of adds was the projection's cost.)
        // A few long runs of rows per thread: each fold keeps an accumulator of all N
        // leaves (768 KiB at N = 2^15), which the reduce then adds up.
        let rows_per_task = self
            .height
            .div_ceil(2 * rayon::current_num_threads())
            .max(1);
        let leaves = (0..self.height)
            .into_par_iter()
            .with_min_len(rows_per_task)
            .fold(
                // The row buffers (over 128 KiB together, so a fresh allocation would be
                // a fresh mapping of zeroed pages) are kept from row to row: every entry
                // but the first prefix (0) is rewritten for each row.
                || {
                    let row = RowSums::new(2 * w);
                    (vec![[0.0f64; 3]; n], row)
                },
                |(mut acc, mut row), tr| {
                    row.fill(map, tr);
                    for sr in tr * sub..(tr + 1) * sub {
                        let (a, b) = (self.row_start[sr] as usize, self.row_start[sr + 1] as usize);
                        let band = self.band[sr];
                        for ri in a..b {
                            let run = self.runs[ri];
                            let end = if ri + 1 < b {
                                self.runs[ri + 1].start as i64
                            } else {
                                sw
                            };
                            // World sub-column j shows map sub-column j − shift.
                            // (run.start − shift) mod sw, both in [0, sw).
                            let s0 = run.start as i64 - shift;
                            let s0 = if s0 < 0 { s0 + sw } else { s0 } as usize;
                            let len = (end - run.start as i64) as usize;
                            let (hi, lo) = (row.upto(s0 + len, cols), row.upto(s0, cols));
                            let acc_leaf = &mut acc[run.leaf as usize];
                            for k in 0..3 {
                                acc_leaf[k] += (hi[k] - lo[k]) * band;
                            }
                        }
                    }
                    (acc, row)
                },
            )
            .map(|(acc, _)| acc)
            .reduce(
                || vec![[0.0f64; 3]; n],
                |mut a, b| {
                    for (x, y) in a.iter_mut().zip(&b) {
                        for k in 0..3 {
                            x[k] += y[k];
                        }
                    }
                    a
                },
            );
        Ok(LightTree::from_leaves(self.big_h, &leaves, &self.leaf_dirs))
    }
}
