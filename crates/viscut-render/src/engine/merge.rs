//! The per-vertex merge (`../shared/design/METHOD.md`, "Rendering", step 2, and "The cut
//! merge"): x's SVC (group 0, alone, with zero skip) times the field groups of the other
//! objects ([`super::field_group`]) and the grounds' occluder cuts ([`super::ground`]), in
//! one counter merge; nodes whose value is 0 are dropped. The result goes to the cache.
//!
//! The merge can be any of the three traversals ([`MergeMethod`]): ours, the paper's
//! literal counter merge, or the overlap search of \[2\] on index-coded data; the same
//! engine runs both sides of the benchmark.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use glam::Vec3;
use rayon::prelude::*;
use viscut_core::cut::{AnyCutRef, CutStreams, HeightCutRef, IndexCutRef};
use viscut_core::merge::{
    MergeOp, MergedCut, StagedMerge, counter_merge, counter_merge_literal, overlap_merge,
};
use viscut_core::occluder::PlanarOccluder;
use viscut_core::tree::DirectionTree;

use super::Engine;
use super::field_group::{GroupRule, InsidePoints, push_field_groups};
use super::ground::{GroundCuts, placed_grounds};
use super::method::MergeMethod;
use super::object::{Object, ObjectKind, Receiver};

/// How an engine merges: the traversal and what the field lookup does with points
/// inside an object.
#[derive(Clone, Copy, Debug)]
pub(super) struct MergeConfig {
    /// The traversal.
    pub method: MergeMethod,
    /// Sample points inside an object.
    pub inside: InsidePoints,
}

/// Per-thread buffers of a merge.
#[derive(Default)]
struct Scratch {
    ground: GroundCuts,
    op: MergeOp,
}

/// What every vertex merge of one update reads.
struct MergePass<'a> {
    tree: &'a DirectionTree,
    objects: &'a [Object],
    config: MergeConfig,
    ground_svc: &'a CutStreams,
    /// The grounds where they are now, once for all vertices.
    grounds: Vec<(usize, PlanarOccluder)>,
}

impl Engine {
    /// Re-merges the stale vertices; returns how many, and the time spent in the merge
    /// traversal proper (summed over threads, divided by the thread count: its share of
    /// the wall-clock time, without field lookups and ground cuts, which every method
    /// shares).
    pub(super) fn merge_stale(&mut self) -> (usize, f64) {
        let mut work = self.cache.take_stale();
        let count = work.len();
        let pass = MergePass {
            tree: &self.tree,
            objects: &self.objects,
            config: self.config,
            ground_svc: &self.ground.streams,
            grounds: placed_grounds(&self.objects),
        };
        let nanos = AtomicU64::new(0);
        work.par_iter_mut()
            .for_each_init(Scratch::default, |scratch, (i, v, out)| {
                let t = pass.merge_vertex(*i, *v, scratch, out);
                nanos.fetch_add(t, Ordering::Relaxed);
            });
        self.cache.store_merged(work);
        let threads = rayon::current_num_threads().max(1) as f64;
        (count, nanos.into_inner() as f64 * 1e-9 / threads)
    }
}

impl MergePass<'_> {
    /// Merges the cut of vertex v of object i into `out` (what the cache holds); returns
    /// the nanoseconds spent in the merge traversal itself.
    fn merge_vertex(&self, i: usize, v: usize, scratch: &mut Scratch, out: &mut MergedCut) -> u64 {
        let big_h = self.tree.height();
        let obj = &self.objects[i];
        let x = obj.mesh.positions[v] + obj.translation;
        let op = &mut scratch.op;
        op.clear();
        op.set_zero_skip(true);
        op.set_drop_zeros(true);
        op.push_group(&[1.0]);
        // Ground cuts first (they must outlive the input list). Only the part above the
        // vertex's tangent plane matters: the SVC is 0 below it.
        let normal = match obj.kind {
            ObjectKind::Mesh { .. } => Some(obj.mesh.normals[v]),
            ObjectKind::Ground { .. } => Some(Vec3::Y),
        };
        let at = Receiver {
            object: i,
            kind: &obj.kind,
            x,
            normal,
        };
        let method = self.config.method;
        scratch
            .ground
            .fill(self.tree, method.coding(), &self.grounds, &at);
        let mut inputs: Vec<AnyCutRef<'_>> = Vec::with_capacity(1 + 8 * self.objects.len());
        inputs.push(match &obj.kind {
            ObjectKind::Mesh { data, .. } => data.svc(v),
            ObjectKind::Ground { .. } => self.ground_svc.view().cut(0),
        });
        let rule = GroupRule {
            big_h,
            inside: self.config.inside,
        };
        push_field_groups(self.objects, &at, rule, &mut inputs, op);
        for g in scratch.ground.packed() {
            inputs.push(g.view().cut(0));
            op.push_group(&[1.0]);
        }
        let t = Instant::now();
        traverse(method, big_h, &inputs, op, out);
        t.elapsed().as_nanos() as u64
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
