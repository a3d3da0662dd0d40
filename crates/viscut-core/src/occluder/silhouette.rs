//! A planar occluder as seen from one point: the spherical polygon of the directions it
//! blocks and the classification of the tree's nodes against it (see the parent module).

use glam::Vec3;

use super::{ON_PLANE, PlanarOccluder};
use crate::cut::Cut;
use crate::select::{NodeClass, classifier_subtree};
use crate::tree::DirectionTree;

/// The polygon seen from x (with x's normal, if x lies on a surface): inward edge
/// normals of the spherical polygon and the side of the plane blocked directions point
/// to.
pub(super) struct Silhouette<'a> {
    occluder: &'a PlanarOccluder,
    tree: &'a DirectionTree,
    x: Vec3,
    normal: Option<Vec3>,
    edges: Vec<Vec3>,
    towards: Vec3,
}

impl<'a> Silhouette<'a> {
    /// The silhouette at x, or `None` when the polygon blocks nothing that matters: x on
    /// its plane, or the polygon wholly below x's tangent plane.
    pub(super) fn new(
        occluder: &'a PlanarOccluder,
        tree: &'a DirectionTree,
        x: Vec3,
        normal: Option<Vec3>,
    ) -> Option<Self> {
        let dist = occluder.distance(x);
        if dist.abs() <= ON_PLANE {
            return None;
        }
        // Every blocked direction points towards the plane: {ω : s·ω < 0}, s the
        // plane normal turned towards x.
        let towards = if dist > 0.0 {
            -occluder.normal
        } else {
            occluder.normal
        };
        if occluder.is_unbounded() {
            // One edge, the horizon: ω is blocked iff towards·ω ≥ 0.
            return Some(Self {
                occluder,
                tree,
                x,
                normal,
                edges: vec![towards],
                towards,
            });
        }
        if Self::wholly_below(occluder, x, normal) {
            return None;
        }
        let q: Vec<Vec3> = occluder
            .corners
            .iter()
            .map(|c| (*c - x).normalize())
            .collect();
        let centre = q.iter().copied().sum::<Vec3>().normalize_or_zero();
        let edges: Vec<Vec3> = (0..q.len())
            .map(|i| {
                let m = q[i].cross(q[(i + 1) % q.len()]).normalize_or_zero();
                if m.dot(centre) < 0.0 { -m } else { m }
            })
            .collect();
        Some(Self {
            occluder,
            tree,
            x,
            normal,
            edges,
            towards,
        })
    }

    /// Whether the polygon's corners (so the whole polygon) lie below x's tangent plane:
    /// it cannot be seen above it. Never for a whole plane.
    pub(super) fn wholly_below(occluder: &PlanarOccluder, x: Vec3, normal: Option<Vec3>) -> bool {
        let Some(n) = normal else {
            return false;
        };
        !occluder.is_unbounded()
            && occluder
                .corners
                .iter()
                .all(|c| n.dot((*c - x).normalize()) <= 0.0)
    }

    /// Node i (level-order) against the polygon: wholly visible (beyond an edge, on the
    /// far side of the plane, or below the tangent plane: don't care), wholly blocked
    /// (inside every edge), or mixed.
    #[inline]
    pub(super) fn classify(&self, i: u32) -> NodeClass {
        // The node's axis a and bound s = sin β + 10⁻⁶ (∞ for a cone wider than a
        // hemisphere, which stays mixed): one record per node.
        let [ax, ay, az, s] = self.tree.node_cone_bounds()[i as usize];
        let a = Vec3::new(ax, ay, az);
        // Wholly on the far side of the plane's direction, or below the tangent plane
        // (don't care): visible.
        if self.towards.dot(a) <= -s || self.normal.is_some_and(|n| n.dot(a) <= -s) {
            return NodeClass::Uniform(1.0);
        }
        // A cone wider than a hemisphere (s = ∞) comes out mixed through the edges:
        // every d < ∞. There is always one (a whole plane's horizon) or more.
        debug_assert!(!self.edges.is_empty());
        let mut all_in = true;
        for m in &self.edges {
            let d = m.dot(a);
            if d <= -s {
                return NodeClass::Uniform(1.0);
            }
            if d < s {
                all_in = false;
            }
        }
        if all_in {
            NodeClass::Uniform(0.0)
        } else {
            NodeClass::Mixed
        }
    }

    /// Leaf s: visible below the tangent plane (don't care) and where the ray misses.
    #[inline]
    pub(super) fn leaf(&self, s: u32) -> f32 {
        let w = self.tree.leaf_dirs()[s as usize];
        if self.normal.is_some_and(|n| n.dot(w) <= 0.0) || !self.occluder.blocks(self.x, w) {
            1.0
        } else {
            0.0
        }
    }

    /// The occlusion cut of node i's span (the whole cut for the root, i = 0), as if
    /// every ancestor of i were mixed.
    pub(super) fn cut(&self, i: u32, out: &mut Cut) {
        classifier_subtree(
            self.tree.height(),
            i,
            |k| self.classify(k),
            |s| self.leaf(s),
            out,
        );
    }
}
