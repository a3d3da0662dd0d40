//! The overlap-search merge of \[2\] over index-coded cuts (METHOD.md, "The cut merge":
//! "tests for overlap and advances again and again until the nodes overlap"). Each
//! input's current node is decoded from its level-order index to a leaf span once, when
//! the cut advances. A step finds the frontier (the latest start among the current
//! nodes), advances every cut whose node lies wholly before it until every node overlaps
//! the frontier, emits the deepest current node and advances the cut(s) holding it. Zero
//! skip advances the SVC past its zero node and lets the search bring the others along.

use super::combine::{Combiner, MergeOp, MergedCut};
use super::dispatch;
use crate::cut::IndexCutRef;

/// The overlap-search merge of \[2\] over index-coded cuts into `out` (cleared first).
/// `inputs` must be valid cuts of a tree of height `big_h`.
pub fn overlap_merge(big_h: u32, inputs: &[IndexCutRef<'_>], op: &MergeOp, out: &mut MergedCut) {
    op.check(inputs.len());
    out.clear();
    dispatch!(inputs.len(), overlap_impl, big_h, inputs, op, out)
}

/// The current node of every input: position, level-order index and leaf span
/// [start, end).
struct Spans<const K: usize> {
    idx: [u32; K],
    start: [u32; K],
    end: [u32; K],
    pos: [usize; K],
}

impl<const K: usize> Spans<K> {
    /// Decodes the node at input k's position: index, leaf span, value.
    #[inline(always)]
    fn load(&mut self, big_h: u32, inputs: &[IndexCutRef<'_>], k: usize, comb: &mut Combiner<K>) {
        let p = self.pos[k];
        let i = inputs[k].index(p);
        self.idx[k] = i;
        let depth = 31 - (i + 1).leading_zeros();
        let h = big_h - depth;
        let s = ((i + 1) - (1u32 << depth)) << h;
        self.start[k] = s;
        self.end[k] = s + (1u32 << h);
        comb.set(k, inputs[k].value(p));
    }

    /// Moves input k to its next node.
    #[inline(always)]
    fn advance(
        &mut self,
        big_h: u32,
        inputs: &[IndexCutRef<'_>],
        k: usize,
        comb: &mut Combiner<K>,
    ) {
        self.pos[k] += 1;
        self.load(big_h, inputs, k, comb);
    }

    /// Overlap search: every node must contain the frontier (the latest start); a node
    /// that ends at or before it lies wholly before it: advance, repeat.
    #[inline(always)]
    fn search(&mut self, big_h: u32, inputs: &[IndexCutRef<'_>], comb: &mut Combiner<K>) {
        let mut frontier = 0u32;
        for &s in self.start.iter() {
            frontier = frontier.max(s);
        }
        for k in 0..inputs.len() {
            while self.end[k] <= frontier {
                self.advance(big_h, inputs, k, comb);
            }
        }
    }

    /// The input holding the deepest current node (the first of them).
    #[inline(always)]
    fn deepest(&self, n_in: usize) -> usize {
        let mut d = 0;
        for k in 1..n_in {
            if self.end[k] - self.start[k] < self.end[d] - self.start[d] {
                d = k;
            }
        }
        d
    }
}

fn overlap_impl<const K: usize>(
    big_h: u32,
    inputs: &[IndexCutRef<'_>],
    op: &MergeOp,
    out: &mut MergedCut,
) {
    let n_in = inputs.len();
    let n = 1u32 << big_h;
    let mut sp = Spans {
        idx: [u32::MAX; K],
        start: [0u32; K],
        end: [u32::MAX; K],
        pos: [0usize; K],
    };
    let mut comb = Combiner::<K>::new(op);
    for k in 0..n_in {
        sp.load(big_h, inputs, k, &mut comb);
    }
    loop {
        sp.search(big_h, inputs, &mut comb);
        comb.refresh();
        if op.zero_skip && comb.v[0] == 0.0 {
            if sp.end[0] == n {
                return;
            }
            sp.advance(big_h, inputs, 0, &mut comb);
            continue;
        }
        // The deepest current node is the next result node.
        let d = sp.deepest(n_in);
        out_push(out, op, sp.idx[d], comb.product());
        if sp.end[d] == n {
            return;
        }
        let emitted = sp.idx[d];
        for k in 0..n_in {
            if sp.idx[k] == emitted {
                sp.advance(big_h, inputs, k, &mut comb);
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
