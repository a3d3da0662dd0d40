//! The light tree (METHOD.md, "Rendering", step 1): leaves hold the lighting integrated
//! over their direction's cell, every inner node the sum of its two children (summed in
//! f64), so node k holds l_k = ∫_{Ω_k} L dω as equation (3) wants; nodes by level-order
//! index, with light-weighted node directions.

use glam::Vec3;
use rayon::prelude::*;

use super::env_map::Rgb;

/// Lighting integrated over every node's solid angle, by level-order index, with each
/// node's light-weighted mean direction.
///
/// # Node directions (choice)
///
/// Equation (3) evaluates f_r (and, for visibility-only SVCs, the cosine) at one
/// direction ω_k per node. METHOD.md's ω_k is the node's mean direction. The light tree
/// also keeps ω̂_k = normalise(Σ_leaves Y(l_leaf) ω_leaf), Y the luminance: the centroid of
/// the node's light. For a node whose light comes from one bright spot (a sun) ω̂_k is
/// that spot, so the sun is shaded where it is; in general the first-order error of a
/// one-point rule vanishes at the centroid. A leaf's ω̂ is its own direction, so a cut of
/// leaves still shades exactly like the reference. Nodes without light fall back to
/// their mean direction.
#[derive(Clone, Debug, PartialEq)]
pub struct LightTree {
    big_h: u32,
    nodes: Vec<Rgb>,
    dirs: Vec<Vec3>,
}

impl LightTree {
    /// Builds the tree from leaf values (leaf order) and leaf directions, summing
    /// bottom-up in f64.
    pub fn from_leaves(big_h: u32, leaves: &[[f64; 3]], leaf_dirs: &[Vec3]) -> Self {
        let n = 1usize << big_h;
        assert_eq!(leaves.len(), n);
        assert_eq!(leaf_dirs.len(), n);
        let mut sums = vec![[0.0f64; 3]; 2 * n - 1];
        let mut lit = vec![glam::DVec3::ZERO; 2 * n - 1];
        let mut mean = vec![glam::DVec3::ZERO; 2 * n - 1];
        let mut weight = vec![0.0f64; 2 * n - 1];
        for s in 0..n {
            let l = leaves[s];
            let y = (0.2126 * l[0] + 0.7152 * l[1] + 0.0722 * l[2]).max(0.0);
            let d = leaf_dirs[s].as_dvec3();
            sums[n - 1 + s] = l;
            lit[n - 1 + s] = d * y;
            mean[n - 1 + s] = d;
            weight[n - 1 + s] = y;
        }
        for i in (0..n - 1).rev() {
            let (a, b) = (2 * i + 1, 2 * i + 2);
            for k in 0..3 {
                sums[i][k] = sums[a][k] + sums[b][k];
            }
            lit[i] = lit[a] + lit[b];
            mean[i] = mean[a] + mean[b];
            weight[i] = weight[a] + weight[b];
        }
        // Each direction and lighting value depends on its own node's sums alone, so
        // computing them in parallel gives the same values.
        let dirs = (0..2 * n - 1)
            .into_par_iter()
            .map(|i| {
                if i >= n - 1 {
                    return leaf_dirs[i - (n - 1)];
                }
                let l = lit[i].length();
                if weight[i] > 0.0 && l > 1e-6 * weight[i] {
                    (lit[i] / l).as_vec3()
                } else {
                    mean[i].normalize_or(glam::DVec3::Y).as_vec3()
                }
            })
            .collect();
        Self {
            big_h,
            nodes: sums
                .par_iter()
                .map(|s| [s[0] as f32, s[1] as f32, s[2] as f32])
                .collect(),
            dirs,
        }
    }

    /// Light-weighted mean direction of every node, by level-order index.
    pub fn dirs(&self) -> &[Vec3] {
        &self.dirs
    }

    /// Height of the tree.
    pub fn height(&self) -> u32 {
        self.big_h
    }

    /// All nodes by level-order index.
    pub fn nodes(&self) -> &[Rgb] {
        &self.nodes
    }

    /// The node with level-order index `i`.
    #[inline(always)]
    pub fn get(&self, i: u32) -> Rgb {
        self.nodes[i as usize]
    }

    /// The leaves, in leaf order.
    pub fn leaves(&self) -> &[Rgb] {
        let n = 1usize << self.big_h;
        &self.nodes[n - 1..]
    }

    /// The total: the root.
    pub fn total(&self) -> Rgb {
        self.nodes[0]
    }

    /// Multiplies every node by `s` (the environment's intensity).
    pub fn scale(&mut self, s: f32) {
        for n in &mut self.nodes {
            for c in n.iter_mut() {
                *c *= s;
            }
        }
    }
}
