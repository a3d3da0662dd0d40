//! A cut times a horizontal ground's occlusion cut, through the gnomonic projection
//! (issue 12; BENCHMARKS §30).
//!
//! Seen from a point x at height h above the plane y = y₀, a convex polygon of that plane
//! with corners p_k blocks exactly the directions whose gnomonic points q(ω)
//! ([`crate::gnomonic`]) lie in the convex polygon R with corners (p_k − x)_{xz}/h (the
//! projection maps the plane's lines to lines). For an unturned ground, an axis-aligned
//! rectangle [x₀, x₁] × [z₀, z₁], R is the rectangle [(x₀ − x_x)/h, (x₁ − x_x)/h] ×
//! [(z₀ − x_z)/h, (z₁ − x_z)/h]; for a turned one, the intersection of its edges'
//! half-planes e·q ≥ c. The walk is [`super::product`]'s, with two cheaper
//! classifications:
//!
//! - a node higher than a block (2^6 leaves) is tested by its leaves' bounding box in the
//!   projection: inside R, every leaf is blocked (V = 0); outside R (beyond one edge),
//!   every leaf is visible (V = 1); four comparisons for a rectangle, four products per
//!   edge for a polygon (the box's least and greatest e·q), with a small safety gap;
//! - a node within a block is decided by the block's leaf mask (bit s: leaf s visible),
//!   made once for the block's 64 leaves when the walk first needs it, in a loop without
//!   branches: the node is uniform iff its bits are.
//!
//! [`PlanarOccluder::cut_above`] makes the same occlusion cut the same way (so that a
//! product taken in another order, as the engine's partial products take it, is the
//! same). The occlusion function is the polygon's own at every leaf (q(ω) ∈ R,
//! closed), with one "don't care": a node whose cone lies wholly
//! below x's tangent plane, where every SVC is 0, counts as visible. Every claim of a
//! uniform node is exact, so the occlusion cut inside an SVC node is the zero-threshold
//! cut of that function (two uniform siblings of equal value are merged, as
//! [`crate::select::classifier_cut`] merges them), and the product is the merge of the
//! SVC with it, zeros dropped.

use glam::Vec3;

use super::horizontal::{HorizontalPolygon, Region};
use super::silhouette::Silhouette;
use super::{ON_PLANE, PlanarOccluder};
use crate::cut::{AnyCutRef, Cut};
use crate::merge::MergedCut;
use crate::select::NodeClass;
use crate::tree::{DirectionTree, node_index};

/// log2 of a block's leaves (the leaf mask is one u64).
const BLOCK_LOG2: u32 = 6;

/// The polygon as seen from one point above it: its region R in the projection plane,
/// the tangent plane, and the current block's mask.
struct View<'t> {
    tree: &'t DirectionTree,
    r: Region,
    normal: Option<Vec3>,
    block_h: u32,
    block: u32,
    mask: u64,
}

impl View<'_> {
    /// Leaf s's bit: 1 where it is visible.
    #[inline]
    fn leaf_bit(&mut self, s: u32) -> u64 {
        let m = self.block_mask(s >> self.block_h);
        (m >> (s & ((1 << self.block_h) - 1))) & 1
    }

    /// The mask of block b (bit k: leaf b·2^block_h + k visible), made once.
    #[inline]
    fn block_mask(&mut self, b: u32) -> u64 {
        if self.block != b {
            self.block = b;
            self.mask = self.make_mask(b);
        }
        self.mask
    }

    /// Block b's mask (without branches per leaf for a rectangle).
    fn make_mask(&self, b: u32) -> u64 {
        let len = 1usize << self.block_h;
        let start = b as usize * len;
        let g = self.tree.gnomonic();
        let qx = &g.leaf_qx()[start..start + len];
        let qz = &g.leaf_qz()[start..start + len];
        let mut m = 0u64;
        match self.r {
            // The same test as `Region::contains`, written out so that it vectorises
            // (a polygon's loop below is not free of branches).
            Region::Rect([x0, z0, x1, z1]) => {
                for k in 0..len {
                    let inside = (qx[k] >= x0) & (qx[k] <= x1) & (qz[k] >= z0) & (qz[k] <= z1);
                    m |= u64::from(!inside) << k;
                }
            }
            r @ Region::Convex { .. } => {
                for k in 0..len {
                    m |= u64::from(!r.contains(qx[k], qz[k])) << k;
                }
            }
        }
        m
    }

    /// Node i (height h, first leaf s): uniform where every leaf is visible (or the node
    /// is wholly below the tangent plane) or every leaf blocked, else mixed.
    #[inline]
    fn classify(&mut self, i: u32, h: u32, s: u32) -> NodeClass {
        if let Some(n) = self.normal {
            let [ax, ay, az, bound] = self.tree.node_cone_bounds()[i as usize];
            if n.dot(Vec3::new(ax, ay, az)) <= -bound {
                return NodeClass::Uniform(1.0);
            }
        }
        if h <= self.block_h {
            let m = self.block_mask(s >> self.block_h);
            let len = 1u32 << h;
            let full = if len == 64 {
                u64::MAX
            } else {
                (1u64 << len) - 1
            };
            let bits = (m >> (s & ((1 << self.block_h) - 1))) & full;
            return match bits {
                0 => NodeClass::Uniform(0.0),
                b if b == full => NodeClass::Uniform(1.0),
                _ => NodeClass::Mixed,
            };
        }
        let b = self.tree.gnomonic().node_boxes()[i as usize];
        match self.r.classify_box(b) {
            Some(g) => NodeClass::Uniform(g),
            None => NodeClass::Mixed,
        }
    }
}

