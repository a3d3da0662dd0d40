//! The per-vertex merge (`../shared/design/METHOD.md`, "Rendering", step 2, and "The cut
//! merge"): x's SVC (group 0, alone, with zero skip) times the field groups of the other
//! objects ([`super::field_group`]) and the grounds' occluder cuts ([`super::ground`]), in
//! one counter merge; nodes whose value is 0 are dropped. The result goes to the cache.
//!
//! The merge can be any of the three traversals ([`MergeMethod`]): ours, the paper's
//! literal counter merge, or the overlap search of \[2\] on index-coded data; the same
//! engine runs both sides of the benchmark.

mod foreign;

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use glam::Quat;
use rayon::prelude::*;
use viscut_core::cut::{AnyCutRef, Cut, CutStreams, HeightCutRef, IndexCutRef, ValueCoding};
use viscut_core::merge::{
    MergeOp, MergedCut, StagedMerge, counter_merge, counter_merge_literal, overlap_merge,
};
use viscut_core::occluder::PlanarOccluder;
use viscut_core::tree::DirectionTree;

use super::Engine;
use super::cache::MergeWork;
use super::fidelity::Fidelity;
use super::field_group::{GroupRule, InsidePoints, Neighbours, Sources, field_groups};
use super::frame::{self, LeafMaps, TurnedFrames};
use super::ground::GroundCuts;
use super::method::MergeMethod;
use super::object::{Object, ObjectKind, Receiver};
use foreign::{Prepared, grounds_by_frame};

/// How an engine merges: the traversal, what the field lookup does with points inside
/// an object, and whether merges are exact or a drag's preview.
#[derive(Clone, Copy, Debug)]
pub(super) struct MergeConfig {
    /// The traversal.
    pub method: MergeMethod,
    /// Sample points inside an object.
    pub inside: InsidePoints,
    /// Exact, or a preview.
    pub fidelity: Fidelity,
    /// The frame turned objects' vertices are merged in.
    pub frames: TurnedFrames,
}

/// Per-thread buffers of a merge.
#[derive(Default)]
pub(super) struct Scratch {
    ground: GroundCuts,
    op: MergeOp,
    /// A partial product as merged, before it is filled back to a whole cut.
    partial: MergedCut,
    /// A sparse cut filled back to a whole one.
    filled: Cut,
    /// The SVC times the first ground's occlusion cut.
    svc_ground: MergedCut,
    /// The same filled and packed, as a merge input.
    first: Option<CutStreams>,
    /// Pieces of a ground's occlusion cut.
    pieces: Cut,
    /// Buffers of the inputs brought from other frames.
    foreign: foreign::ForeignScratch,
}

/// What every vertex merge of one update reads.
pub(super) struct MergePass<'a> {
    tree: &'a DirectionTree,
    objects: &'a [Object],
    config: MergeConfig,
    ground_svc: &'a CutStreams,
    /// The grounds where they are now, in every frame a vertex may be merged in.
    grounds: Vec<(Quat, Vec<(usize, PlanarOccluder)>)>,
    /// The frame of every vertex, if all objects share one.
    common: Option<Quat>,
    /// Leaf maps between frames.
    maps: &'a LeafMaps,
    /// The object being dragged, whose partial products the merges keep and use.
    dragged: Option<usize>,
}

/// The first input of a merge: the vertex's SVC, or its partial product.
#[derive(Clone, Copy)]
enum First<'p> {
    /// The SVC (a ground's analytic one on a ground).
    Svc,
    /// The partial product of every input but the dragged object's (`super::partial`).
    Partial(&'p CutStreams),
}

impl Engine {
    /// Re-merges the stale vertices; returns how many, and the time spent in the merge
    /// traversal proper (summed over threads, divided by the thread count: its share of
    /// the wall-clock time, without field lookups and ground cuts, which every method
    /// shares).
    pub(super) fn merge_stale(&mut self) -> (usize, f64) {
        let mut work = self.cache.take_stale();
        let dragged = self.partials.dragged();
        if let Some(d) = dragged {
            let preview = self.config.fidelity == Fidelity::Preview;
            for w in work.iter_mut() {
                let p = self.partials.take(w.object, w.vertex);
                // An exact merge of the dragged object's own vertex drops the product a
                // preview kept for it: it was made where the object was then.
                if w.object != d || preview {
                    w.partial = p;
                }
            }
        }
        let count = work.len();
        let pass = self.merge_pass(dragged);
        let nanos = AtomicU64::new(0);
        work.par_iter_mut()
            .for_each_init(Scratch::default, |scratch, w| {
                let t = pass.merge_vertex(w, scratch);
                nanos.fetch_add(t, Ordering::Relaxed);
            });
        for w in &mut work {
            if let Some(p) = w.partial.take() {
                self.partials.put(w.object, w.vertex, p);
            }
        }
        self.cache.store_merged(work, self.config.fidelity);
        let threads = rayon::current_num_threads().max(1) as f64;
        (count, nanos.into_inner() as f64 * 1e-9 / threads)
    }

