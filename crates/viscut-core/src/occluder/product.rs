//! A cut times a planar occluder's exact occlusion cut, in one walk.
//!
//! A vertex's SVC times a ground's occlusion cut G(x) (METHOD.md, "The cut merge": the
//! product of two cuts is their common refinement, node values multiplied) needs G only
//! inside the SVC's nonzero nodes (zero skip). [`PlanarOccluder::multiply`] walks the SVC
//! and the tree together: at a tree node holding several SVC nodes it classifies the node
//! against the polygon ([`super::Silhouette::classify`]); wholly visible or wholly blocked,
//! the SVC nodes inside are copied times 1 or left out; mixed, it goes down both children.
//! At an SVC node itself it makes G's cut of that node's span, as [`PlanarOccluder::cut_above`]
//! would make it there, and emits the SVC's value times each of G's nodes. The result is
//! the merge of the two cuts with zero skip and dropped zeros, node for node and value
//! for value (G's values are 0 or 1, so v·g is exact); but G's outline is walked only
//! where the SVC is nonzero and finer than G, and no merge traversal runs.

use glam::Vec3;

use super::PlanarOccluder;
use super::silhouette::Silhouette;
use crate::cut::{AnyCutRef, Cut};
use crate::merge::MergedCut;
use crate::select::NodeClass;
use crate::tree::{DirectionTree, index_height, node_index};

/// A cut's nodes in leaf order: the current node's position, first leaf, height and
/// value.
struct Cursor<'c> {
    cut: AnyCutRef<'c>,
    big_h: u32,
    p: usize,
    start: u32,
    h: u32,
    v: f32,
}

impl<'c> Cursor<'c> {
    fn new(cut: AnyCutRef<'c>, big_h: u32) -> Self {
        let mut c = Self {
            cut,
            big_h,
            p: 0,
            start: 0,
            h: 0,
            v: 0.0,
        };
        c.load();
        c
    }

    #[inline]
    fn load(&mut self) {
        match &self.cut {
            AnyCutRef::Height(c) => {
                self.h = c.height(self.p);
                self.v = c.value(self.p);
            }
            AnyCutRef::Index(c) => {
                self.h = index_height(self.big_h, c.index(self.p));
                self.v = c.value(self.p);
            }
        }
    }

    #[inline]
    fn advance(&mut self) {
        self.start += 1u32 << self.h;
        self.p += 1;
        if self.p < self.cut.len() {
            self.load();
        }
    }
}

/// The walk's state: the silhouette, the SVC's cursor, the output and G's buffer.
struct Walk<'w, 's, 'c> {
    sil: &'w Silhouette<'s>,
    big_h: u32,
    cur: Cursor<'c>,
    out: &'w mut MergedCut,
    g: &'w mut Cut,
}

impl Walk<'_, '_, '_> {
    #[inline]
    fn emit(&mut self, i: u32, value: f32) {
        self.out.push_nonzero(i, value);
    }

    /// Tree node i (height h, first leaf s), where the SVC's current node starts at s
    /// and is no coarser than i.
    fn node(&mut self, i: u32, h: u32, s: u32) {
        if self.cur.h == h {
            let v = self.cur.v;
            if v != 0.0 {
                self.svc_node(i, h, s, v);
            }
            self.cur.advance();
            return;
        }
        match self.sil.classify(i) {
            NodeClass::Uniform(g) => self.copy_span(s + (1u32 << h), g),
            NodeClass::Mixed => {
                self.node(2 * i + 1, h - 1, s);
                self.node(2 * i + 2, h - 1, s + (1u32 << (h - 1)));
            }
        }
    }

    /// An SVC node i of value v ≠ 0: v times G's nodes in its span.
    fn svc_node(&mut self, i: u32, h: u32, s: u32, v: f32) {
        if h == 0 {
            let g = self.sil.leaf(s);
            self.emit(i, v * g);
            return;
        }
        match self.sil.classify(i) {
            NodeClass::Uniform(g) => self.emit(i, v * g),
            NodeClass::Mixed => {
                self.sil.cut(i, self.g);
                let mut offset = s;
                for k in 0..self.g.len() {
                    let (gh, gv) = (self.g.heights()[k] as u32, self.g.values()[k]);
                    let index = node_index(self.big_h, gh, offset);
                    offset += 1u32 << gh;
                    self.emit(index, v * gv);
                }
            }
        }
    }

    /// The SVC's nodes up to leaf `end`, times g.
    fn copy_span(&mut self, end: u32, g: f32) {
        if g == 0.0 {
            while self.cur.start < end {
                self.cur.advance();
            }
            return;
        }
        while self.cur.start < end {
            let (h, start, v) = (self.cur.h, self.cur.start, self.cur.v);
            self.emit(node_index(self.big_h, h, start), v * g);
            self.cur.advance();
        }
    }
}

impl PlanarOccluder {
    /// `svc` (a cut of `tree`) times this polygon's occlusion cut at x above x's tangent
    /// plane ([`PlanarOccluder::cut_above`]), with zero skip and dropped zeros, into `out`
    /// (cleared first): what a merge of the two gives, without making the whole
    /// occlusion cut (see the module docs). `at` is x and its normal; `out` holds the
    /// result and a buffer for the occlusion cut's pieces. A horizontal ground seen from
    /// above goes through the gnomonic projection (`projected.rs`,
    /// [`PlanarOccluder::is_projected_at`]), as `cut_above` then does too.
    pub fn multiply(
        &self,
        tree: &DirectionTree,
        at: (Vec3, Option<Vec3>),
        svc: AnyCutRef<'_>,
        out: (&mut MergedCut, &mut Cut),
    ) {
        let (out, g) = out;
        if let Some((poly, h)) = self.projection(at.0, at.1) {
            return super::projected::multiply(poly, tree, (at, h), svc, (out, g));
        }
        out.clear();
        let big_h = tree.height();
        let mut cur = Cursor::new(svc, big_h);
        let Some(sil) = Silhouette::new(self, tree, at.0, at.1) else {
            // Nothing blocked where it matters: the SVC's nonzero nodes.
            while (cur.p) < cur.cut.len() {
                if cur.v != 0.0 {
                    out.indices.push(node_index(big_h, cur.h, cur.start));
                    out.values.push(cur.v);
                }
                cur.advance();
            }
            return;
        };
        let mut walk = Walk {
            sil: &sil,
            big_h,
            cur,
            out,
            g,
        };
        walk.node(0, big_h, 0);
    }
}