/// The walk's state: the view, the SVC decoded (heights and values in leaf order), its
/// current node and first leaf, and the output.
struct Walk<'w, 't> {
    view: View<'t>,
    big_h: u32,
    hs: &'w [u8],
    vs: &'w [f32],
    p: usize,
    start: u32,
    out: &'w mut MergedCut,
}

impl Walk<'_, '_> {
    /// Tree node i (height h, first leaf s), where the SVC's current node starts at s
    /// and is no coarser than i.
    fn node(&mut self, i: u32, h: u32, s: u32) {
        if u32::from(self.hs[self.p]) == h {
            let v = self.vs[self.p];
            if v != 0.0 {
                self.occlusion(i, h, s, v);
            }
            self.p += 1;
            self.start += 1u32 << h;
            return;
        }
        match self.view.classify(i, h, s) {
            NodeClass::Uniform(g) => self.copy_span(s + (1u32 << h), g),
            NodeClass::Mixed => {
                self.node(2 * i + 1, h - 1, s);
                self.node(2 * i + 2, h - 1, s + (1u32 << (h - 1)));
            }
        }
    }

    /// The SVC's nodes up to leaf `end`, times g (0 or 1): skipped, or copied with
    /// their zeros dropped.
    #[inline]
    fn copy_span(&mut self, end: u32, g: f32) {
        let (first, mut p, mut start) = (self.p, self.p, self.start);
        while start < end {
            start += 1u32 << self.hs[p];
            p += 1;
        }
        if g != 0.0 {
            self.copy_nodes(first..p, self.start);
        }
        (self.p, self.start) = (p, start);
    }

    /// Appends the SVC's nodes `range` (the first starting at leaf `start`), zeros
    /// dropped: all of them first, then compacted in place without a branch on the
    /// value (SVC values alternate too irregularly for one to be predicted; §27).
    fn copy_nodes(&mut self, range: std::ops::Range<usize>, mut start: u32) {
        let big_h = self.big_h;
        let base = self.out.len();
        let (hs, vs) = (&self.hs[range.clone()], &self.vs[range]);
        self.out.indices.extend(hs.iter().map(|&h| {
            let i = node_index(big_h, u32::from(h), start);
            start += 1u32 << h;
            i
        }));
        self.out.values.extend_from_slice(vs);
        let idx = &mut self.out.indices[base..];
        let val = &mut self.out.values[base..];
        let mut w = 0;
        for r in 0..idx.len() {
            let (i, v) = (idx[r], val[r]);
            idx[w] = i;
            val[w] = v;
            w += usize::from(v != 0.0);
        }
        self.out.indices.truncate(base + w);
        self.out.values.truncate(base + w);
    }

    /// v (an SVC node's value, ≠ 0) times the occlusion cut of node i's span: its
    /// zero-threshold cut, zeros dropped.
    fn occlusion(&mut self, i: u32, h: u32, s: u32, v: f32) {
        if h == 0 {
            let g = self.view.leaf_bit(s) as f32;
            self.out.push_nonzero(i, v * g);
            return;
        }
        match self.view.classify(i, h, s) {
            NodeClass::Uniform(g) => self.out.push_nonzero(i, v * g),
            NodeClass::Mixed => {
                let before = self.out.len();
                self.occlusion(2 * i + 1, h - 1, s, v);
                self.occlusion(2 * i + 2, h - 1, s + (1u32 << (h - 1)), v);
                // Both children wholly visible (a box that met R without a leaf in it):
                // the zero-threshold cut keeps their parent.
                let o = &mut *self.out;
                if o.len() == before + 2
                    && o.indices[before] == 2 * i + 1
                    && o.indices[before + 1] == 2 * i + 2
                {
                    o.indices.truncate(before);
                    o.values.truncate(before);
                    o.push_nonzero(i, v);
                    #[cfg(test)]
                    tests::SIBLING_MERGES.with(|m| m.set(m.get() + 1));
                }
            }
        }
    }
}

