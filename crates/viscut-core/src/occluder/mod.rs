//! Exact occlusion cuts of planar occluders: the ground (issue 4, §5).
//!
//! A ground plane is an object too: it must shadow the objects standing on it. A field
//! of spheres centred on it would be useless where it matters, because its bounding
//! sphere is huge and its sample spacing there is far coarser than the gap between an
//! object and the floor. But a convex planar polygon needs no field at all: seen from a
//! point x off its plane, the directions it blocks form a convex spherical polygon whose
//! corners are the directions towards its corners, q_i = (p_i − x)/|p_i − x|, and whose
//! edges lie on the great circles with inward normals m_i ∝ q_i × q_{i+1}. A direction ω
//! is blocked iff m_i·ω ≥ 0 for every edge.
//!
//! The occlusion cut is built from the tree's cones ([`crate::select::classifier_cut`]):
//! a node whose cone (axis a, half-angle β) satisfies m_i·a ≥ sin β for every edge lies
//! wholly inside (V = 0); one with m_i·a ≤ −sin β for some edge lies wholly outside
//! (V = 1); any other is split, and leaves are decided by their own direction. The result
//! is exactly the zero-threshold cut of the leaf-wise visibility, i.e. what a VCF would
//! store at x with infinite resolution, and it costs a number of node tests proportional
//! to the polygon's outline on the sphere, not to N.
//!
//! A horizontal ground seen from above is cut, and multiplied with an SVC, through the
//! gnomonic projection instead (`projected.rs`, `horizontal.rs`): it blocks the directions whose projections lie
//! in one convex polygon (an axis-aligned rectangle for an unturned ground), tested per
//! node against precomputed boxes ([`crate::gnomonic`]).

use glam::Vec3;

mod horizontal;
mod product;
mod projected;
mod silhouette;

use crate::cut::Cut;
use crate::tree::DirectionTree;
use horizontal::HorizontalPolygon;
use silhouette::Silhouette;

/// A convex planar polygon that blocks light (counter-clockwise or clockwise corners).
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarOccluder {
    corners: Vec<Vec3>,
    normal: Vec3,
    offset: f32,
    /// Per edge (a, b): e = N × (b − a) and a, so that (b − a) × (p − a) · N, the side
    /// of the edge a point p of the plane is on, is e·(p − a) (the scalar triple
    /// product), without a cross product per test. It rounds differently from the cross
    /// product only for a point within rounding of the edge.
    edges: Vec<(Vec3, Vec3)>,
    /// The polygon as one of a horizontal plane, if it is one: [`PlanarOccluder::multiply`]
    /// then goes through the gnomonic projection.
    rect: Option<HorizontalPolygon>,
}

/// What the occlusion cut of a [`PlanarOccluder`] at a point depends on
/// ([`PlanarOccluder::occlusion_key`]): two points with the same key and normal, other
/// than [`OcclusionKey::Position`], have the same cut.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OcclusionKey {
    /// Nothing is blocked where it matters (the point on the plane, or the polygon
    /// wholly below its tangent plane): the cut visible everywhere.
    Nothing,
    /// A whole plane, seen from this side (1 above, -1 below): the open hemisphere
    /// beyond the horizon is blocked, wherever the point is.
    Side(i8),
    /// A polygon in view: the cut depends on where the point is.
    Position,
}

/// Distance from the plane below which a point counts as on it (the occluder then
/// blocks nothing: a ground vertex is not shadowed by its own ground).
pub const ON_PLANE: f32 = 1e-5;

impl PlanarOccluder {
    /// A polygon from its corners (at least 3, coplanar, convex).
    pub fn new(corners: Vec<Vec3>) -> Option<Self> {
        if corners.len() < 3 || corners.iter().any(|c| !c.is_finite()) {
            return None;
        }
        let mut normal = Vec3::ZERO;
        for i in 0..corners.len() {
            normal += corners[i].cross(corners[(i + 1) % corners.len()]);
        }
        let normal = normal.try_normalize()?;
        let offset = normal.dot(corners[0]);
        let edges = Self::edge_planes(&corners, normal);
        let rect = HorizontalPolygon::of(&corners);
        Some(Self {
            corners,
            normal,
            offset,
            edges,
            rect,
        })
    }

