//! The direction tree: a complete binary tree over the N sample directions
//! (METHOD.md, "The direction tree").
//!
//! Every leaf is one direction; all leaves sit at height 0 and the root at height
//! H = log2 N. The tree is implicit: the node of height h whose first leaf is at offset
//! s (0-based, in leaf order, a multiple of 2^h) has the level-order index
//!
//! ```text
//!     index(h, s) = 2^(H−h) − 1 + s / 2^h          (root = 0)
//! ```
//!
//! so node i has children 2i + 1 and 2i + 2 and the leaves are the indices
//! N − 1 ..= 2N − 2. Conversely, for an index i, h = H − ⌊log2(i + 1)⌋ and
//! s = (i + 1 − 2^(H−h)) · 2^h.
//!
//! Each node stores its normalised mean direction ω_k (the sum of its leaves' directions,
//! normalised), its solid angle Ω_k = 2^h · 4π/N (every leaf stands for 4π/N steradians,
//! as METHOD.md says) and a bounding cone (axis ω_k, half-angle the largest angle from
//! ω_k to one of its leaves) used to cull ray casting.
//!
//! # Leaf ordering (choice)
//!
//! How leaves are ordered decides how compact cuts are, because a cut can only merge
//! siblings. [`LeafOrdering`] offers:
//!
//! - [`LeafOrdering::MedianSplit`] (default): split the point set at the median of its
//!   widest bounding-box extent, recursively; both halves have exactly 2^(h−1) points,
//!   so every node is a compact, roughly round patch of the sphere.
//! - [`LeafOrdering::Hilbert`]: sort by the index along a Hilbert curve over the
//!   octahedral map of the sphere. Consecutive leaves are close, but curve segments that
//!   form a node can be long and thin, and the map's folds split patches.
//!
//! `docs/BENCHMARKS.md` compares the cut sizes both give; median split gives the smaller
//! cuts, hence the default.

use glam::{DVec3, Vec3};
use rayon::prelude::*;

use crate::error::CoreError;
use crate::gnomonic::Gnomonic;

/// How the leaves of the direction tree are ordered.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum LeafOrdering {
    /// Recursive balanced median splits along the widest extent.
    #[default]
    MedianSplit,
    /// Hilbert curve over the octahedral map.
    Hilbert,
}

viscut_choice::choices! {
    LeafOrdering, "leaf ordering", CoreError, CoreError::InvalidParameter;
    MedianSplit => "median-split" | "median",
    Hilbert => "hilbert",
}

viscut_choice::codes! { LeafOrdering: u32; MedianSplit = 0, Hilbert = 1 }

/// Level-order index of the node of height `h` whose first leaf is `s`, in a tree of
/// height `big_h`.
#[inline(always)]
pub fn node_index(big_h: u32, h: u32, s: u32) -> u32 {
    (1u32 << (big_h - h)) - 1 + (s >> h)
}

/// Height of the node with level-order index `i` in a tree of height `big_h`.
#[inline(always)]
pub fn index_height(big_h: u32, i: u32) -> u32 {
    big_h - (31 - (i + 1).leading_zeros())
}

/// First leaf of the node with level-order index `i` in a tree of height `big_h`.
#[inline(always)]
pub fn index_first_leaf(big_h: u32, i: u32) -> u32 {
    let depth = 31 - (i + 1).leading_zeros();
    ((i + 1) - (1u32 << depth)) << (big_h - depth)
}

/// The complete binary tree over the sample directions.
///
/// Typical use: build it once from the generated directions with
/// [`DirectionTree::build`], then address nodes by level-order index.
///
/// Complexity: building is O(N log N) (median splits and exact cones).
#[derive(Clone, Debug)]
pub struct DirectionTree {
    height: u32,
    ordering: LeafOrdering,
    leaf_dirs: Vec<Vec3>,
    leaf_source: Vec<u32>,
    node_dirs: Vec<Vec3>,
    node_cone_cos: Vec<f32>,
    node_cone_sin: Vec<f32>,
    node_cone_bounds: Vec<[f32; 4]>,
    gnomonic: Gnomonic,
}