impl<'t> View<'t> {
    /// `poly` seen from x (with its normal) at height h above it.
    fn new(
        poly: &HorizontalPolygon,
        tree: &'t DirectionTree,
        at: (Vec3, Option<Vec3>),
        h: f32,
    ) -> Self {
        debug_assert!(h > ON_PLANE);
        Self {
            tree,
            r: poly.seen_from(at.0, h),
            normal: at.1,
            block_h: BLOCK_LOG2.min(tree.height()),
            block: u32::MAX,
            mask: 0,
        }
    }

    /// The occlusion cut of node i's span (height h, first leaf s) into `out`: its
    /// zero-threshold cut, two uniform siblings of equal value merged.
    fn cut(&mut self, i: u32, h: u32, s: u32, out: &mut Cut) {
        if h == 0 {
            out.push(0, self.leaf_bit(s) as f32);
            return;
        }
        match self.classify(i, h, s) {
            NodeClass::Uniform(g) => out.push(h as u8, g),
            NodeClass::Mixed => {
                let before = out.len();
                self.cut(2 * i + 1, h - 1, s, out);
                self.cut(2 * i + 2, h - 1, s + (1u32 << (h - 1)), out);
                let (hs, vs) = (out.heights(), out.values());
                if out.len() == before + 2
                    && u32::from(hs[before]) == h - 1
                    && u32::from(hs[before + 1]) == h - 1
                    && vs[before] == vs[before + 1]
                {
                    let v = vs[before];
                    out.truncate(before);
                    out.push(h as u8, v);
                }
            }
        }
    }
}

/// `svc` times `poly`'s occlusion cut at `at` (x, at height h above the plane, and its
/// normal), into `out` (cleared first); `decoded` holds the SVC decoded. See the module
/// docs.
pub(super) fn multiply(
    poly: &HorizontalPolygon,
    tree: &DirectionTree,
    at: ((Vec3, Option<Vec3>), f32),
    svc: AnyCutRef<'_>,
    out: (&mut MergedCut, &mut Cut),
) {
    let (out, decoded) = out;
    out.clear();
    let big_h = tree.height();
    svc.decode_into(big_h, decoded);
    if decoded.is_empty() {
        return;
    }
    let mut walk = Walk {
        view: View::new(poly, tree, at.0, at.1),
        big_h,
        hs: decoded.heights(),
        vs: decoded.values(),
        p: 0,
        start: 0,
        out,
    };
    walk.node(0, big_h, 0);
}

/// `poly`'s occlusion cut at `at` (x, at height h above the plane, and its normal), the
/// cut [`multiply`] multiplies with, into `out` (cleared first).
pub(super) fn occlusion_cut(
    poly: &HorizontalPolygon,
    tree: &DirectionTree,
    at: ((Vec3, Option<Vec3>), f32),
    out: &mut Cut,
) {
    out.clear();
    View::new(poly, tree, at.0, at.1).cut(0, tree.height(), 0, out);
}

impl PlanarOccluder {
    /// Whether [`PlanarOccluder::multiply`] and [`PlanarOccluder::cut_above`] at x go
    /// through the gnomonic projection: the occluder is a convex polygon of at most 8
    /// corners in a horizontal plane, and x lies above it (off it by more than
    /// [`ON_PLANE`]). Where the polygon lies wholly below x's tangent plane both give
    /// the cut visible everywhere, as the cone walk does.
    pub fn is_projected_at(&self, x: Vec3) -> bool {
        self.projected_height(x).is_some()
    }

    /// The polygon and x's height above it, where the occlusion cut at x (with its
    /// normal) goes through the projection: `multiply`'s and `cut_above`'s one test.
    pub(super) fn projection(
        &self,
        x: Vec3,
        normal: Option<Vec3>,
    ) -> Option<(&HorizontalPolygon, f32)> {
        let poly = self.rect.as_ref()?;
        let h = self.projected_height(x)?;
        (!Silhouette::wholly_below(self, x, normal)).then_some((poly, h))
    }

