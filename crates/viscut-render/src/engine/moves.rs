//! What a move changes (`../shared/design/METHOD.md`, "Rendering"): the per-vertex rule
//! by which the cache marks merges stale when object d moves from t to t'.
//!
//! A vertex's merged cut is a function of its inputs alone, so it stays valid exactly
//! when every input is the same before and after:
//!
//! - **A vertex of another object** (inside d's field's range before or after: the
//!   cache's first test) changes only through d's contribution, which is the same when
//!   d contributes nothing both times: the lookup misses d's field (or ground field), or
//!   finds its cuts visible everywhere. If d is a ground, its occlusion cut at the
//!   vertex must be the same before and after, as below.
//! - **A vertex of d itself** moves with d. Its SVC is d's own; every other mesh j
//!   contributes nothing before and after, or the vertex is stale; and every ground's
//!   occlusion cut must be the same before and after: nothing in view both times, or a
//!   whole plane ([`viscut_core::occluder::OcclusionKey`]) seen from the same side. A
//!   ground's rectangle in view always changes the cut: its outline moves relative to
//!   the vertex.
//!
//! A turn (a change of rotation, issue 15) is a move too: d's own vertices are all stale
//! (their frame, or the grounds and other objects seen from it, turned), and another
//! object's vertex is stale where d contributes to it before or after — which is also
//! what decides a ground vertex's frame (`super::frame`).
//!
//! A vertex that keeps its merged cut is still shaded again if it moved (the view
//! direction changed): the cache re-shades every vertex of the moved object.

use viscut_core::occluder::{OcclusionKey, PlanarOccluder};

use super::field_group::{GroupRule, contributes};
use super::ground::placed_grounds;
use super::object::{Object, ObjectKind, Pose, Receiver};

/// A move of object `moved` from pose `old` to where it is now, with what every
/// vertex's test reads made once: the grounds where they are, and the moved object's
/// occluder before and after if it is a ground.
pub(super) struct MoveChanges<'a> {
    objects: &'a [Object],
    moved: usize,
    old: Pose,
    rule: GroupRule,
    /// The grounds where they are now, with their indices.
    grounds: Vec<(usize, PlanarOccluder)>,
    /// The moved object's occluder before and after the move, if it is a ground.
    moved_ground: Option<(PlanarOccluder, PlanarOccluder)>,
}

/// Whether an occlusion cut with key `a` before and `b` after may differ.
fn changed(a: OcclusionKey, b: OcclusionKey) -> bool {
    a != b || a == OcclusionKey::Position
}

impl<'a> MoveChanges<'a> {
    /// The move of `objects[moved]` (now at its new place) from pose `old`.
    pub(super) fn new(objects: &'a [Object], moved: usize, old: Pose, rule: GroupRule) -> Self {
        let d = &objects[moved];
        let place = |o: &PlanarOccluder, p: Pose| o.rotated(p.rotation).translated(p.translation);
        let moved_ground = match &d.kind {
            ObjectKind::Ground { occluder } => {
                Some((place(occluder, old), place(occluder, d.pose())))
            }
            ObjectKind::Mesh { .. } => None,
        };
        Self {
            objects,
            moved,
            old,
            rule,
            grounds: placed_grounds(objects),
            moved_ground,
        }
    }

    /// Whether the merged cut of vertex v of object j changes.
    pub(super) fn changes(&self, j: usize, v: usize) -> bool {
        let at = Receiver::of(self.objects, j, v);
        if j != self.moved {
            let d = &self.objects[self.moved];
            return match &self.moved_ground {
                Some((before, after)) => changed(
                    before.occlusion_key(at.x, at.normal),
                    after.occlusion_key(at.x, at.normal),
                ),
                None => {
                    contributes(d, self.old, &at, self.rule)
                        || contributes(d, d.pose(), &at, self.rule)
                }
            };
        }
        if self.objects[j].rotation != self.old.rotation {
            return true;
        }
        let before = Receiver {
            x: at.x - self.objects[j].translation + self.old.translation,
            ..at
        };
        let ground_changes = self.grounds.iter().any(|(k, g)| {
            *k != j
                && changed(
                    g.occlusion_key(before.x, before.normal),
                    g.occlusion_key(at.x, at.normal),
                )
        });
        ground_changes
            || self.objects.iter().enumerate().any(|(k, o)| {
                k != j
                    && matches!(o.kind, ObjectKind::Mesh { .. })
                    && (contributes(o, o.pose(), &before, self.rule)
                        || contributes(o, o.pose(), &at, self.rule))
            })
    }
}
