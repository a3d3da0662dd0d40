//! The paper's counter merge, step by step as METHOD.md ("The cut merge", steps 1 to 6)
//! writes it: a global counter C, a counter c_k per cut; emit the lowest current height
//! h_min, advance the cut(s) at h_min, add 2^h_min to the other counters and to C, and
//! advance every cut whose counter has reached 2^h_k. Zero skip jumps C past a zero SVC
//! node and moves the other cuts on by their counters. The reference for the others.

use super::combine::{Combiner, MergeOp, MergedCut};
use super::dispatch;
use crate::cut::HeightCutRef;
use crate::tree::node_index;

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

/// Per input cut: its counter c_k, its current node's position and height h_k.
struct Counters<const K: usize> {
    cnt: [u32; K],
    pos: [usize; K],
    hk: [u32; K],
}

impl<const K: usize> Counters<K> {
    /// Moves cut k to its next node.
    #[inline(always)]
    fn advance(&mut self, inputs: &[HeightCutRef<'_>], k: usize, comb: &mut Combiner<K>) {
        self.pos[k] += 1;
        self.hk[k] = inputs[k].height(self.pos[k]);
        comb.set(k, inputs[k].value(self.pos[k]));
    }

    /// Zero skip: moves every cut but the SVC on by `span` leaves, by their counters.
    #[inline(always)]
    fn move_others(&mut self, inputs: &[HeightCutRef<'_>], comb: &mut Combiner<K>, span: u32) {
        for k in 1..inputs.len() {
            let mut left = span;
            loop {
                let rem = (1u32 << self.hk[k]) - self.cnt[k];
                if rem <= left {
                    left -= rem;
                    self.cnt[k] = 0;
                    self.advance(inputs, k, comb);
                    if left == 0 {
                        break;
                    }
                } else {
                    self.cnt[k] += left;
                    break;
                }
            }
        }
    }

    /// Steps 4 and 5 after emitting a node of height `h_min`.
    #[inline(always)]
    fn step(&mut self, inputs: &[HeightCutRef<'_>], comb: &mut Combiner<K>, h_min: u32) {
        let step = 1u32 << h_min;
        for k in 0..inputs.len() {
            if self.hk[k] == h_min {
                self.cnt[k] = 0;
                self.advance(inputs, k, comb);
            } else {
                self.cnt[k] += step;
                // 5. A counter that has reached 2^h_k advances its cut.
                if self.cnt[k] >= 1u32 << self.hk[k] {
                    self.cnt[k] = 0;
                    self.advance(inputs, k, comb);
                }
            }
        }
    }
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
    // 2. Take the first node of every cut.
    let mut cs = Counters {
        cnt: [0u32; K],
        pos: [0usize; K],
        hk: [0u32; K],
    };
    let mut comb = Combiner::<K>::new(op);
    for k in 0..n_in {
        cs.hk[k] = inputs[k].height(0);
        comb.set(k, inputs[k].value(0));
    }
    comb.refresh();
    while big_c < n {
        if op.zero_skip && comb.v[0] == 0.0 {
            // Zero skip: jump C past the SVC node, move the others by their counters.
            let span = (1u32 << cs.hk[0]) - cs.cnt[0];
            big_c += span;
            if big_c == n {
                break;
            }
            cs.move_others(inputs, &mut comb, span);
            cs.cnt[0] = 0;
            cs.advance(inputs, 0, &mut comb);
            comb.refresh();
            continue;
        }
        // 3. Combine and emit a node of height h_min.
        let h_min = cs.hk[..n_in].iter().copied().min().unwrap();
        let val = comb.product();
        if !(op.drop_zeros && val == 0.0) {
            out.push(node_index(big_h, h_min, big_c), val);
        }
        // 4. Advance the cut(s) at h_min; add 2^h_min to the other counters and to C.
        big_c += 1u32 << h_min;
        if big_c == n {
            break;
        }
        cs.step(inputs, &mut comb, h_min);
        comb.refresh();
    }
}