impl DirectionTree {
    /// Builds the tree over `dirs` (N = 2^H unit vectors) with the given ordering.
    pub fn build(dirs: &[Vec3], ordering: LeafOrdering) -> Result<Self, CoreError> {
        let n = dirs.len();
        if n < 2 || !n.is_power_of_two() || n > 1 << 16 {
            return Err(CoreError::InvalidParameter(format!(
                "the direction tree needs 2^k directions (k = 1..=16), got {n}"
            )));
        }
        if dirs
            .iter()
            .any(|d| !d.is_finite() || (d.length() - 1.0).abs() > 1e-3)
        {
            return Err(CoreError::InvalidParameter(
                "directions must be finite unit vectors".into(),
            ));
        }
        let height = n.trailing_zeros();
        let mut order: Vec<u32> = (0..n as u32).collect();
        match ordering {
            LeafOrdering::MedianSplit => median_split(dirs, &mut order),
            LeafOrdering::Hilbert => {
                order.sort_by_key(|&i| (hilbert_key(dirs[i as usize]), i));
            }
        }
        let leaf_dirs: Vec<Vec3> = order.iter().map(|&i| dirs[i as usize]).collect();
        let total = 2 * n - 1;
        // Sums of leaf directions, bottom-up, in f64.
        let mut sums = vec![DVec3::ZERO; total];
        for (s, d) in leaf_dirs.iter().enumerate() {
            sums[n - 1 + s] = d.as_dvec3();
        }
        for i in (0..n - 1).rev() {
            sums[i] = sums[2 * i + 1] + sums[2 * i + 2];
        }
        let node_dirs: Vec<Vec3> = sums
            .iter()
            .map(|s| {
                if s.length() > 1e-9 {
                    s.normalize().as_vec3()
                } else {
                    Vec3::Y
                }
            })
            .collect();
        // Exact cones: the smallest cos(angle) from the axis to a leaf of the node.
        let node_cone_cos: Vec<f32> = (0..total as u32)
            .into_par_iter()
            .map(|i| {
                let h = index_height(height, i);
                let s = index_first_leaf(height, i) as usize;
                let axis = node_dirs[i as usize];
                let min = leaf_dirs[s..s + (1usize << h)]
                    .iter()
                    .map(|d| axis.dot(*d))
                    .fold(1.0f32, f32::min);
                // Widen by a hair so that float rounding never excludes a leaf.
                (min - 1e-6).max(-1.0)
            })
            .collect();
        let node_cone_sin: Vec<f32> = node_cone_cos
            .iter()
            .map(|c| (1.0 - c * c).max(0.0).sqrt())
            .collect();
        let node_cone_bounds = cone_bounds(&node_dirs, &node_cone_cos, &node_cone_sin);
        let gnomonic = Gnomonic::new(&leaf_dirs);
        Ok(Self {
            height,
            ordering,
            leaf_dirs,
            leaf_source: order,
            node_dirs,
            node_cone_cos,
            node_cone_sin,
            node_cone_bounds,
            gnomonic,
        })
    }

    /// The leaves' gnomonic projections onto a horizontal plane and the nodes' boxes
    /// around them ([`crate::gnomonic`]).
    pub fn gnomonic(&self) -> &Gnomonic {
        &self.gnomonic
    }

    /// Height H of the root (log2 N).
    #[inline]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Number of leaves N.
    #[inline]
    pub fn leaf_count(&self) -> usize {
        1usize << self.height
    }

    /// Number of nodes 2N − 1.
    #[inline]
    pub fn node_count(&self) -> usize {
        2 * self.leaf_count() - 1
    }

    /// The leaf ordering used.
    pub fn ordering(&self) -> LeafOrdering {
        self.ordering
    }

    /// Leaf directions in leaf order.
    pub fn leaf_dirs(&self) -> &[Vec3] {
        &self.leaf_dirs
    }

    /// For each leaf (in leaf order), the index of its direction in the generated set.
    pub fn leaf_source(&self) -> &[u32] {
        &self.leaf_source
    }

    /// Normalised mean directions of all nodes, by level-order index.
    pub fn node_dirs(&self) -> &[Vec3] {
        &self.node_dirs
    }

    /// Each node's axis and the bound a classifier compares a plane's distance with, in
    /// one record (one cache line's access per node where three arrays cost three):
    /// [a.x, a.y, a.z, sin β + 10⁻⁶], and ∞ for the bound of a cone wider than a
    /// hemisphere (cos β ≤ 0), which no plane can leave wholly on one side.
    pub fn node_cone_bounds(&self) -> &[[f32; 4]] {
        &self.node_cone_bounds
    }

