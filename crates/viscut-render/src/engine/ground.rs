//! A planar ground in the merge (`../shared/design/METHOD.md`, "Rendering", step 2): its
//! analytic SVC and its exact occlusion cut.
//!
//! - **SVC.** A plane does not shadow itself, so its vertices' visibility V_s is 1 over
//!   the upper hemisphere: the SVC function at leaf direction d is max(d_y, 0)
//!   (visibility × cosine) or 1 where d_y > 0, else 0 (visibility alone), selected into
//!   a cut like any precomputed SVC.
//! - **Occluder cut.** A ground occludes a vertex x of another object exactly: its
//!   rectangle, where it is now, seen from x ([`PlanarOccluder::cut_above`]). Only the
//!   part above x's tangent plane matters (the SVC is 0 below it). A cut visible
//!   everywhere is left out of the merge.

use viscut_core::cut::{AnyCutRef, Cut, CutCoding, CutStreams, ValueCoding};
use viscut_core::occluder::PlanarOccluder;
use viscut_core::select::{CutSelector, SelectParams};
use viscut_core::svc::{SvcFunction, ground_leaf_function};
use viscut_core::tree::DirectionTree;

use super::field_group::Sources;
use super::object::{Object, ObjectKind, Receiver};

/// How the grounds' analytic SVC is made.
#[derive(Clone, Copy, Debug)]
pub struct GroundSvcParams {
    /// The cut selection.
    pub select: SelectParams,
    /// The SVC function (with or without the cosine).
    pub function: SvcFunction,
}

/// The grounds' SVC, one cut shared by every ground vertex.
pub(super) struct GroundSvc {
    /// The cut, packed in the merge's coding.
    pub streams: CutStreams,
    /// The SVC function it was made with (shading needs it).
    pub function: SvcFunction,
}

impl GroundSvc {
    /// The analytic SVC over `tree`'s leaves, packed in `coding`.
    pub(super) fn new(tree: &DirectionTree, coding: CutCoding, params: &GroundSvcParams) -> Self {
        let big_h = tree.height();
        // The ground's SVC: a plane does not shadow itself, so V_s = 1 above it.
        let f = ground_leaf_function(params.function, tree.leaf_dirs());
        let cos_cut = CutSelector::new(big_h).select(&f, &params.select);
        Self {
            streams: CutStreams::pack(big_h, coding, ValueCoding::F32, [&cos_cut]),
            function: params.function,
        }
    }
}

/// The grounds where they are now, with their object indices.
pub(super) fn placed_grounds(objects: &[Object]) -> Vec<(usize, PlanarOccluder)> {
    objects
        .iter()
        .enumerate()
        .filter_map(|(j, o)| match &o.kind {
            ObjectKind::Ground { occluder } => {
                Some((j, occluder.rotated(o.rotation).translated(o.translation)))
            }
            ObjectKind::Mesh { .. } => None,
        })
        .collect()
}

/// Per-thread buffers of the grounds' occluder cuts at one vertex.
#[derive(Default)]
pub(super) struct GroundCuts {
    /// The cut being made.
    cut: Cut,
    /// The cuts kept, packed in one set of streams reused from vertex to vertex.
    packed: Option<CutStreams>,
}

impl GroundCuts {
    /// Makes the occlusion cut at `at` of every ground `sources` takes but `at`'s own
    /// object and `skip`, above its tangent plane, and keeps those not visible
    /// everywhere, packed in `coding`.
    pub(super) fn fill(
        &mut self,
        tree: &DirectionTree,
        coding: CutCoding,
        grounds: &[(usize, PlanarOccluder)],
        at: (&Receiver<'_>, Sources, Option<usize>),
    ) {
        let (at, sources, skip) = at;
        let big_h = tree.height();
        let packed = self
            .packed
            .get_or_insert_with(|| CutStreams::pack(big_h, coding, ValueCoding::F32, []));
        packed.clear();
        for (j, occluder) in grounds {
            if *j == at.object || !sources.takes(*j, true) || skip == Some(*j) {
                continue;
            }
            occluder.cut_above(tree, at.x, at.normal, &mut self.cut);
            let c = &self.cut;
            if !(c.len() == 1 && c.values()[0] == 1.0) {
                packed.push(c);
            }
        }
    }

    /// The cuts kept by the last [`GroundCuts::fill`].
    pub(super) fn packed(&self) -> impl Iterator<Item = AnyCutRef<'_>> {
        let view = self.packed.as_ref().map(CutStreams::view);
        view.into_iter()
            .flat_map(|v| (0..v.len()).map(move |i| v.cut(i)))
    }
}