    /// An axis-aligned rectangle in the plane y = `height`, centred at (cx, cz) with
    /// half sizes (hx, hz): a ground.
    pub fn ground(height: f32, cx: f32, cz: f32, hx: f32, hz: f32) -> Self {
        Self::new(vec![
            Vec3::new(cx - hx, height, cz - hz),
            Vec3::new(cx - hx, height, cz + hz),
            Vec3::new(cx + hx, height, cz + hz),
            Vec3::new(cx + hx, height, cz - hz),
        ])
        .expect("a rectangle with positive sizes")
    }

    /// The whole plane y = `height`: an unbounded ground, which blocks every ray that
    /// points towards it. Seen from x its blocked directions are the open hemisphere
    /// below x's horizon, whatever x's distance and place over the plane: the spherical
    /// polygon with one edge, the horizon, whose inward normal is the plane's normal
    /// turned away from x.
    pub fn plane(height: f32) -> Self {
        Self {
            corners: Vec::new(),
            normal: Vec3::Y,
            offset: height,
            edges: Vec::new(),
            rect: None,
        }
    }

    /// [`PlanarOccluder::edges`]'s planes of a polygon with unit normal `normal`.
    fn edge_planes(corners: &[Vec3], normal: Vec3) -> Vec<(Vec3, Vec3)> {
        (0..corners.len())
            .map(|i| {
                let (a, b) = (corners[i], corners[(i + 1) % corners.len()]);
                (normal.cross(b - a), a)
            })
            .collect()
    }

    /// Whether this is a whole plane ([`PlanarOccluder::plane`]) rather than a polygon.
    pub fn is_unbounded(&self) -> bool {
        self.corners.is_empty()
    }

    /// The occluder moved by `t`.
    pub fn translated(&self, t: Vec3) -> Self {
        if self.is_unbounded() {
            return Self {
                corners: Vec::new(),
                normal: self.normal,
                offset: self.offset + self.normal.dot(t),
                edges: Vec::new(),
                rect: None,
            };
        }
        Self::new(self.corners.iter().map(|c| *c + t).collect())
            .expect("translation keeps the polygon")
    }

    /// The occluder turned by `q` about the origin.
    pub fn rotated(&self, q: glam::Quat) -> Self {
        if self.is_unbounded() {
            return Self {
                corners: Vec::new(),
                normal: (q * self.normal).normalize(),
                offset: self.offset,
                edges: Vec::new(),
                rect: None,
            };
        }
        Self::new(self.corners.iter().map(|c| q * *c).collect())
            .expect("a rotation keeps the polygon")
    }

    /// Which side of the plane x is on: -1, 0 (on it, within [`ON_PLANE`]) or 1. The
    /// occlusion cut of a whole plane at x depends on nothing else (and x's normal).
    pub fn side(&self, x: Vec3) -> i8 {
        let d = self.distance(x);
        if d.abs() <= ON_PLANE {
            0
        } else if d > 0.0 {
            1
        } else {
            -1
        }
    }

    /// What the occlusion cut at x above the tangent plane of `normal`
    /// ([`PlanarOccluder::cut_above`]) depends on: equal keys other than
    /// [`OcclusionKey::Position`] at two points with the same normal mean equal cuts.
    pub fn occlusion_key(&self, x: Vec3, normal: Option<Vec3>) -> OcclusionKey {
        match self.side(x) {
            0 => OcclusionKey::Nothing,
            s if self.is_unbounded() => OcclusionKey::Side(s),
            _ if Silhouette::wholly_below(self, x, normal) => OcclusionKey::Nothing,
            _ => OcclusionKey::Position,
        }
    }

    /// Corners (none for a whole plane).
    pub fn corners(&self) -> &[Vec3] {
        &self.corners
    }

    /// The plane's unit normal (the side distances are positive on).
    pub fn normal(&self) -> Vec3 {
        self.normal
    }

    /// Signed distance of x from the plane.
    pub fn distance(&self, x: Vec3) -> f32 {
        self.normal.dot(x) - self.offset
    }