    /// Cosines of the bounding-cone half-angles of all nodes, by level-order index.
    pub fn node_cone_cos(&self) -> &[f32] {
        &self.node_cone_cos
    }

    /// Sines of the bounding-cone half-angles of all nodes, by level-order index.
    pub fn node_cone_sin(&self) -> &[f32] {
        &self.node_cone_sin
    }

    /// Level-order index of node (h, s).
    #[inline]
    pub fn index(&self, h: u32, s: u32) -> u32 {
        node_index(self.height, h, s)
    }

    /// Solid angle of a node of height h: 2^h · 4π/N.
    #[inline]
    pub fn solid_angle(&self, h: u32) -> f32 {
        (4.0 * std::f32::consts::PI) * ((1u64 << h) as f32 / self.leaf_count() as f32)
    }

    /// Checks every invariant of the tree; tests call it after building.
    pub fn validate(&self) -> Result<(), CoreError> {
        let n = self.leaf_count();
        let bad = |m: String| Err(CoreError::InvalidTree(m));
        if self.leaf_dirs.len() != n
            || self.node_dirs.len() != 2 * n - 1
            || self.node_cone_cos.len() != 2 * n - 1
        {
            return bad("array lengths do not match 2^H".into());
        }
        let mut seen = vec![false; n];
        for &i in &self.leaf_source {
            if i as usize >= n || std::mem::replace(&mut seen[i as usize], true) {
                return bad("leaf order is not a permutation".into());
            }
        }
        for h in 0..=self.height {
            for s in (0..n as u32).step_by(1 << h) {
                let i = self.index(h, s);
                if index_height(self.height, i) != h || index_first_leaf(self.height, i) != s {
                    return bad(format!("index({h}, {s}) = {i} does not invert"));
                }
                if h > 0 && (2 * i + 1 != self.index(h - 1, s)) {
                    return bad(format!("children of {i} are not 2i+1, 2i+2"));
                }
                let axis = self.node_dirs[i as usize];
                if (axis.length() - 1.0).abs() > 1e-4 {
                    return bad(format!("node {i} mean direction is not unit"));
                }
                let c = self.node_cone_cos[i as usize];
                let leaves = &self.leaf_dirs[s as usize..(s as usize + (1usize << h))];
                if leaves.iter().any(|d| axis.dot(*d) < c) {
                    return bad(format!("node {i} cone misses one of its leaves"));
                }
            }
        }
        for (s, d) in self.leaf_dirs.iter().enumerate() {
            if self.node_dirs[n - 1 + s].dot(*d) < 1.0 - 1e-6 {
                return bad(format!("leaf {s} direction differs from its node"));
            }
        }
        Ok(())
    }

    /// Mean angular radius (radians) of the nodes at height h: a measure of how compact
    /// the ordering makes them.
    pub fn mean_cone_angle(&self, h: u32) -> f64 {
        let first = self.index(h, 0) as usize;
        let count = self.leaf_count() >> h;
        self.node_cone_cos[first..first + count]
            .iter()
            .map(|c| (*c as f64).clamp(-1.0, 1.0).acos())
            .sum::<f64>()
            / count as f64
    }
}

/// [`DirectionTree::node_cone_bounds`] from the axes and cones.
fn cone_bounds(dirs: &[Vec3], cos: &[f32], sin: &[f32]) -> Vec<[f32; 4]> {
    dirs.iter()
        .zip(cos.iter().zip(sin))
        .map(|(a, (&c, &s))| {
            let bound = if c <= 0.0 { f32::INFINITY } else { s + 1e-6 };
            [a.x, a.y, a.z, bound]
        })
        .collect()
}

/// Recursive balanced median split along the widest extent of the bounding box.
fn median_split(dirs: &[Vec3], order: &mut [u32]) {
    if order.len() <= 1 {
        return;
    }
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for &i in order.iter() {
        lo = lo.min(dirs[i as usize]);
        hi = hi.max(dirs[i as usize]);
    }
    let ext = hi - lo;
    let axis = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let mid = order.len() / 2;
    order.select_nth_unstable_by(mid, |&a, &b| {
        dirs[a as usize][axis]
            .total_cmp(&dirs[b as usize][axis])
            .then(a.cmp(&b))
    });
    let (left, right) = order.split_at_mut(mid);
    if left.len() > 2048 {
        rayon::join(|| median_split(dirs, left), || median_split(dirs, right));
    } else {
        median_split(dirs, left);
        median_split(dirs, right);
    }
}

