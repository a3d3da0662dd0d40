//! The direction tree seen through the gnomonic projection onto a horizontal plane
//! (issue 12: the ground's exact cut at a moved vertex; DESIGN.md, "Moves").
//!
//! A direction ω pointing down (ω_y < 0) from a point x at height h above a horizontal
//! plane meets it at x + (h / −ω_y) ω, whose horizontal offset from x's foot is h·q(ω)
//! with q(ω) = (ω_x, ω_z) / (−ω_y), the gnomonic projection of ω from the centre of the
//! unit sphere onto the plane y = −1. So the directions through which x sees an
//! axis-aligned rectangle [x₀, x₁] × [z₀, z₁] of that plane are exactly those whose q lies
//! in the rectangle R = [(x₀ − x_x)/h, (x₁ − x_x)/h] × [(z₀ − x_z)/h, (z₁ − x_z)/h]: a
//! range query over a point set that is the same for every x. The points q of the leaves
//! (+∞ for ω_y ≥ 0, which never meet the plane from above) are stored once per tree, and
//! each node keeps the bounding box of its leaves' points. A box inside R means every
//! leaf of the node is blocked; a box disjoint from R, every leaf visible; both tests are
//! four comparisons, against a dot product per edge (four for a rectangle) of a cone
//! test.

use glam::Vec3;

/// Per-tree gnomonic projections of the leaves and bounding boxes of the nodes.
#[derive(Clone, Debug, Default)]
pub struct Gnomonic {
    /// q_x per leaf, in leaf order (+∞ for ω_y ≥ 0).
    qx: Vec<f32>,
    /// q_z per leaf (+∞ for ω_y ≥ 0).
    qz: Vec<f32>,
    /// Per node (level order): [min q_x, min q_z, max q_x, max q_z] over its leaves.
    boxes: Vec<[f32; 4]>,
}

impl Gnomonic {
    /// The projections of `leaf_dirs` (in leaf order, 2^H of them) and of the tree's
    /// nodes over them.
    pub fn new(leaf_dirs: &[Vec3]) -> Self {
        let n = leaf_dirs.len();
        let (qx, qz): (Vec<f32>, Vec<f32>) = leaf_dirs
            .iter()
            .map(|w| {
                if w.y < 0.0 {
                    (w.x / -w.y, w.z / -w.y)
                } else {
                    (f32::INFINITY, f32::INFINITY)
                }
            })
            .unzip();
        let mut boxes = vec![[0.0f32; 4]; 2 * n - 1];
        for s in 0..n {
            boxes[n - 1 + s] = [qx[s], qz[s], qx[s], qz[s]];
        }
        for i in (0..n - 1).rev() {
            let (l, r) = (boxes[2 * i + 1], boxes[2 * i + 2]);
            boxes[i] = [
                l[0].min(r[0]),
                l[1].min(r[1]),
                l[2].max(r[2]),
                l[3].max(r[3]),
            ];
        }
        Self { qx, qz, boxes }
    }

    /// q_x of every leaf, in leaf order (+∞ for a leaf that does not point down).
    pub fn leaf_qx(&self) -> &[f32] {
        &self.qx
    }

    /// q_z of every leaf, in leaf order (+∞ for a leaf that does not point down).
    pub fn leaf_qz(&self) -> &[f32] {
        &self.qz
    }

    /// Bounding box [min q_x, min q_z, max q_x, max q_z] of every node's leaves, level
    /// order.
    pub fn node_boxes(&self) -> &[[f32; 4]] {
        &self.boxes
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sphere::{RepulsionParams, generate_directions};
    use crate::tree::{DirectionTree, LeafOrdering, index_first_leaf, index_height};

    #[test]
    fn a_leaf_meets_the_plane_at_its_projection_and_boxes_hold_their_leaves() {
        let d = generate_directions(&RepulsionParams::with_log2_n(10)).unwrap();
        let t = DirectionTree::build(&d, LeafOrdering::MedianSplit).unwrap();
        let g = t.gnomonic();
        let (x, h) = (Vec3::new(0.3, 0.7, -0.2), 0.7);
        for (s, w) in t.leaf_dirs().iter().enumerate() {
            if w.y >= 0.0 {
                assert!(g.leaf_qx()[s].is_infinite() && g.leaf_qz()[s].is_infinite());
                continue;
            }
            let hit = x + *w * (h / -w.y);
            assert!(hit.y.abs() < 1e-5);
            let q = (hit.x - x.x, hit.z - x.z);
            assert!((q.0 - h * g.leaf_qx()[s]).abs() <= 1e-4 * (1.0 + q.0.abs()));
            assert!((q.1 - h * g.leaf_qz()[s]).abs() <= 1e-4 * (1.0 + q.1.abs()));
        }
        for i in 0..t.node_count() as u32 {
            let (h, s) = (index_height(10, i), index_first_leaf(10, i) as usize);
            let b = g.node_boxes()[i as usize];
            for k in s..s + (1 << h) {
                let (qx, qz) = (g.leaf_qx()[k], g.leaf_qz()[k]);
                assert!(b[0] <= qx && qx <= b[2] && b[1] <= qz && qz <= b[3]);
            }
        }
    }
}
