//! Merging cuts (METHOD.md, "The cut merge").
//!
//! K input cuts are combined into their common refinement: over every leaf, the lowest
//! of the input nodes that cover it. Every merge here computes, node by node,
//!
//! ```text
//!     value = Π_g ( Σ_{k ∈ g} w_k · v_k )
//! ```
//!
//! over groups g of inputs ([`MergeOp`]): a product of cuts is one input per group with
//! weight 1; the interpolation of the 8 VCF cuts around a point is one group with the
//! trilinear weights; shading multiplies a vertex's SVC (group 0, alone) with one
//! weighted group per occluding object and with any exact occluder cut (a group of one).
//! Each emitted node carries its level-order index 2^(H−h) − 1 + C/2^h, which is how the
//! shading step finds l_k and ω_k.
//!
//! # The counter merge (the paper's, [`counter_merge_literal`])
//!
//! A global counter C (the leaf offset reached) and a counter c_k per cut, all 0. The
//! current nodes of all cuts always overlap (they are nested), so the lowest of them,
//! height h_min, is the next result node: emit it, add 2^h_min to C and to every other
//! cut's counter, advance the cut(s) at h_min, and advance every cut k whose counter has
//! reached 2^h_k. No search is ever needed.
//!
//! **Zero skip**: when the SVC's current node (input 0) has value 0, the product is 0
//! over its whole span: C jumps past it and the other cuts move on by their counters,
//! emitting nothing.
//!
//! # Our counter merge ([`counter_merge`])
//!
//! The same algorithm with two changes that the counters make possible:
//!
//! 1. Counters are kept as absolute ends e_k = C − c_k + 2^h_k, so "c_k has reached
//!    2^h_k" is "C = e_k", and the counters of the cuts that do not advance need no
//!    update at all; h_min = log2(min_k e_k − C).
//! 2. **Runs**: when a single cut f is the finest and its node ends before any other
//!    cut's (e_f < e₂, the second-smallest end), every other cut stays where it is until
//!    C reaches e₂. Their contribution is then a constant, and the merge walks f's nodes
//!    alone: decode a height and a value, emit a node, without looking at the other K − 1
//!    cuts. SVCs are usually several times finer than VCF cuts, so most result nodes are
//!    emitted this way.
//!
//! # The overlap-search merge ([`overlap_merge`], the baseline of [2])
//!
//! Index-coded cuts. Each input's current node is decoded from its index to a leaf span
//! once, when the cut advances. A step finds the frontier (the latest start among the
//! current nodes), advances every cut whose node lies wholly before it, repeatedly, until
//! every node overlaps the frontier ("check overlap, advance, repeat"), emits the deepest
//! current node and advances the cut(s) holding it. Zero skip is the same search: the
//! SVC is advanced past its zero node and the search brings the others along.
//!
//! All three share [`Combiner`]'s arithmetic, so the comparison is of the traversal
//! alone; the literal and overlap merges give identical bits, ours agrees to rounding
//! (runs sum a group in another order).

use crate::cut::{HeightCutRef, IndexCutRef};
use crate::tree::{index_first_leaf, index_height, node_index};

/// Most inputs a merge takes.
pub const MAX_INPUTS: usize = 64;
/// Most groups a merge takes.
pub const MAX_GROUPS: usize = 32;

