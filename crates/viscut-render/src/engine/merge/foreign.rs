//! The inputs of a vertex's merge that are not native to its frame (issue 15,
//! `super::super::frame`): which they are, and bringing them into the frame.
//!
//! In frame F, a field group of an object turned otherwise than F is merged alone (its
//! weighted sum, no zero skip) and resampled once through the [`LeafMap`] of its
//! rotation into F; a tipped object's own SVC is resampled into the world frame. The
//! gather is pointwise, so resampling the group's sum gives what resampling its cuts
//! would ([`viscut_core::rotate`]). The grounds' exact cuts are built in F from their
//! polygons turned into F, and need nothing of this.
//!
//! [`LeafMap`]: viscut_core::rotate::LeafMap

use std::time::Instant;

use glam::Quat;
use viscut_core::cut::{Cut, CutStreams, ValueCoding};
use viscut_core::merge::{MergeOp, MergedCut};
use viscut_core::occluder::PlanarOccluder;
use viscut_core::rotate::Resampler;

use super::super::field_group::{Group, GroupRule, Neighbours, Sources, field_groups};
use super::super::frame;
use super::super::ground::placed_grounds;
use super::super::object::{Object, ObjectKind, Receiver};
use super::{First, MergePass, Scratch, traverse};

/// Per-thread buffers for the inputs brought from other frames.
#[derive(Default)]
pub(super) struct ForeignScratch {
    /// Brings cuts of another frame into the vertex's.
    resampler: Resampler,
    /// A foreign field group merged alone, before it is resampled.
    sub: MergedCut,
    /// The operation of that merge.
    sub_op: MergeOp,
    /// A resampled cut.
    turned: Cut,
    /// The resampled inputs, packed: the SVC (if foreign) first, then the foreign groups.
    pub packed: Option<CutStreams>,
}

/// What a vertex's merge in frame F takes, sorted by frame.
pub(super) struct Prepared<'a, 'p> {
    /// The grounds where they are now, in F.
    pub grounds: &'p [(usize, PlanarOccluder)],
    /// The receiver as the grounds' cuts in F see it.
    pub at_f: Receiver<'a>,
    /// The ground multiplied with the SVC in one walk, if any.
    pub ground: Option<&'p (usize, PlanarOccluder)>,
    /// Field groups native to F.
    pub native: Vec<Group<'p>>,
    /// Field groups of other frames, to resample.
    pub foreign: Vec<Group<'p>>,
    /// Whether the receiver's own SVC is of another frame (a tipped object's vertex).
    pub svc_foreign: bool,
    /// The receiver in the world and the frame.
    at: (Receiver<'a>, Quat),
}

impl<'p> MergePass<'p> {
    /// The inputs of the merge at `at` in frame `f` that `what` asks for, sorted by
    /// frame.
    pub(super) fn prepare<'a>(
        &'p self,
        at: &Receiver<'a>,
        f: Quat,
        what: (First<'_>, Sources, Neighbours),
    ) -> Prepared<'a, 'p> {
        let (first, sources, neighbours) = what;
        let grounds = self.grounds_in(f);
        let inv = f.inverse();
        let at_f = Receiver {
            x: inv * at.x,
            normal: at.normal.map(|n| inv * n),
            ..*at
        };
        let ground = match first {
            First::Svc => grounds
                .iter()
                .find(|(j, _)| *j != at.object && sources.takes(*j, true)),
            First::Partial(_) => None,
        };
        let rule = GroupRule {
            big_h: self.tree.height(),
            inside: self.config.inside,
            neighbours,
        };
        let (native, foreign): (Vec<Group<'_>>, Vec<Group<'_>>) =
            field_groups(self.objects, at, (sources, rule))
                .into_iter()
                .partition(|g| frame::is_native(&self.objects[g.object], f));
        let own = &self.objects[at.object];
        let svc_foreign = matches!(first, First::Svc)
            && matches!(own.kind, ObjectKind::Mesh { .. })
            && !frame::is_native(own, f);
        Prepared {
            grounds,
            at_f,
            ground,
            native,
            foreign,
            svc_foreign,
            at: (*at, f),
        }
    }

    /// Brings into the frame what of a vertex's inputs is not native to it: its SVC if
    /// foreign, then each foreign field group, merged alone and resampled once; packed
    /// in `scratch.foreign.packed` in that order. Returns the nanoseconds of the groups'
    /// merges.
    pub(super) fn resample_foreign(&self, p: &Prepared<'_, '_>, scratch: &mut Scratch) -> u64 {
        let big_h = self.tree.height();
        let method = self.config.method;
        let (at, f) = &p.at;
        let s = &mut scratch.foreign;
        let packed = s
            .packed
            .get_or_insert_with(|| CutStreams::pack(big_h, method.coding(), ValueCoding::F32, []));
        packed.clear();
        let mut nanos = 0;
        if p.svc_foreign {
            let own = &self.objects[at.object];
            let ObjectKind::Mesh { data, .. } = &own.kind else {
                unreachable!("only a mesh's SVC is foreign");
            };
            let map = self.maps.get(self.tree, *f, own.rotation);
            s.resampler.set_source(big_h, &data.svc(at.vertex));
            s.resampler.resample(big_h, &map, &mut s.turned);
            packed.push(&s.turned);
        }
        for g in &p.foreign {
            let op = &mut s.sub_op;
            op.clear();
            op.set_zero_skip(false);
            op.set_drop_zeros(true);
            op.push_group(&g.weights);
            let t = Instant::now();
            traverse(method, big_h, &g.cuts, op, &mut s.sub);
            nanos += t.elapsed().as_nanos() as u64;
            let map = self
                .maps
                .get(self.tree, *f, self.objects[g.object].rotation);
            s.resampler
                .set_sparse_source(big_h, &s.sub.indices, &s.sub.values);
            s.resampler.resample(big_h, &map, &mut s.turned);
            packed.push(&s.turned);
        }
        nanos
    }
}

/// The grounds where they are now, in each frame a vertex may be merged in.
pub(super) fn grounds_by_frame(
    objects: &[Object],
    policy: frame::TurnedFrames,
) -> Vec<(Quat, Vec<(usize, PlanarOccluder)>)> {
    let world = placed_grounds(objects);
    frame::frames_in_use(objects, policy)
        .into_iter()
        .map(|f| {
            let inv = f.inverse();
            let g = world
                .iter()
                .map(|(j, o)| {
                    let turned = if f == Quat::IDENTITY {
                        o.clone()
                    } else {
                        o.rotated(inv)
                    };
                    (*j, turned)
                })
                .collect();
            (f, g)
        })
        .collect()
}
