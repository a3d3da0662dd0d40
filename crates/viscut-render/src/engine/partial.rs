//! Partial products while one object is dragged (`../shared/design/METHOD.md`,
//! "Rendering", step 2).
//!
//! Vertex x of object i merges the product of its inputs: its SVC, the occluder cut of
//! every ground and the field group S_j(x) of every other object j. When object d moves,
//! of the inputs of a vertex x of another object only d's part changes: S_d(x), or d's
//! occluder cut if d is a ground. The product is associative, so
//!
//! ```text
//!     P_x = SVC_x · Π_{inputs of x not from d}        (kept per vertex)
//!     merged(x) = P_x · S_d(x)                          (at every move of d)
//! ```
//!
//! and a move of d merges two factors at such a vertex instead of all of them; the
//! grounds' exact cuts of that vertex, in P_x, are not made again. P_x is merged with zero
//! skip and dropped zeros, then filled back to a whole cut with zero nodes
//! ([`viscut_core::cut::Cut::fill_from_sparse`]) and packed in the merge's coding; the
//! second merge takes it as input 0, alone in its group, so zero skip skips wherever P_x
//! is 0. The nonzero nodes are those of one merge of every input, their values equal to
//! float rounding (the product is taken in another order), as for
//! [`viscut_core::merge::StagedMerge`]. The moved object's own vertices are merged in
//! full: all their inputs move with them.
//!
//! Under a drag's preview ([`super::Fidelity::Preview`]) d's own vertices keep a product
//! too: their SVC times the grounds' exact cuts, made at the first preview move and
//! reused (approximately: d has moved on since) until an exact merge of the vertex, which
//! drops it.
//!
//! P_x stays valid while d is the last object moved and the merge itself is unchanged:
//! a move of another object, or a change of the merge, drops every P_x. Each P_x is made
//! the first time a move of d makes x stale.

use glam::Quat;
use viscut_core::cut::CutStreams;

use super::object::Object;

/// The partial products P_x of the object being dragged, per object and vertex.
pub(super) struct PartialProducts {
    /// The object whose moves they serve (`None`: none kept).
    dragged: Option<usize>,
    /// P_x per object and vertex, packed as one cut, with the frame it is in
    /// (`super::frame`; `None`: not made yet).
    cuts: Vec<Vec<Option<(CutStreams, Quat)>>>,
}

impl PartialProducts {
    /// None kept, for `objects`.
    pub(super) fn new(objects: &[Object]) -> Self {
        Self {
            dragged: None,
            cuts: objects
                .iter()
                .map(|o| vec![None; o.mesh.positions.len()])
                .collect(),
        }
    }

    /// The object whose moves the kept products serve.
    pub(super) fn dragged(&self) -> Option<usize> {
        self.dragged
    }

    /// Object `d` moves: the products of another object's moves are dropped.
    pub(super) fn begin_move(&mut self, d: usize) {
        if self.dragged != Some(d) {
            self.clear();
            self.dragged = Some(d);
        }
    }

    /// Drops every product (the merge changed).
    pub(super) fn clear(&mut self) {
        self.dragged = None;
        for c in self.cuts.iter_mut().flatten() {
            *c = None;
        }
    }

    /// Takes P_x of vertex v of object i out (`None` if not made).
    pub(super) fn take(&mut self, i: usize, v: usize) -> Option<(CutStreams, Quat)> {
        self.cuts[i][v].take()
    }

    /// Puts P_x of vertex v of object i back.
    pub(super) fn put(&mut self, i: usize, v: usize, p: (CutStreams, Quat)) {
        self.cuts[i][v] = Some(p);
    }

    /// Number of products kept and their bytes.
    pub(super) fn footprint(&self) -> (usize, usize) {
        self.cuts
            .iter()
            .flatten()
            .flatten()
            .fold((0, 0), |(n, b), (c, _)| (n + 1, b + c.bytes()))
    }
}