/// How the inputs of a merge combine: Π over groups of the weighted sum of the group's
/// inputs. Inputs are ordered by group.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MergeOp {
    weights: Vec<f32>,
    group_ends: Vec<u8>,
    zero_skip: bool,
    drop_zeros: bool,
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

    /// Appends a group of inputs with these weights.
    pub fn push_group(&mut self, weights: &[f32]) {
        assert!(!weights.is_empty(), "a group has at least one input");
        self.weights.extend_from_slice(weights);
        assert!(
            self.weights.len() <= MAX_INPUTS,
            "at most {MAX_INPUTS} inputs"
        );
        assert!(
            self.group_ends.len() < MAX_GROUPS,
            "at most {MAX_GROUPS} groups"
        );
        self.group_ends.push(self.weights.len() as u8);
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

    fn check(&self, inputs: usize) {
        assert_eq!(inputs, self.weights.len(), "one weight per input");
        assert!(inputs > 0, "a merge needs an input");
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

    #[inline(always)]
    fn push(&mut self, index: u32, value: f32) {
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
    v: [f32; K],
    w: [f32; K],
    group_of: [u8; K],
    group_start: [u8; MAX_GROUPS + 1],
    groups: usize,
    sums: [f32; MAX_GROUPS],
    dirty: u32,
}

impl<const K: usize> Combiner<K> {
    fn new(op: &MergeOp) -> Self {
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
            c.group_start[g + 1] = e;
        }
        c
    }

    #[inline(always)]
    fn set(&mut self, k: usize, value: f32) {
        self.v[k] = value;
        self.dirty |= 1 << self.group_of[k];
    }

    #[inline(always)]
    fn refresh(&mut self) {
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
    fn product(&self) -> f32 {
        let mut p = 1.0f32;
        for g in 0..self.groups {
            p *= self.sums[g];
        }
        p
    }

    /// (Σ of f's group without f, Π of the other groups), for runs of input f.
    #[inline(always)]
    fn run_terms(&self, f: usize) -> (f32, f32) {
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

macro_rules! dispatch {
    ($n:expr, $f:ident, $($arg:expr),*) => {
        match $n {
            0 => panic!("a merge needs an input"),
            1..=4 => $f::<4>($($arg),*),
            5..=8 => $f::<8>($($arg),*),
            9..=16 => $f::<16>($($arg),*),
            17..=24 => $f::<24>($($arg),*),
            25..=32 => $f::<32>($($arg),*),
            33..=MAX_INPUTS => $f::<MAX_INPUTS>($($arg),*),
            _ => panic!("at most {} inputs", MAX_INPUTS),
        }
    };
}

/// Our counter merge (counters as ends, runs, zero skip) over height-coded cuts into
/// `out` (cleared first). `inputs` must be valid cuts of a tree of height `big_h`.
///
/// Complexity: O(R·K) in the worst case for R result nodes; O(R) when one input is
/// finest, as SVCs are.
pub fn counter_merge(big_h: u32, inputs: &[HeightCutRef<'_>], op: &MergeOp, out: &mut MergedCut) {
    op.check(inputs.len());
    out.clear();
    dispatch!(inputs.len(), counter_impl, big_h, inputs, op, out)
}

#[inline(always)]
fn min_end<const K: usize>(end: &[u32; K]) -> u32 {
    let mut m = u32::MAX;
    for &e in end.iter() {
        m = m.min(e);
    }
    m
}

fn counter_impl<const K: usize>(
    big_h: u32,
    inputs: &[HeightCutRef<'_>],
    op: &MergeOp,
    out: &mut MergedCut,
) {
    let n_in = inputs.len();
    let n = 1u32 << big_h;
    let mut end = [u32::MAX; K];
    let mut pos = [0usize; K];
    let mut comb = Combiner::<K>::new(op);
    for k in 0..n_in {
        end[k] = 1u32 << inputs[k].height(0);
        comb.set(k, inputs[k].value(0));
    }
    comb.refresh();
    let mut c = 0u32;
    loop {
        if op.zero_skip && comb.v[0] == 0.0 {
            // The SVC is zero on [c, end[0]): jump past it.
            let e = end[0];
            if e == n {
                return;
            }
            for k in 1..n_in {
                if end[k] <= e {
                    let cut = &inputs[k];
                    let (mut p, mut ek) = (pos[k], end[k]);
                    while ek <= e {
                        p += 1;
                        ek += 1u32 << cut.height(p);
                    }
                    pos[k] = p;
                    end[k] = ek;
                    comb.set(k, cut.value(p));
                }
            }
            pos[0] += 1;
            end[0] = e + (1u32 << inputs[0].height(pos[0]));
            comb.set(0, inputs[0].value(pos[0]));
            comb.refresh();
            c = e;
            continue;
        }
        // Smallest and second-smallest end; how many inputs end at the smallest.
        let m = min_end(&end);
        let val = comb.product();
        let h = (m - c).trailing_zeros();
        if !(op.drop_zeros && val == 0.0) {
            out.push(node_index(big_h, h, c), val);
        }
        if m == n {
            return;
        }
        c = m;
        let mut ending = 0u64;
        let mut m2 = u32::MAX;
        for (k, &e) in end.iter().enumerate() {
            if e == m {
                ending |= 1 << k;
            } else {
                m2 = m2.min(e);
            }
        }
        if ending.count_ones() == 1 {
            // A run of the single finest input f until c reaches m2.
            let f = ending.trailing_zeros() as usize;
            let cut = &inputs[f];
            let (a, b) = comb.run_terms(f);
            let w = comb.w[f];
            let skip_zero = op.zero_skip && f == 0;
            let mut p = pos[f];
            loop {
                p += 1;
                let hp = cut.height(p);
                let v = cut.value(p);
                let ne = c + (1u32 << hp);
                if ne > m2 {
                    // f's next node is coarser than another cut's: hand back to the
                    // general step.
                    pos[f] = p;
                    end[f] = ne;
                    comb.set(f, v);
                    comb.refresh();
                    break;
                }
                // A zero SVC node inside the run is skipped on the spot: no other cut
                // has to move before c reaches m2.
                if !(skip_zero && v == 0.0) {
                    let val = (a + w * v) * b;
                    if !(op.drop_zeros && val == 0.0) {
                        out.push(node_index(big_h, hp, c), val);
                    }
                }
                c = ne;
                if c == n {
                    return;
                }
                if ne == m2 {
                    // Others end here too: advance them all in the general way.
                    pos[f] = p;
                    end[f] = ne;
                    comb.set(f, v);
                    advance_ending(inputs, &mut end, &mut pos, &mut comb, c);
                    break;
                }
            }
        } else {
            advance_ending(inputs, &mut end, &mut pos, &mut comb, c);
        }
    }
}

#[inline(always)]
fn advance_ending<const K: usize>(
    inputs: &[HeightCutRef<'_>],
    end: &mut [u32; K],
    pos: &mut [usize; K],
    comb: &mut Combiner<K>,
    c: u32,
) {
    for k in 0..inputs.len() {
        if end[k] == c {
            let p = pos[k] + 1;
            pos[k] = p;
            end[k] = c + (1u32 << inputs[k].height(p));
            comb.set(k, inputs[k].value(p));
        }
    }
    comb.refresh();
}

/// The paper's counter merge, step by step as METHOD.md writes it (per-cut counters),
/// over height-coded cuts into `out` (cleared first). The reference for the others.
pub fn counter_merge_literal(
    big_h: u32,
    inputs: &[HeightCutRef<'_>],
    op: &MergeOp,
    out: &mut MergedCut,
) {
    op.check(inputs.len());
    out.clear();
    dispatch!(inputs.len(), literal_impl, big_h, inputs, op, out)
}

fn literal_impl<const K: usize>(
    big_h: u32,
    inputs: &[HeightCutRef<'_>],
    op: &MergeOp,
    out: &mut MergedCut,
) {
    let n_in = inputs.len();
    let n = 1u32 << big_h;
    // 1. A global counter C and a counter c_k for every input cut, all 0.
    let mut big_c = 0u32;
    let mut cnt = [0u32; K];
    // 2. Take the first node of every cut.
    let mut pos = [0usize; K];
    let mut hk = [0u32; K];
    let mut comb = Combiner::<K>::new(op);
    for k in 0..n_in {
        hk[k] = inputs[k].height(0);
        comb.set(k, inputs[k].value(0));
    }
    comb.refresh();
    let advance = |k: usize, pos: &mut [usize; K], hk: &mut [u32; K], comb: &mut Combiner<K>| {
        pos[k] += 1;
        hk[k] = inputs[k].height(pos[k]);
        comb.set(k, inputs[k].value(pos[k]));
    };
    while big_c < n {
        if op.zero_skip && comb.v[0] == 0.0 {
            // Zero skip: jump C past the SVC node, move the others by their counters.
            let span = (1u32 << hk[0]) - cnt[0];
            big_c += span;
            if big_c == n {
                break;
            }
            for k in 1..n_in {
                let mut left = span;
                loop {
                    let rem = (1u32 << hk[k]) - cnt[k];
                    if rem <= left {
                        left -= rem;
                        cnt[k] = 0;
                        advance(k, &mut pos, &mut hk, &mut comb);
                        if left == 0 {
                            break;
                        }
                    } else {
                        cnt[k] += left;
                        break;
                    }
                }
            }
            cnt[0] = 0;
            advance(0, &mut pos, &mut hk, &mut comb);
            comb.refresh();
            continue;
        }
        // 3. Combine and emit a node of height h_min.
        let h_min = hk[..n_in].iter().copied().min().unwrap();
        let val = comb.product();
        if !(op.drop_zeros && val == 0.0) {
            out.push(node_index(big_h, h_min, big_c), val);
        }
        // 4. Advance the cut(s) at h_min; add 2^h_min to the other counters and to C.
        let step = 1u32 << h_min;
        big_c += step;
        if big_c == n {
            break;
        }
        for k in 0..n_in {
            if hk[k] == h_min {
                cnt[k] = 0;
                advance(k, &mut pos, &mut hk, &mut comb);
            } else {
                cnt[k] += step;
                // 5. A counter that has reached 2^h_k advances its cut.
                if cnt[k] >= 1u32 << hk[k] {
                    cnt[k] = 0;
                    advance(k, &mut pos, &mut hk, &mut comb);
                }
            }
        }
        comb.refresh();
    }
}

/// The overlap-search merge of [2] over index-coded cuts into `out` (cleared first).
/// `inputs` must be valid cuts of a tree of height `big_h`.
pub fn overlap_merge(big_h: u32, inputs: &[IndexCutRef<'_>], op: &MergeOp, out: &mut MergedCut) {
    op.check(inputs.len());
    out.clear();
    dispatch!(inputs.len(), overlap_impl, big_h, inputs, op, out)
}

fn overlap_impl<const K: usize>(
    big_h: u32,
    inputs: &[IndexCutRef<'_>],
    op: &MergeOp,
    out: &mut MergedCut,
) {
    let n_in = inputs.len();
    let n = 1u32 << big_h;
    let mut idx = [u32::MAX; K];
    let mut start = [0u32; K];
    let mut end = [u32::MAX; K];
    let mut pos = [0usize; K];
    let mut comb = Combiner::<K>::new(op);
    // Decode the node at position p of input k: index, leaf span, value.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn load<const K: usize>(
        big_h: u32,
        inputs: &[IndexCutRef<'_>],
        k: usize,
        p: usize,
        idx: &mut [u32; K],
        start: &mut [u32; K],
        end: &mut [u32; K],
        comb: &mut Combiner<K>,
    ) {
        let i = inputs[k].index(p);
        idx[k] = i;
        let depth = 31 - (i + 1).leading_zeros();
        let h = big_h - depth;
        let s = ((i + 1) - (1u32 << depth)) << h;
        start[k] = s;
        end[k] = s + (1u32 << h);
        comb.set(k, inputs[k].value(p));
    }
    for k in 0..n_in {
        load(
            big_h, inputs, k, 0, &mut idx, &mut start, &mut end, &mut comb,
        );
    }
    loop {
        // Overlap search: every node must contain the frontier (the latest start);
        // a node that ends at or before it lies wholly before it: advance, repeat.
        let mut frontier = 0u32;
        for &s in start.iter() {
            frontier = frontier.max(s);
        }
        for k in 0..n_in {
            while end[k] <= frontier {
                pos[k] += 1;
                load(
                    big_h, inputs, k, pos[k], &mut idx, &mut start, &mut end, &mut comb,
                );
            }
        }
        comb.refresh();
        if op.zero_skip && comb.v[0] == 0.0 {
            if end[0] == n {
                return;
            }
            pos[0] += 1;
            load(
                big_h, inputs, 0, pos[0], &mut idx, &mut start, &mut end, &mut comb,
            );
            continue;
        }
        // The deepest current node is the next result node.
        let mut d = 0;
        for k in 1..n_in {
            if end[k] - start[k] < end[d] - start[d] {
                d = k;
            }
        }
        out_push(out, op, idx[d], comb.product());
        if end[d] == n {
            return;
        }
        let emitted = idx[d];
        for k in 0..n_in {
            if idx[k] == emitted {
                pos[k] += 1;
                load(
                    big_h, inputs, k, pos[k], &mut idx, &mut start, &mut end, &mut comb,
                );
            }
        }
    }
}

#[inline(always)]
fn out_push(out: &mut MergedCut, op: &MergeOp, index: u32, val: f32) {
    if !(op.drop_zeros && val == 0.0) {
        out.push(index, val);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cut::{Cut, CutCoding, CutStreams, ValueCoding};

    #[test]
    fn product_of_two_small_cuts() {
        // METHOD.md's figure: a product is the lowest cut through both.
        let a = Cut::from_parts(3, vec![2, 1, 0, 0], vec![1.0, 0.5, 0.25, 1.0]).unwrap();
        let b = Cut::from_parts(3, vec![1, 1, 2], vec![0.5, 1.0, 2.0]).unwrap();
        let ph = CutStreams::pack(3, CutCoding::Height, ValueCoding::F32, [&a, &b]);
        let pi = CutStreams::pack(3, CutCoding::Index, ValueCoding::F32, [&a, &b]);
        let op = MergeOp::product(2);
        let mut o1 = MergedCut::default();
        let mut o2 = MergedCut::default();
        let mut o3 = MergedCut::default();
        counter_merge(3, &[ph.height_cut(0), ph.height_cut(1)], &op, &mut o1);
        counter_merge_literal(3, &[ph.height_cut(0), ph.height_cut(1)], &op, &mut o2);
        overlap_merge(3, &[pi.index_cut(0), pi.index_cut(1)], &op, &mut o3);
        let want = Cut::from_parts(3, vec![1, 1, 1, 0, 0], vec![0.5, 1.0, 1.0, 0.5, 2.0]).unwrap();
        assert_eq!(o1.to_cut(3).unwrap(), want);
        assert_eq!(o2, o1);
        assert_eq!(o3, o1);
    }
}