/// Index along a Hilbert curve (2^16 × 2^16) of the octahedral map of `d`.
fn hilbert_key(d: Vec3) -> u64 {
    // Octahedral map (Y up): project onto |x| + |y| + |z| = 1, fold the lower half.
    let l1 = d.x.abs() + d.y.abs() + d.z.abs();
    let (mut u, mut v) = (d.x / l1, d.z / l1);
    if d.y < 0.0 {
        let (ou, ov) = (u, v);
        u = (1.0 - ov.abs()) * ou.signum();
        v = (1.0 - ou.abs()) * ov.signum();
    }
    let side = 1u32 << 16;
    let to = |t: f32| (((t + 1.0) * 0.5 * side as f32) as u32).min(side - 1);
    hilbert_d(side, to(u), to(v))
}

/// Hilbert curve distance of cell (x, y) in a `side` × `side` grid (side a power of 2).
fn hilbert_d(side: u32, mut x: u32, mut y: u32) -> u64 {
    let mut d = 0u64;
    let mut s = side / 2;
    while s > 0 {
        let rx = u32::from(x & s > 0);
        let ry = u32::from(y & s > 0);
        d += s as u64 * s as u64 * ((3 * rx) ^ ry) as u64;
        if ry == 0 {
            if rx == 1 {
                x = side - 1 - x;
                y = side - 1 - y;
            }
            std::mem::swap(&mut x, &mut y);
        }
        s /= 2;
    }
    d
}

/// Generates the directions and builds the tree over them: what precomputation and
/// rendering share. Deterministic, about a second at N = 65,536.
pub fn build_direction_tree(
    params: &crate::sphere::RepulsionParams,
    ordering: LeafOrdering,
) -> Result<DirectionTree, CoreError> {
    let dirs = crate::sphere::generate_directions(params)?;
    DirectionTree::build(&dirs, ordering)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sphere::{RepulsionParams, generate_directions};

    fn dirs(k: u32) -> Vec<Vec3> {
        generate_directions(&RepulsionParams {
            log2_n: k,
            iterations: 20,
            ..Default::default()
        })
        .unwrap()
    }

    #[test]
    fn index_formula_matches_method() {
        // METHOD.md: index(h, s) = 2^(H−h) − 1 + s/2^h, root = 0.
        assert_eq!(node_index(15, 15, 0), 0);
        assert_eq!(node_index(15, 14, 0), 1);
        assert_eq!(node_index(15, 14, 1 << 14), 2);
        assert_eq!(node_index(15, 0, 0), (1 << 15) - 1);
        assert_eq!(node_index(15, 0, (1 << 15) - 1), (1 << 16) - 2);
        for i in 0..(1u32 << 11) - 1 {
            let (h, s) = (index_height(10, i), index_first_leaf(10, i));
            assert_eq!(node_index(10, h, s), i);
        }
    }

    #[test]
    fn both_orderings_validate() {
        let d = dirs(10);
        for ord in [LeafOrdering::MedianSplit, LeafOrdering::Hilbert] {
            let t = DirectionTree::build(&d, ord).unwrap();
            t.validate().unwrap();
            assert_eq!(t.leaf_count(), 1024);
        }
    }

    #[test]
    fn median_split_nodes_are_compact() {
        let d = dirs(12);
        let m = DirectionTree::build(&d, LeafOrdering::MedianSplit).unwrap();
        let h = DirectionTree::build(&d, LeafOrdering::Hilbert).unwrap();
        // A node of 64 leaves covers 64·4π/N; a round cap of that area has radius
        // acos(1 − 64·2/N) ≈ 0.25 rad. Median splits stay close to it.
        let ideal = (1.0 - 64.0 * 2.0 / 4096.0f64).acos();
        assert!(
            m.mean_cone_angle(6) < 1.6 * ideal,
            "{}",
            m.mean_cone_angle(6)
        );
        assert!(m.mean_cone_angle(6) <= h.mean_cone_angle(6) * 1.05);
    }

    #[test]
    fn rejects_bad_input() {
        assert!(DirectionTree::build(&[Vec3::X; 3], LeafOrdering::MedianSplit).is_err());
        assert!(DirectionTree::build(&[Vec3::ZERO; 4], LeafOrdering::MedianSplit).is_err());
    }
}