    /// x's height above the plane if the occlusion cut at x goes through the projection.
    pub(super) fn projected_height(&self, x: Vec3) -> Option<f32> {
        self.rect.as_ref()?;
        let up: i8 = if self.normal().y > 0.0 { 1 } else { -1 };
        (self.side(x) == up).then(|| self.distance(x).abs())
    }
}

#[cfg(test)]
mod tests {
    use super::super::horizontal::Shape;
    use super::*;
    use crate::cut::{Cut, CutCoding, CutStreams, ValueCoding};
    use crate::merge::{MergeOp, counter_merge};
    use crate::select::{CutSelector, ErrorMeasure, SelectParams, classifier_cut};
    use crate::sphere::{RepulsionParams, generate_directions};
    use crate::tree::{LeafOrdering, index_first_leaf, index_height};

    thread_local! {
        /// How often the walk merged two visible siblings back into their parent.
        pub(super) static SIBLING_MERGES: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
    }

    /// The occlusion cut the module docs define, made the slow way: every leaf's q
    /// tested against R, a node uniform iff its leaves are (or wholly below the
    /// tangent plane), equal siblings merged.
    fn reference_cut(t: &DirectionTree, r: &Region, n: Vec3) -> Cut {
        let g = t.gnomonic();
        let big_h = t.height();
        let leaf = |s: u32| {
            let (qx, qz) = (g.leaf_qx()[s as usize], g.leaf_qz()[s as usize]);
            if r.contains(qx, qz) { 0.0 } else { 1.0 }
        };
        let mut out = Cut::default();
        classifier_cut(
            big_h,
            |i| {
                let [ax, ay, az, b] = t.node_cone_bounds()[i as usize];
                if n.dot(Vec3::new(ax, ay, az)) <= -b {
                    return NodeClass::Uniform(1.0);
                }
                let (h, s) = (index_height(big_h, i), index_first_leaf(big_h, i));
                let first = leaf(s);
                if (s..s + (1 << h)).all(|k| leaf(k) == first) {
                    NodeClass::Uniform(first)
                } else {
                    NodeClass::Mixed
                }
            },
            leaf,
            &mut out,
        );
        out
    }

    /// The projected product equals the counter merge of the SVC with the reference
    /// occlusion cut, node for node and bit for bit, anywhere above the ground (over
    /// it, beside it, a hair above it) for any normal; and its occlusion agrees with
    /// the ray test of [`PlanarOccluder::blocks`] at the leaves above the tangent plane
    /// but for leaves within rounding of the outline.
    #[test]
    fn the_projected_product_is_the_merge_with_the_polygons_cut() {
        // Trees whose blocks are 2^6 leaves, and smaller ones (the root a block).
        for (big_h, cases) in [(11, 320), (6, 80), (4, 80)] {
            check_products(big_h, cases);
        }
        assert!(
            SIBLING_MERGES.with(|m| m.get()) > 0,
            "a box that met R with no leaf in it"
        );
    }

