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

/// What a node's light and direction are made from, summed over its leaves in f64.
#[derive(Clone, Copy, Debug, Default)]
struct NodeSums {
    /// Σ l (RGB).
    rgb: [f64; 3],
    /// Σ Y(l) ω.
    lit: glam::DVec3,
    /// Σ ω.
    mean: glam::DVec3,
    /// Σ Y(l).
    weight: f64,
}

impl NodeSums {
    fn leaf(l: [f64; 3], d: Vec3) -> Self {
        let y = (0.2126 * l[0] + 0.7152 * l[1] + 0.0722 * l[2]).max(0.0);
        let d = d.as_dvec3();
        Self {
            rgb: l,
            lit: d * y,
            mean: d,
            weight: y,
        }
    }

    fn plus(&self, b: &Self) -> Self {
        Self {
            rgb: std::array::from_fn(|k| self.rgb[k] + b.rgb[k]),
            lit: self.lit + b.lit,
            mean: self.mean + b.mean,
            weight: self.weight + b.weight,
        }
    }

    /// The light-weighted direction, or the mean one where the node has no light.
    fn direction(&self) -> Vec3 {
        let l = self.lit.length();
        if self.weight > 0.0 && l > 1e-6 * self.weight {
            (self.lit / l).as_vec3()
        } else {
            self.mean.normalize_or(glam::DVec3::Y).as_vec3()
        }
    }
}

impl LightTree {
    /// Builds the tree from leaf values (leaf order) and leaf directions, summing
    /// bottom-up in f64.
    pub fn from_leaves(big_h: u32, leaves: &[[f64; 3]], leaf_dirs: &[Vec3]) -> Self {
        let n = 1usize << big_h;
        assert_eq!(leaves.len(), n);
        assert_eq!(leaf_dirs.len(), n);
        let mut sums = vec![NodeSums::default(); 2 * n - 1];
        sums[n - 1..]
            .par_iter_mut()
            .zip(leaves.par_iter().zip(leaf_dirs))
            .for_each(|(s, (l, d))| *s = NodeSums::leaf(*l, *d));
        // Level by level from the leaves up: node i of level h sums nodes 2i + 1 and
        // 2i + 2, which lie in level h + 1 (the same additions, in the same order, as a
        // node at a time; the large levels in parallel).
        for h in (0..big_h as usize).rev() {
            let (upper, lower) = sums.split_at_mut((1 << (h + 1)) - 1);
            let level = &mut upper[(1 << h) - 1..];
            let children = &lower[..2 << h];
            let sum = |(s, c): (&mut NodeSums, &[NodeSums])| *s = c[0].plus(&c[1]);
            if level.len() >= 4096 {
                level
                    .par_iter_mut()
                    .zip(children.par_chunks(2))
                    .for_each(sum);
            } else {
                level.iter_mut().zip(children.chunks(2)).for_each(sum);
            }
        }
        // Each direction and lighting value depends on its own node's sums alone, so
        // computing them in parallel gives the same values.
        let (nodes, dirs) = sums
            .par_iter()
            .enumerate()
            .map(|(i, s)| {
                let dir = if i >= n - 1 {
                    leaf_dirs[i - (n - 1)]
                } else {
                    s.direction()
                };
                (s.rgb.map(|c| c as f32), dir)
            })
            .unzip();
        Self { big_h, nodes, dirs }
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
