//! Merges of any number of inputs, in stages.
//!
//! One traversal ([`super::counter_merge`], [`super::counter_merge_literal`],
//! [`super::overlap_merge`]) keeps its inputs' state in fixed arrays of at most
//! [`MAX_INPUTS`] inputs in [`MAX_GROUPS`] groups. A scene of many objects whose fields
//! overlap a vertex has more (1 + 8 per object + 1 per ground). The product over groups
//! is associative:
//!
//! ```text
//!     Π_{g ∈ G} S_g = (Π_{g ∈ G_1} S_g) · (Π_{g ∈ G_2} S_g) · …
//! ```
//!
//! (S_g the weighted sum of group g, METHOD.md "The cut merge"), and the common
//! refinement of cuts is too, so [`StagedMerge::run`] merges the first groups, packs the
//! result as a cut (f32 values, in the traversal's coding), and merges it as one input
//! with the next groups, until all are in. Intermediate stages keep every node (no zero
//! skip, no dropped zeros: the next stage needs a whole cut); the last stage takes the
//! operation's own settings, with the running product as input 0, alone in its group,
//! so zero skip still skips where the product so far is 0. The result equals one
//! traversal's to float rounding (the product is taken in another order).

use super::{MAX_GROUPS, MAX_INPUTS, MergeOp, MergedCut};
use crate::cut::{AnyCutRef, Cut, CutCoding, CutStreams, ValueCoding};

/// What a staged merge needs besides its inputs: the tree's height and the coding the
/// traversal reads (intermediate results are packed in it).
#[derive(Clone, Copy, Debug)]
pub struct StagedMerge {
    /// The direction tree's height H.
    pub big_h: u32,
    /// The cut coding of the inputs and of the packed intermediate results.
    pub coding: CutCoding,
}

impl StagedMerge {
    /// Merges `inputs` by `op`, however many there are: one call of `traverse` when the
    /// operation fits one traversal ([`MergeOp::fits_one_traversal`]), else in stages as
    /// the module says. `traverse` runs one traversal (any of the three) over inputs in
    /// `self.coding`.
    pub fn run<F>(
        &self,
        inputs: &[AnyCutRef<'_>],
        op: &MergeOp,
        out: &mut MergedCut,
        mut traverse: F,
    ) where
        F: FnMut(&[AnyCutRef<'_>], &MergeOp, &mut MergedCut),
    {
        let StagedMerge { big_h, coding } = *self;
        if op.fits_one_traversal() {
            traverse(inputs, op, out);
            return;
        }
        let sizes = op.group_sizes();
        let weights = op.weights();
        let starts: Vec<usize> = sizes
            .iter()
            .scan(0, |s, &n| {
                let at = *s;
                *s += n;
                Some(at)
            })
            .collect();
        let mut carry: Option<CutStreams> = None;
        let mut g = 0;
        loop {
            let mut stage_inputs: Vec<AnyCutRef<'_>> = Vec::new();
            let mut stage = MergeOp::new();
            if let Some(c) = &carry {
                stage_inputs.push(c.view().cut(0));
                stage.push_group(&[1.0]);
            }
            while g < sizes.len()
                && stage.inputs() + sizes[g] <= MAX_INPUTS
                && stage.groups() < MAX_GROUPS
            {
                let span = starts[g]..starts[g] + sizes[g];
                stage_inputs.extend_from_slice(&inputs[span.clone()]);
                stage.push_group(&weights[span]);
                g += 1;
            }
            if g == sizes.len() {
                stage.set_zero_skip(op.zero_skip);
                stage.set_drop_zeros(op.drop_zeros);
                traverse(&stage_inputs, &stage, out);
                return;
            }
            let mut partial = MergedCut::default();
            traverse(&stage_inputs, &stage, &mut partial);
            let cut = Cut::from_indices(big_h, &partial.indices, &partial.values)
                .expect("a stage without zero skip or dropped zeros gives a whole cut");
            let packed = CutStreams::pack(big_h, coding, ValueCoding::F32, [&cut]);
            drop(stage_inputs);
            carry = Some(packed);
        }
    }
}