    fn check_products(big_h: u32, cases: usize) {
        // The generator makes at least 2^6 directions; a smaller tree takes the first.
        let mut d = generate_directions(&RepulsionParams::with_log2_n(big_h.max(6))).unwrap();
        d.truncate(1 << big_h);
        let t = DirectionTree::build(&d, LeafOrdering::MedianSplit).unwrap();
        let big = PlanarOccluder::ground(0.0, 0.2, -0.1, 1.5, 1.0);
        // A rectangle small in the projection, whose boxes meet R without a leaf in R.
        let small = PlanarOccluder::ground(0.0, 0.4, 0.3, 0.01, 0.02);
        // Turned about +Y: a polygon tested against its edges' lines.
        let turned = big.rotated(glam::Quat::from_rotation_y(0.3));
        let turned_small = small.rotated(glam::Quat::from_rotation_y(2.0));
        let grounds = [&big, &small, &turned, &turned_small];
        let p = SelectParams {
            max_error: 0.0,
            max_solid_angle: f32::INFINITY,
            measure: ErrorMeasure::MeanAbsolute,
        };
        let mut sel = CutSelector::new(big_h);
        let mut rnd = viscut_testkit::synth::uniform(0x9e37_79b9_7f4a_7c15);
        let op = MergeOp::product(2)
            .with_zero_skip(true)
            .with_drop_zeros(true);
        let (mut mismatched, mut compared) = (0usize, 0usize);
        for case in 0..cases {
            let ground = grounds[case % 4];
            let rect = ground.rect.clone().expect("a horizontal ground");
            let lift = if case % 5 == 0 { 1e-4 } else { rnd() * 0.8 };
            let x = Vec3::new(rnd() * 5.0 - 2.5, lift + 2e-5, rnd() * 4.0 - 2.0);
            let n = Vec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5).normalize_or(Vec3::X);
            // Every seventh point has no surface: no tangent plane.
            let normal = (case % 7 != 0).then_some(n);
            let n = normal.unwrap_or(Vec3::ZERO);
            let blob = Vec3::new(rnd() - 0.5, rnd(), rnd() - 0.5).normalize_or(Vec3::Y);
            // Every third SVC is a single node: the occlusion cut is made whole.
            let svc = svc_like(&t, (n, blob), case % 3 == 0, (&mut sel, &p));
            let h = ground.projected_height(x).expect("above the ground");
            let r = rect.seen_from(x, h);
            let occ = reference_cut(&t, &r, n);
            if !Silhouette::wholly_below(ground, x, normal) {
                let mut cut = Cut::default();
                ground.cut_above(&t, x, normal, &mut cut);
                assert_eq!(
                    cut, occ,
                    "case {case}: cut_above is the occlusion multiplied"
                );
            }
            let a = CutStreams::pack(big_h, CutCoding::Height, ValueCoding::F32, [&svc]);
            let b = CutStreams::pack(big_h, CutCoding::Height, ValueCoding::F32, [&occ]);
            let mut want = MergedCut::default();
            counter_merge(big_h, &[a.height_cut(0), b.height_cut(0)], &op, &mut want);
            let (mut got, mut decoded) = (MergedCut::default(), Cut::default());
            multiply(
                &rect,
                &t,
                ((x, normal), h),
                a.view().cut(0),
                (&mut got, &mut decoded),
            );
            assert_eq!(got, want, "case {case} at {x}, normal {normal:?}");
            let (mut out, mut buf) = (MergedCut::default(), Cut::default());
            ground.multiply(&t, (x, normal), a.view().cut(0), (&mut out, &mut buf));
            if !Silhouette::wholly_below(ground, x, normal) {
                assert_eq!(out, got, "multiply goes through the projection");
            }
            let expanded = occ.expand(big_h);
            for (s, w) in t.leaf_dirs().iter().enumerate() {
                if normal.is_none_or(|n| n.dot(*w) > 1e-6) {
                    compared += 1;
                    let ray = if ground.blocks(x, *w) { 0.0 } else { 1.0 };
                    mismatched += usize::from(ray != expanded[s]);
                }
            }
        }
        assert!(
            mismatched * 10_000 <= compared,
            "{mismatched} of {compared} leaves differ from the ray test"
        );
    }

    /// An SVC-like cut: the cosine about n with a blocker about `blob`, or one node.
    fn svc_like(
        t: &DirectionTree,
        (n, blob): (Vec3, Vec3),
        whole: bool,
        (sel, p): (&mut CutSelector, &SelectParams),
    ) -> Cut {
        let f: Vec<f32> = t
            .leaf_dirs()
            .iter()
            .map(|w| {
                let c = n.dot(*w).max(0.0);
                match () {
                    _ if whole => 0.5,
                    _ if w.dot(blob) > 0.9 => 0.0,
                    _ => c,
                }
            })
            .collect();
        sel.select(&f, p)
    }

    #[test]
    fn only_horizontal_polygons_are_projected() {
        let g = PlanarOccluder::ground(0.5, 1.0, -2.0, 0.5, 3.0);
        assert!(g.is_projected_at(Vec3::new(0.0, 0.6, 0.0)));
        assert!(!g.is_projected_at(Vec3::new(0.0, 0.5, 0.0)));
        assert!(!g.is_projected_at(Vec3::new(0.0, 0.2, 0.0)));
        let turned = g.rotated(glam::Quat::from_rotation_y(0.3));
        assert!(turned.is_projected_at(Vec3::new(0.0, 0.6, 0.0)));
        assert!(matches!(
            turned.rect.as_ref().unwrap().shape,
            Shape::Convex(_)
        ));
        assert!(matches!(g.rect.as_ref().unwrap().shape, Shape::Rect(_)));
        let tipped = g.rotated(glam::Quat::from_rotation_x(0.1));
        assert!(!tipped.is_projected_at(Vec3::new(0.0, 3.0, 0.0)));
        assert!(!PlanarOccluder::plane(0.0).is_projected_at(Vec3::Y));
        let moved = g.translated(Vec3::new(0.3, 0.1, -0.2));
        assert!(moved.is_projected_at(Vec3::new(0.0, 0.61, 0.0)));
    }
}
