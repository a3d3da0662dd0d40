//! The arithmetic every merge shares (METHOD.md, "The cut merge"): a node's value is
//!
//! ```text
//!     value = Π_g ( Σ_{k ∈ g} w_k · v_k )
//! ```
//!
//! over the groups g of [`MergeOp`] (a product is one input per group with weight 1, the
//! trilinear interpolation of 8 VCF cuts one group of 8). [`Combiner`] keeps the current
//! values and refreshes only the sums of groups whose inputs moved; [`MergedCut`] is the
//! result, level-order indices and values in leaf order.

use super::{MAX_GROUPS, MAX_INPUTS};
use crate::tree::{index_first_leaf, index_height};

/// How the inputs of a merge combine: Π over groups of the weighted sum of the group's
/// inputs. Inputs are ordered by group.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MergeOp {
    weights: Vec<f32>,
    pub(super) group_ends: Vec<u32>,
    pub(super) zero_skip: bool,
    pub(super) drop_zeros: bool,
}

impl MergeOp {
    /// An empty operation; add groups with [`MergeOp::push_group`].
    pub fn new() -> Self {
        Self::default()
    }

    /// The product of `k` cuts.
    pub fn product(k: usize) -> Self {
        let mut op = Self::new();
        for _ in 0..k {
            op.push_group(&[1.0]);
        }
        op
    }

    /// The weighted sum of cuts.
    pub fn weighted_sum(weights: &[f32]) -> Self {
        let mut op = Self::new();
        op.push_group(weights);
        op
    }

    /// Removes every group, keeping the buffers and flags.
    pub fn clear(&mut self) {
        self.weights.clear();
        self.group_ends.clear();
    }

    /// Appends a group of inputs with these weights. An operation may hold any number;
    /// one traversal takes at most [`MAX_INPUTS`] inputs in [`MAX_GROUPS`] groups, and
    /// [`super::StagedMerge`] merges larger ones in stages.
    pub fn push_group(&mut self, weights: &[f32]) {
        assert!(!weights.is_empty(), "a group has at least one input");
        assert!(
            weights.len() <= MAX_INPUTS,
            "a group has at most {MAX_INPUTS} inputs"
        );
        self.weights.extend_from_slice(weights);
        self.group_ends.push(self.weights.len() as u32);
    }

    /// Whether one traversal takes this operation (at most [`MAX_INPUTS`] inputs in
    /// [`MAX_GROUPS`] groups).
    pub fn fits_one_traversal(&self) -> bool {
        self.weights.len() <= MAX_INPUTS && self.group_ends.len() <= MAX_GROUPS
    }

    /// Skip the spans where input 0 (which must form a group of its own) is zero.
    pub fn with_zero_skip(mut self, on: bool) -> Self {
        self.zero_skip = on;
        self
    }

    /// Leave nodes whose combined value is 0 out of the result (it then no longer
    /// covers every leaf, but shades the same).
    pub fn with_drop_zeros(mut self, on: bool) -> Self {
        self.drop_zeros = on;
        self
    }

    /// Sets zero skip.
    pub fn set_zero_skip(&mut self, on: bool) {
        self.zero_skip = on;
    }

    /// Sets whether zero nodes are dropped.
    pub fn set_drop_zeros(&mut self, on: bool) {
        self.drop_zeros = on;
    }

    /// Number of inputs.
    pub fn inputs(&self) -> usize {
        self.weights.len()
    }

    /// Number of groups.
    pub fn groups(&self) -> usize {
        self.group_ends.len()
    }

    /// Number of inputs in each group.
    pub fn group_sizes(&self) -> Vec<usize> {
        let mut prev = 0;
        self.group_ends
            .iter()
            .map(|&e| {
                let s = e as usize - prev;
                prev = e as usize;
                s
            })
            .collect()
    }

    /// Weight of each input.
    pub fn weights(&self) -> &[f32] {
        &self.weights
    }

    pub(super) fn check(&self, inputs: usize) {
        assert_eq!(inputs, self.weights.len(), "one weight per input");
        assert!(inputs > 0, "a merge needs an input");
        assert!(
            self.fits_one_traversal(),
            "one traversal takes at most {MAX_INPUTS} inputs in {MAX_GROUPS} groups (StagedMerge takes any number)"
        );
        if self.zero_skip {
            assert_eq!(
                self.group_ends[0], 1,
                "zero skip needs input 0 alone in group 0"
            );
        }
    }
}