    /// Whether the ray x + tω (t > 0) hits the polygon (the plane, if unbounded).
    pub fn blocks(&self, x: Vec3, w: Vec3) -> bool {
        let dist = self.distance(x);
        let denom = self.normal.dot(w);
        if dist.abs() <= ON_PLANE || denom == 0.0 || (dist > 0.0) == (denom > 0.0) {
            return false;
        }
        let t = -dist / denom;
        let p = x + w * t;
        // Inside test: p on the inner side of every edge.
        let mut sign = 0.0f32;
        for (e, a) in &self.edges {
            let s = e.dot(p - *a);
            if s != 0.0 {
                if sign == 0.0 {
                    sign = s.signum();
                } else if s.signum() != sign {
                    return false;
                }
            }
        }
        true
    }

    /// The visibility cut (1 visible, 0 blocked) of the polygon seen from x.
    pub fn cut(&self, tree: &DirectionTree, x: Vec3, out: &mut Cut) {
        self.cut_above(tree, x, None, out)
    }

    /// The same cut where it matters for a surface point with normal n: directions
    /// below x's tangent plane (n·ω ≤ 0), where every SVC is 0 and the product is 0
    /// whatever the occluder does, are "don't care": a node wholly below the plane is
    /// taken as visible without being looked at, a leaf below it is visible, and a node
    /// that straddles the plane keeps the value the polygon test gives it. The cut is
    /// exact wherever n·ω > 0, so a merge with the SVC gives what the full cut gives;
    /// but only the polygon's outline above the tangent plane is walked, and a polygon
    /// wholly below it costs one node. A horizontal polygon seen from above is walked
    /// through the gnomonic projection ([`PlanarOccluder::is_projected_at`]): there a
    /// node that straddles the tangent plane keeps the polygon's values at its leaves.
    pub fn cut_above(&self, tree: &DirectionTree, x: Vec3, normal: Option<Vec3>, out: &mut Cut) {
        if let Some((poly, h)) = self.projection(x, normal) {
            return projected::occlusion_cut(poly, tree, ((x, normal), h), out);
        }
        match Silhouette::new(self, tree, x, normal) {
            None => {
                out.clear();
                out.push(tree.height() as u8, 1.0);
            }
            Some(s) => s.cut(0, out),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::select::{CutSelector, ErrorMeasure, SelectParams};
    use crate::sphere::{RepulsionParams, generate_directions};
    use crate::tree::LeafOrdering;

    /// The zero-threshold cut of `occ`'s leaf-wise visibility from x, and that
    /// visibility (1 visible, 0 blocked, leaf order).
    fn leafwise_cut(
        t: &DirectionTree,
        sel: &mut CutSelector,
        p: &SelectParams,
        occ: &PlanarOccluder,
        x: Vec3,
    ) -> (Cut, Vec<f32>) {
        let f: Vec<f32> = t
            .leaf_dirs()
            .iter()
            .map(|w| if occ.blocks(x, *w) { 0.0 } else { 1.0 })
            .collect();
        (sel.select(&f, p), f)
    }

    #[test]
    fn exact_cut_equals_brute_force_selection() {
        let d = generate_directions(&RepulsionParams::with_log2_n(12)).unwrap();
        let t = DirectionTree::build(&d, LeafOrdering::MedianSplit).unwrap();
        let g = PlanarOccluder::ground(0.0, 0.0, 0.0, 2.0, 1.5);
        let p = SelectParams {
            max_error: 0.0,
            max_solid_angle: f32::INFINITY,
            measure: ErrorMeasure::MeanAbsolute,
        };
        let mut sel = CutSelector::new(12);
        for x in [
            Vec3::new(0.1, 0.05, 0.2),
            Vec3::new(1.9, 0.5, -1.0),
            Vec3::new(3.0, 0.2, 0.0),
            Vec3::new(0.0, -0.3, 0.0),
            Vec3::new(0.0, 4.0, 0.0),
        ] {
            let (want, _) = leafwise_cut(&t, &mut sel, &p, &g, x);
            let mut got = Cut::default();
            g.cut(&t, x, &mut got);
            assert_eq!(got, want, "at {x}");
            assert!(got.len() < 2048);
        }
        // Above a tangent plane the cut is exact; below it, 1.
        for (x, n) in [
            (
                Vec3::new(0.1, 0.3, 0.2),
                Vec3::new(1.0, 0.2, 0.0).normalize(),
            ),
            (Vec3::new(0.5, 0.1, -0.4), -Vec3::Y),
            (Vec3::new(0.0, 0.2, 0.0), Vec3::Y),
        ] {
            let mut full = Cut::default();
            let mut above = Cut::default();
            g.cut(&t, x, &mut full);
            g.cut_above(&t, x, Some(n), &mut above);
            let (f, a) = (full.expand(12), above.expand(12));
            for (s, w) in t.leaf_dirs().iter().enumerate() {
                if n.dot(*w) > 0.0 {
                    assert_eq!(f[s], a[s], "leaf {s} above the tangent plane");
                }
            }
            assert!(above.len() <= full.len());
        }
        // A point just above an infinite-looking ground sees the lower hemisphere blocked.
        let big = PlanarOccluder::ground(0.0, 0.0, 0.0, 1e4, 1e4);
        let mut c = Cut::default();
        big.cut(&t, Vec3::new(0.0, 0.01, 0.0), &mut c);
        let blocked = c.expand(12).iter().filter(|v| **v == 0.0).count();
        let below = t.leaf_dirs().iter().filter(|w| w.y < 0.0).count();
        assert!(
            (blocked as i64 - below as i64).abs() < 5,
            "{blocked} vs {below}"
        );
    }

    /// `multiply` gives what a merge of the SVC and the occlusion cut gives, node for
    /// node and bit for bit, for height- and index-coded SVCs, anywhere around the
    /// ground (beside it, above its outline, below it) and for any normal.
    #[test]
    fn multiply_equals_the_merge_of_the_two_cuts() {
        use crate::cut::{CutCoding, CutStreams, ValueCoding};
        use crate::merge::{MergeOp, MergedCut, counter_merge, overlap_merge};
        let big_h = 11;
        let d = generate_directions(&RepulsionParams::with_log2_n(big_h)).unwrap();
        let t = DirectionTree::build(&d, LeafOrdering::MedianSplit).unwrap();
        // A horizontal ground (the projected walk) and a tipped one (the cone walk).
        let flat = PlanarOccluder::ground(0.0, 0.2, -0.1, 1.5, 1.0);
        let tipped = flat.rotated(glam::Quat::from_rotation_x(0.2));
        assert!(flat.is_projected_at(Vec3::new(0.0, 1.0, 0.0)));
        assert!(!tipped.is_projected_at(Vec3::new(0.0, 1.0, 0.0)));
        let p = SelectParams {
            max_error: 0.0,
            max_solid_angle: 0.02,
            measure: ErrorMeasure::MeanAbsolute,
        };
        let mut sel = CutSelector::new(big_h);
        let mut rnd = viscut_testkit::synth::uniform(0x2545_f491_4f6c_dd1d);
        let op = MergeOp::product(2)
            .with_zero_skip(true)
            .with_drop_zeros(true);
        for case in 0..120 {
            let g = if case % 2 == 0 { &flat } else { &tipped };
            let x = Vec3::new(rnd() * 4.0 - 2.0, rnd() * 0.8 - 0.1, rnd() * 3.0 - 1.5);
            let n = Vec3::new(rnd() - 0.5, rnd() - 0.3, rnd() - 0.5).normalize_or(Vec3::Y);
            // An SVC-like function: visibility times the cosine, with a random blocker.
            let blob = Vec3::new(rnd() - 0.5, rnd(), rnd() - 0.5).normalize_or(Vec3::Y);
            let f: Vec<f32> = t
                .leaf_dirs()
                .iter()
                .map(|w| {
                    let c = n.dot(*w).max(0.0);
                    if w.dot(blob) > 0.9 { 0.0 } else { c }
                })
                .collect();
            let svc = sel.select(&f, &p);
            let mut occ = Cut::default();
            g.cut_above(&t, x, Some(n), &mut occ);
            for coding in [CutCoding::Height, CutCoding::Index] {
                let a = CutStreams::pack(big_h, coding, ValueCoding::F32, [&svc]);
                let b = CutStreams::pack(big_h, coding, ValueCoding::F32, [&occ]);
                let mut want = MergedCut::default();
                match coding {
                    CutCoding::Height => {
                        let cuts = [a.height_cut(0), b.height_cut(0)];
                        counter_merge(big_h, &cuts, &op, &mut want);
                    }
                    CutCoding::Index => {
                        let cuts = [a.index_cut(0), b.index_cut(0)];
                        overlap_merge(big_h, &cuts, &op, &mut want);
                    }
                }
                let mut got = MergedCut::default();
                let mut buf = Cut::default();
                g.multiply(&t, (x, Some(n)), a.view().cut(0), (&mut got, &mut buf));
                assert_eq!(got, want, "case {case} at {x}, normal {n}, {coding:?}");
            }
        }
    }

    /// A whole plane: its exact cut is the zero-threshold selection of its leaf-wise
    /// visibility, the same at every point on one side of it (whatever the height), and
    /// `multiply` with it is the merge.
    #[test]
    fn a_whole_plane_blocks_the_hemisphere_below_the_horizon() {
        use crate::cut::{CutCoding, CutStreams, ValueCoding};
        use crate::merge::{MergeOp, MergedCut, counter_merge};
        let big_h = 11;
        let d = generate_directions(&RepulsionParams::with_log2_n(big_h)).unwrap();
        let t = DirectionTree::build(&d, LeafOrdering::MedianSplit).unwrap();
        let plane = PlanarOccluder::plane(0.0).translated(Vec3::new(3.0, 0.25, -1.0));
        assert!(plane.is_unbounded());
        let p = SelectParams {
            max_error: 0.0,
            max_solid_angle: f32::INFINITY,
            measure: ErrorMeasure::MeanAbsolute,
        };
        let mut sel = CutSelector::new(big_h);
        let mut first: Option<Cut> = None;
        for x in [
            Vec3::new(0.0, 0.26, 0.0),
            Vec3::new(50.0, 3.0, -7.0),
            Vec3::new(-2.0, 1e3, 0.5),
        ] {
            let (want, f) = leafwise_cut(&t, &mut sel, &p, &plane, x);
            let mut got = Cut::default();
            plane.cut(&t, x, &mut got);
            assert_eq!(got, want, "at {x}");
            let blocked = f.iter().filter(|v| **v == 0.0).count();
            let below = t.leaf_dirs().iter().filter(|w| w.y < 0.0).count();
            assert_eq!(blocked, below, "at {x}");
            match &first {
                None => first = Some(got),
                Some(c) => assert_eq!(&got, c, "the same cut at {x}"),
            }
        }
        // Below the plane, the upper hemisphere is blocked; on it, nothing.
        let mut below = Cut::default();
        plane.cut(&t, Vec3::new(0.0, -1.0, 0.0), &mut below);
        let up = t.leaf_dirs().iter().filter(|w| w.y > 0.0).count();
        assert_eq!(
            below.expand(big_h).iter().filter(|v| **v == 0.0).count(),
            up
        );
        let mut on = Cut::default();
        plane.cut(&t, Vec3::new(0.0, 0.25, 0.0), &mut on);
        assert_eq!(on.len(), 1);
        // multiply against the merge, for a tilted normal.
        let n = Vec3::new(0.8, -0.1, 0.3).normalize();
        let x = Vec3::new(0.3, 0.4, 0.2);
        let f: Vec<f32> = t.leaf_dirs().iter().map(|w| n.dot(*w).max(0.0)).collect();
        let svc = sel.select(
            &f,
            &SelectParams {
                max_solid_angle: 0.02,
                ..p
            },
        );
        let mut occ = Cut::default();
        plane.cut_above(&t, x, Some(n), &mut occ);
        let a = CutStreams::pack(big_h, CutCoding::Height, ValueCoding::F32, [&svc]);
        let b = CutStreams::pack(big_h, CutCoding::Height, ValueCoding::F32, [&occ]);
        let op = MergeOp::product(2)
            .with_zero_skip(true)
            .with_drop_zeros(true);
        let mut want = MergedCut::default();
        counter_merge(big_h, &[a.height_cut(0), b.height_cut(0)], &op, &mut want);
        let (mut got, mut buf) = (MergedCut::default(), Cut::default());
        plane.multiply(&t, (x, Some(n)), a.view().cut(0), (&mut got, &mut buf));
        assert_eq!(got, want);
        assert!(
            got.len() < svc.len(),
            "part of the SVC lies below the horizon"
        );
    }
}