    /// What every merge of the engine's scene as it is now reads; `dragged` is the
    /// object whose partial products the merges keep.
    pub(super) fn merge_pass(&self, dragged: Option<usize>) -> MergePass<'_> {
        MergePass {
            tree: &self.tree,
            objects: &self.objects,
            config: self.config,
            ground_svc: &self.ground.streams,
            grounds: grounds_by_frame(&self.objects, self.config.frames),
            common: frame::common_frame(&self.objects, self.config.frames),
            maps: &self.maps,
            dragged,
        }
    }
}

impl MergePass<'_> {
    /// Merges the cut of `at` from all its inputs into `out`, in its frame, which it
    /// returns.
    pub(super) fn merge_all(
        &self,
        at: &Receiver<'_>,
        scratch: &mut Scratch,
        out: &mut MergedCut,
    ) -> Quat {
        let n = self.config.fidelity.neighbours();
        let f = self.frame_of(at, n);
        self.merge_inputs((at, f), (First::Svc, Sources::All, n), scratch, out);
        f
    }

    /// Merges the cut of one stale vertex into its work item (what the cache holds), in
    /// the vertex's frame: from its partial product if another object is being dragged
    /// (made first if the vertex has none yet, or has one of another frame), else from
    /// all its inputs. Returns the nanoseconds spent in the merge traversal itself.
    fn merge_vertex(&self, w: &mut MergeWork, scratch: &mut Scratch) -> u64 {
        let at = Receiver::of(self.objects, w.object, w.vertex);
        let fidelity = self.config.fidelity;
        let n = fidelity.neighbours();
        let f = self.frame_of(&at, n);
        w.frame = f;
        // What the kept product holds, and what is merged with it.
        let (kept, rest) = match self.dragged {
            Some(d) if d != w.object => (Sources::AllBut(d), Sources::Only(d)),
            Some(_) if fidelity == Fidelity::Preview => (Sources::Grounds, Sources::Fields),
            _ => {
                return self.merge_inputs(
                    (&at, f),
                    (First::Svc, Sources::All, n),
                    scratch,
                    &mut w.merged,
                );
            }
        };
        let mut nanos = 0;
        if w.partial.as_ref().is_some_and(|(_, pf)| *pf != f) {
            w.partial = None;
        }
        if w.partial.is_none() {
            let (p, t) = self.make_partial((&at, f), kept, scratch);
            w.partial = Some((p, f));
            nanos += t;
        }
        let (p, _) = w.partial.as_ref().expect("made above");
        nanos
            + self.merge_inputs(
                (&at, f),
                (First::Partial(p), rest, n),
                scratch,
                &mut w.merged,
            )
    }

    /// The frame vertex `at` is merged in (`super::frame`).
    fn frame_of(&self, at: &Receiver<'_>, neighbours: Neighbours) -> Quat {
        if let Some(f) = self.common {
            return f;
        }
        let obj = &self.objects[at.object];
        if !obj.is_ground() {
            return frame::own_frame(obj, self.config.frames);
        }
        let rule = GroupRule {
            big_h: self.tree.height(),
            inside: self.config.inside,
            neighbours,
        };
        let groups = field_groups(self.objects, at, (Sources::All, rule));
        frame::ground_vertex_frame(self.objects, at.object, &groups, self.config.frames)
    }

    /// The grounds where they are now, in frame `f`.
    fn grounds_in(&self, f: Quat) -> &[(usize, PlanarOccluder)] {
        self.grounds
            .iter()
            .find(|(g, _)| *g == f)
            .map(|(_, v)| v.as_slice())
            .expect("a ground list for every frame in use")
    }

    /// The product of the SVC and the contributions `sources` takes (exact), filled back
    /// to a whole cut and packed in the merge's coding; and the traversal's nanoseconds.
    fn make_partial(
        &self,
        at: (&Receiver<'_>, Quat),
        sources: Sources,
        scratch: &mut Scratch,
    ) -> (CutStreams, u64) {
        let mut partial = std::mem::take(&mut scratch.partial);
        let nanos = self.merge_inputs(
            at,
            (First::Svc, sources, Neighbours::All),
            scratch,
            &mut partial,
        );
        let big_h = self.tree.height();
        scratch
            .filled
            .fill_from_sparse(big_h, &partial.indices, &partial.values);
        let coding = self.config.method.coding();
        let packed = CutStreams::pack(big_h, coding, ValueCoding::F32, [&scratch.filled]);
        scratch.partial = partial;
        (packed, nanos)
    }

    /// Merges `first` (group 0, alone, with zero skip) times the contributions of the
    /// objects `sources` takes — field groups and grounds' occluder cuts — into `out`,
    /// dropping zeros, in frame `f` (inputs of other frames resampled into it). The SVC
    /// and the first ground's occlusion cut are multiplied in one walk
    /// ([`PlanarOccluder::multiply`], shared by every method: a ground is not a field)
    /// and go in as one input; with nothing else to merge, that product is the result.
    /// Returns the nanoseconds spent in the traversal.
    fn merge_inputs(
        &self,
        at: (&Receiver<'_>, Quat),
        what: (First<'_>, Sources, Neighbours),
        scratch: &mut Scratch,
        out: &mut MergedCut,
    ) -> u64 {
        let (at, f) = at;
        let (first, sources, neighbours) = what;
        let big_h = self.tree.height();
        let method = self.config.method;
        let p = self.prepare(at, f, (first, sources, neighbours));
        let mut nanos = self.resample_foreign(&p, scratch);
        let Prepared {
            grounds,
            at_f,
            ground,
            native,
            svc_foreign,
            ..
        } = p;
        let Scratch {
            ground: cuts,
            op,
            filled,
            svc_ground,
            first: packed,
            pieces,
            foreign,
            ..
        } = scratch;
        op.clear();
        op.set_zero_skip(true);
        op.set_drop_zeros(true);
        op.push_group(&[1.0]);
        // Ground cuts first (they must outlive the input list).
        let skip = ground.map(|(j, _)| *j);
        cuts.fill(self.tree, method.coding(), grounds, (&at_f, sources, skip));
        let mut inputs: Vec<AnyCutRef<'_>> = Vec::with_capacity(1 + 8 * self.objects.len());
        let turned = foreign.packed.as_ref().map(CutStreams::view);
        let own = &self.objects[at.object];
        let svc = match (first, &own.kind) {
            (First::Partial(p), _) => p.view().cut(0),
            (First::Svc, ObjectKind::Mesh { .. }) if svc_foreign => {
                turned.expect("resampled above").cut(0)
            }
            (First::Svc, ObjectKind::Mesh { data, .. }) => data.svc(at.vertex),
            (First::Svc, ObjectKind::Ground { .. }) => self.ground_svc.view().cut(0),
        };
        inputs.push(svc);
        for g in &native {
            inputs.extend_from_slice(&g.cuts);
            op.push_group(&g.weights);
        }
        if let Some(t) = turned {
            for k in usize::from(svc_foreign)..t.len() {
                inputs.push(t.cut(k));
                op.push_group(&[1.0]);
            }
        }
        for g in cuts.packed() {
            inputs.push(g);
            op.push_group(&[1.0]);
        }
        if let Some((_, occluder)) = ground {
            let x = (at_f.x, at_f.normal);
            occluder.multiply(self.tree, x, svc, (svc_ground, pieces));
            if inputs.len() == 1 {
                std::mem::swap(out, svc_ground);
                return nanos;
            }
            filled.fill_from_sparse(big_h, &svc_ground.indices, &svc_ground.values);
            let p = packed.get_or_insert_with(|| {
                CutStreams::pack(big_h, method.coding(), ValueCoding::F32, [])
            });
            p.clear();
            p.push(filled);
            inputs[0] = p.view().cut(0);
        }
        let t = Instant::now();
        traverse(method, big_h, &inputs, op, out);
        nanos += t.elapsed().as_nanos() as u64;
        nanos
    }
}

/// Runs `method`'s traversal over `inputs` (all in the coding it reads), in stages when
/// there are more than one traversal takes (many objects' fields at one vertex:
/// [`StagedMerge`]).
fn traverse(
    method: MergeMethod,
    big_h: u32,
    inputs: &[AnyCutRef<'_>],
    op: &mut MergeOp,
    out: &mut MergedCut,
) {
    let staged = StagedMerge {
        big_h,
        coding: method.coding(),
    };
    staged.run(inputs, op, out, |i, o, r| {
        traverse_once(method, big_h, i, o, r)
    });
}

/// One traversal of `method` over at most [`viscut_core::merge::MAX_INPUTS`] inputs.
fn traverse_once(
    method: MergeMethod,
    big_h: u32,
    inputs: &[AnyCutRef<'_>],
    op: &MergeOp,
    out: &mut MergedCut,
) {
    match method {
        MergeMethod::Counter | MergeMethod::CounterLiteral => {
            let h: Vec<HeightCutRef<'_>> = inputs
                .iter()
                .map(|c| match c {
                    AnyCutRef::Height(h) => *h,
                    AnyCutRef::Index(_) => unreachable!("checked at construction"),
                })
                .collect();
            if method == MergeMethod::Counter {
                counter_merge(big_h, &h, op, out);
            } else {
                counter_merge_literal(big_h, &h, op, out);
            }
        }
        MergeMethod::Overlap => {
            let x: Vec<IndexCutRef<'_>> = inputs
                .iter()
                .map(|c| match c {
                    AnyCutRef::Index(x) => *x,
                    AnyCutRef::Height(_) => unreachable!("checked at construction"),
                })
                .collect();
            overlap_merge(big_h, &x, op, out);
        }
    }
}
