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

use glam::Vec3;

use crate::cut::Cut;
use crate::select::{NodeClass, classifier_cut};
use crate::tree::DirectionTree;

/// A convex planar polygon that blocks light (counter-clockwise or clockwise corners).
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarOccluder {
    corners: Vec<Vec3>,
    normal: Vec3,
    offset: f32,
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
        Some(Self {
            corners,
            normal,
            offset,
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

    /// The polygon moved by `t`.
    pub fn translated(&self, t: Vec3) -> Self {
        Self::new(self.corners.iter().map(|c| *c + t).collect())
            .expect("translation keeps the polygon")
    }

    /// Corners.
    pub fn corners(&self) -> &[Vec3] {
        &self.corners
    }

    /// Signed distance of x from the plane.
    pub fn distance(&self, x: Vec3) -> f32 {
        self.normal.dot(x) - self.offset
    }

    /// Whether the ray x + tω (t > 0) hits the polygon.
    pub fn blocks(&self, x: Vec3, w: Vec3) -> bool {
        let dist = self.distance(x);
        let denom = self.normal.dot(w);
        if dist.abs() <= ON_PLANE || denom == 0.0 || (dist > 0.0) == (denom > 0.0) {
            return false;
        }
        let t = -dist / denom;
        let p = x + w * t;
        // Inside test: p on the inner side of every edge.
        let n = self.corners.len();
        let mut sign = 0.0f32;
        for i in 0..n {
            let (a, b) = (self.corners[i], self.corners[(i + 1) % n]);
            let s = (b - a).cross(p - a).dot(self.normal);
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
    /// wholly below it costs one node.
    pub fn cut_above(&self, tree: &DirectionTree, x: Vec3, normal: Option<Vec3>, out: &mut Cut) {
        let big_h = tree.height();
        let dist = self.distance(x);
        if dist.abs() <= ON_PLANE {
            out.clear();
            out.push(big_h as u8, 1.0);
            return;
        }
        // Inward edge normals of the spherical polygon.
        let q: Vec<Vec3> = self.corners.iter().map(|c| (*c - x).normalize()).collect();
        let centre = q.iter().copied().sum::<Vec3>().normalize_or_zero();
        let edges: Vec<Vec3> = (0..q.len())
            .map(|i| {
                let m = q[i].cross(q[(i + 1) % q.len()]).normalize_or_zero();
                if m.dot(centre) < 0.0 { -m } else { m }
            })
            .collect();
        let dirs = tree.node_dirs();
        let cones = tree.node_cone_cos();
        let sines = tree.node_cone_sin();
        let leaves = tree.leaf_dirs();
        // Whether the polygon can be seen above the tangent plane at all.
        if let Some(n) = normal
            && q.iter().all(|d| n.dot(*d) <= 0.0)
        {
            out.clear();
            out.push(big_h as u8, 1.0);
            return;
        }
        // Every blocked direction points towards the plane: {ω : s·ω < 0}, s the
        // plane normal turned towards x.
        let towards = if dist > 0.0 {
            -self.normal
        } else {
            self.normal
        };
        classifier_cut(
            big_h,
            |i| {
                let a = dirs[i as usize];
                if cones[i as usize] <= 0.0 {
                    return NodeClass::Mixed;
                }
                let sin_b = sines[i as usize];
                // Wholly on the far side of the plane's direction, or below the
                // tangent plane (don't care): visible.
                if towards.dot(a) <= -sin_b - 1e-6
                    || normal.is_some_and(|n| n.dot(a) <= -sin_b - 1e-6)
                {
                    return NodeClass::Uniform(1.0);
                }
                let mut all_in = true;
                for m in &edges {
                    let d = m.dot(a);
                    if d <= -sin_b - 1e-6 {
                        return NodeClass::Uniform(1.0);
                    }
                    if d < sin_b + 1e-6 {
                        all_in = false;
                    }
                }
                if all_in {
                    NodeClass::Uniform(0.0)
                } else {
                    NodeClass::Mixed
                }
            },
            |s| {
                let w = leaves[s as usize];
                if normal.is_some_and(|n| n.dot(w) <= 0.0) || !self.blocks(x, w) {
                    1.0
                } else {
                    0.0
                }
            },
            out,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::select::{CutSelector, ErrorMeasure, SelectParams};
    use crate::sphere::{RepulsionParams, generate_directions};
    use crate::tree::LeafOrdering;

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
            let f: Vec<f32> = t
                .leaf_dirs()
                .iter()
                .map(|w| if g.blocks(x, *w) { 0.0 } else { 1.0 })
                .collect();
            let want = sel.select(&f, &p);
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
}
