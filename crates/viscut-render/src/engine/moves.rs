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
//! A vertex that keeps its merged cut is still shaded again if it moved (the view
//! direction changed): the cache re-shades every vertex of the moved object.

use glam::Vec3;
use viscut_core::occluder::OcclusionKey;

use super::field_group::{GroupRule, contributes};
use super::object::{Object, ObjectKind, Receiver};

/// A move of object `moved` from translation `old` to where it is now.
pub(super) struct MoveChanges<'a> {
    /// The objects, the moved one at its new place.
    pub objects: &'a [Object],
    /// The moved object.
    pub moved: usize,
    /// Its translation before the move.
    pub old: Vec3,
    /// How field groups are formed.
    pub rule: GroupRule,
}

impl MoveChanges<'_> {
    /// Whether the merged cut of vertex v of object j changes.
    pub(super) fn changes(&self, j: usize, v: usize) -> bool {
        let at = Receiver::of(self.objects, j, v);
        if j != self.moved {
            let d = &self.objects[self.moved];
            return match &d.kind {
                ObjectKind::Ground { occluder } => {
                    let a = occluder.translated(self.old).occlusion_key(at.x, at.normal);
                    let b = occluder
                        .translated(d.translation)
                        .occlusion_key(at.x, at.normal);
                    a != b || a == OcclusionKey::Position
                }
                ObjectKind::Mesh { .. } => {
                    contributes(d, self.old, &at, self.rule)
                        || contributes(d, d.translation, &at, self.rule)
                }
            };
        }
        let before = Receiver {
            x: at.x - self.objects[j].translation + self.old,
            ..at
        };
        self.objects.iter().enumerate().any(|(k, o)| {
            k != j
                && match &o.kind {
                    ObjectKind::Ground { occluder } => {
                        let g = occluder.translated(o.translation);
                        let a = g.occlusion_key(before.x, before.normal);
                        let b = g.occlusion_key(at.x, at.normal);
                        a != b || a == OcclusionKey::Position
                    }
                    ObjectKind::Mesh { .. } => {
                        contributes(o, o.translation, &before, self.rule)
                            || contributes(o, o.translation, &at, self.rule)
                    }
                }
        })
    }
}
