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
//! # The overlap-search merge ([`overlap_merge`], the baseline of \[2\])
//!
//! Index-coded cuts. Each input's current node is decoded from its index to a leaf span
//! once, when the cut advances. A step finds the frontier (the latest start among the
//! current nodes), advances every cut whose node lies wholly before it, repeatedly, until
//! every node overlaps the frontier ("check overlap, advance, repeat"), emits the deepest
//! current node and advances the cut(s) holding it. Zero skip is the same search: the
//! SVC is advanced past its zero node and the search brings the others along.
//!
//! All three share [`Combiner`]'s arithmetic (module `combine`), so the comparison is of the traversal
//! alone; the literal and overlap merges give identical bits, ours agrees to rounding
//! (runs sum a group in another order).
//!
//! | module | what |
//! |---|---|
//! | `combine` | [`MergeOp`] (weighted groups), [`MergedCut`], [`Combiner`] |
//! | `counter` | our counter merge: counters as ends, runs, zero skip |
//! | `literal` | the paper's counter merge, step by step |
//! | `overlap` | the overlap-search merge of \[2\] |

pub mod combine;
pub mod counter;
pub mod literal;
pub mod overlap;
pub mod stages;

pub use combine::{Combiner, MergeOp, MergedCut};
pub use counter::counter_merge;
pub use literal::counter_merge_literal;
pub use overlap::overlap_merge;
pub use stages::StagedMerge;

/// Most inputs a merge takes.
pub const MAX_INPUTS: usize = 64;
/// Most groups a merge takes.
pub const MAX_GROUPS: usize = 32;

/// Calls `$f::<K>` with the smallest supported K that holds `$n` inputs.
macro_rules! dispatch {
    ($n:expr, $f:ident, $($arg:expr),*) => {
        match $n {
            0 => panic!("a merge needs an input"),
            1..=4 => $f::<4>($($arg),*),
            5..=8 => $f::<8>($($arg),*),
            9..=16 => $f::<16>($($arg),*),
            17..=24 => $f::<24>($($arg),*),
            25..=32 => $f::<32>($($arg),*),
            33..=$crate::merge::MAX_INPUTS => $f::<{ $crate::merge::MAX_INPUTS }>($($arg),*),
            _ => panic!("at most {} inputs", $crate::merge::MAX_INPUTS),
        }
    };
}
use dispatch;

#[cfg(test)]
mod tests;