/// The result of a merge: level-order indices and values, in leaf order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MergedCut {
    /// Level-order index of each node.
    pub indices: Vec<u32>,
    /// Value of each node.
    pub values: Vec<f32>,
}

impl MergedCut {
    /// Empties the result, keeping the buffers.
    pub fn clear(&mut self) {
        self.indices.clear();
        self.values.clear();
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.indices.len()
    }

    /// Whether there are no nodes.
    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    /// Appends node `index` unless its value is 0. Written without a branch on the
    /// value: the node is pushed, then dropped again when it is 0, since SVC values
    /// alternate between 0 and nonzero too irregularly for a branch to be predicted
    /// (BENCHMARKS §27); the truncation's own test never fires.
    #[inline]
    pub fn push_nonzero(&mut self, index: u32, value: f32) {
        self.indices.push(index);
        self.values.push(value);
        let keep = self.values.len() - usize::from(value == 0.0);
        self.indices.truncate(keep);
        self.values.truncate(keep);
    }

    #[inline(always)]
    pub(super) fn push(&mut self, index: u32, value: f32) {
        self.indices.push(index);
        self.values.push(value);
    }

    /// The function at every leaf; leaves no node covers are 0.
    pub fn expand(&self, big_h: u32) -> Vec<f32> {
        let mut out = vec![0.0; 1usize << big_h];
        for (&i, &v) in self.indices.iter().zip(&self.values) {
            let (h, s) = (index_height(big_h, i), index_first_leaf(big_h, i) as usize);
            out[s..s + (1usize << h)].fill(v);
        }
        out
    }

    /// As a [`crate::cut::Cut`], checking that the nodes tile the leaves.
    pub fn to_cut(&self, big_h: u32) -> Result<crate::cut::Cut, crate::error::CoreError> {
        crate::cut::Cut::from_indices(big_h, &self.indices, &self.values)
    }
}

/// The arithmetic of a merge, shared by all three traversals: current values, weights,
/// and the weighted sum of each group, refreshed only for groups whose inputs moved.
#[derive(Clone, Debug)]
pub struct Combiner<const K: usize> {
    pub(super) v: [f32; K],
    pub(super) w: [f32; K],
    group_of: [u8; K],
    group_start: [u8; MAX_GROUPS + 1],
    groups: usize,
    sums: [f32; MAX_GROUPS],
    dirty: u32,
}

impl<const K: usize> Combiner<K> {
    pub(super) fn new(op: &MergeOp) -> Self {
        let mut c = Self {
            v: [0.0; K],
            w: [0.0; K],
            group_of: [0; K],
            group_start: [0; MAX_GROUPS + 1],
            groups: op.group_ends.len(),
            sums: [0.0; MAX_GROUPS],
            dirty: 0,
        };
        let mut g = 0;
        for k in 0..op.weights.len() {
            while k >= op.group_ends[g] as usize {
                g += 1;
            }
            c.w[k] = op.weights[k];
            c.group_of[k] = g as u8;
        }
        for (g, &e) in op.group_ends.iter().enumerate() {
            c.group_start[g + 1] = e as u8;
        }
        c
    }

    #[inline(always)]
    pub(super) fn set(&mut self, k: usize, value: f32) {
        self.v[k] = value;
        self.dirty |= 1 << self.group_of[k];
    }

    #[inline(always)]
    pub(super) fn refresh(&mut self) {
        while self.dirty != 0 {
            let g = self.dirty.trailing_zeros() as usize;
            self.dirty &= self.dirty - 1;
            let mut s = 0.0f32;
            for k in self.group_start[g] as usize..self.group_start[g + 1] as usize {
                s += self.w[k] * self.v[k];
            }
            self.sums[g] = s;
        }
    }

    #[inline(always)]
    pub(super) fn product(&self) -> f32 {
        let mut p = 1.0f32;
        for g in 0..self.groups {
            p *= self.sums[g];
        }
        p
    }

    /// (Σ of f's group without f, Π of the other groups), for runs of input f.
    #[inline(always)]
    pub(super) fn run_terms(&self, f: usize) -> (f32, f32) {
        let g = self.group_of[f] as usize;
        let mut a = 0.0f32;
        for k in self.group_start[g] as usize..self.group_start[g + 1] as usize {
            if k != f {
                a += self.w[k] * self.v[k];
            }
        }
        let mut b = 1.0f32;
        for (j, s) in self.sums[..self.groups].iter().enumerate() {
            if j != g {
                b *= *s;
            }
        }
        (a, b)
    }
}
