//! Our counter merge (METHOD.md, "The cut merge"; see [`crate::merge`], "Our counter
//! merge"): the paper's counters kept as absolute ends e_k = C − c_k + 2^h_k, so that
//! h_min = log2(min_k e_k − C) and only the cuts that end at C move; **runs** of the single
//! finest input f while e_f < e₂ (the second-smallest end), which emit f's nodes against
//! the constant contribution of the others; and **zero skip** over the SVC's zero nodes.

use super::combine::{Combiner, MergeOp, MergedCut};
use super::dispatch;
use crate::cut::HeightCutRef;
use crate::tree::node_index;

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

/// What stays fixed during one merge.
struct Walk<'w, 'c> {
    big_h: u32,
    /// N = 2^H, the end of every cut.
    n: u32,
    inputs: &'w [HeightCutRef<'c>],
    op: &'w MergeOp,
}

/// The current node of every input: its position and its absolute end e_k
/// (`u32::MAX` past the inputs).
struct Heads<const K: usize> {
    end: [u32; K],
    pos: [usize; K],
}

/// Where a run starts: the finest input `f`, the offset `c` reached and the
/// second-smallest end `m2`.
#[derive(Clone, Copy)]
struct RunStart {
    f: usize,
    c: u32,
    m2: u32,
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
    let walk = Walk {
        big_h,
        n,
        inputs,
        op,
    };
    let mut heads = Heads {
        end: [u32::MAX; K],
        pos: [0usize; K],
    };
    let mut comb = Combiner::<K>::new(op);
    for k in 0..n_in {
        heads.end[k] = 1u32 << inputs[k].height(0);
        comb.set(k, inputs[k].value(0));
    }
    comb.refresh();
    let mut c = 0u32;
    loop {
        if op.zero_skip && comb.v[0] == 0.0 {
            match skip_zero_svc(&walk, &mut heads, &mut comb) {
                Some(e) => {
                    c = e;
                    continue;
                }
                None => return,
            }
        }
        // Smallest and second-smallest end; how many inputs end at the smallest.
        let m = min_end(&heads.end);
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
        for (k, &e) in heads.end.iter().enumerate() {
            if e == m {
                ending |= 1 << k;
            } else {
                m2 = m2.min(e);
            }
        }
        if ending.count_ones() == 1 {
            let f = ending.trailing_zeros() as usize;
            match run(&walk, &mut heads, &mut comb, out, RunStart { f, c, m2 }) {
                Some(e) => c = e,
                None => return,
            }
        } else {
            advance_ending(inputs, &mut heads, &mut comb, c);
        }
    }
}

/// Zero skip: the SVC (input 0) is zero on [C, e_0); jump past it, moving the other
/// cuts on to the nodes that contain e_0. The new C, or `None` when e_0 = N.
#[inline(always)]
fn skip_zero_svc<const K: usize>(
    walk: &Walk<'_, '_>,
    heads: &mut Heads<K>,
    comb: &mut Combiner<K>,
) -> Option<u32> {
    let inputs = walk.inputs;
    // The SVC is zero on [c, end[0]): jump past it.
    let e = heads.end[0];
    if e == walk.n {
        return None;
    }
    for k in 1..inputs.len() {
        if heads.end[k] <= e {
            let cut = &inputs[k];
            let (mut p, mut ek) = (heads.pos[k], heads.end[k]);
            while ek <= e {
                p += 1;
                ek += 1u32 << cut.height(p);
            }
            heads.pos[k] = p;
            heads.end[k] = ek;
            comb.set(k, cut.value(p));
        }
    }
    heads.pos[0] += 1;
    heads.end[0] = e + (1u32 << inputs[0].height(heads.pos[0]));
    comb.set(0, inputs[0].value(heads.pos[0]));
    comb.refresh();
    Some(e)
}

/// A run of the single finest input f until C reaches m2: every other cut stays where
/// it is, so f's nodes are emitted against their constant contribution. The C reached,
/// or `None` when it is N.
#[inline(always)]
fn run<const K: usize>(
    walk: &Walk<'_, '_>,
    heads: &mut Heads<K>,
    comb: &mut Combiner<K>,
    out: &mut MergedCut,
    start: RunStart,
) -> Option<u32> {
    let RunStart { f, mut c, m2 } = start;
    let (big_h, op) = (walk.big_h, walk.op);
    let cut = &walk.inputs[f];
    let (a, b) = comb.run_terms(f);
    let w = comb.w[f];
    let skip_zero = op.zero_skip && f == 0;
    let mut p = heads.pos[f];
    loop {
        p += 1;
        let hp = cut.height(p);
        let v = cut.value(p);
        let ne = c + (1u32 << hp);
        if ne > m2 {
            // f's next node is coarser than another cut's: hand back to the
            // general step.
            heads.pos[f] = p;
            heads.end[f] = ne;
            comb.set(f, v);
            comb.refresh();
            return Some(c);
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
        if c == walk.n {
            return None;
        }
        if ne == m2 {
            // Others end here too: advance them all in the general way.
            heads.pos[f] = p;
            heads.end[f] = ne;
            comb.set(f, v);
            advance_ending(walk.inputs, heads, comb, c);
            return Some(c);
        }
    }
}

/// Advances every cut whose current node ends at `c`.
#[inline(always)]
fn advance_ending<const K: usize>(
    inputs: &[HeightCutRef<'_>],
    heads: &mut Heads<K>,
    comb: &mut Combiner<K>,
    c: u32,
) {
    for k in 0..inputs.len() {
        if heads.end[k] == c {
            let p = heads.pos[k] + 1;
            heads.pos[k] = p;
            heads.end[k] = c + (1u32 << inputs[k].height(p));
            comb.set(k, inputs[k].value(p));
        }
    }
    comb.refresh();
}
