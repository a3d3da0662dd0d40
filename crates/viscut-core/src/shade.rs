//! Vertex colour from a merged cut: equation (3) of METHOD.md,
//!
//! ```text
//!     B(x, ω_o) ≈ Σ_k ṽ_k · l_k · f_r(ω_k, ω_o)
//! ```
//!
//! over the nodes k of x's merged cut: ṽ_k the cut's value of Ṽ = V · max(0, n·ω) in node
//! k, l_k the light tree's node (lighting integrated over Ω_k), ω_k the node's mean
//! direction; l_k and ω_k are found by the node's level-order index. f_r is evaluated
//! here, at render time, so BRDF edits need no precomputation.
//!
//! # Cosine in the cut or at the node (choice)
//!
//! The paper's SVCs hold Ṽ_s = V_s · max(0, n·ω), so a node's value already carries the
//! node's *mean* cosine. With [`ShadeContext::cosine`] set, the cuts hold visibility
//! alone (exactly 0 or 1 on every SVC node) and the cosine is evaluated here at the
//! node's direction, next to f_r:
//!
//! ```text
//!     B(x, ω_o) ≈ Σ_k v_k · l_k · max(0, n·ω_k) · f_r(ω_k, ω_o)
//! ```
//!
//! Together with light-weighted node directions ([`crate::light::LightTree::dirs`]) this
//! shades a sun that lies inside a large node at the sun's own direction, where a mean
//! cosine is off by up to the node's angular radius times tan θ.
//!
//! The model is matched once per vertex, not per node (pbrt-v4's closed set dispatched
//! without virtual calls); when f_r is constant (Lambert) and the cosine is in the cut,
//! the lighting is summed first and multiplied once.

use glam::Vec3;

use crate::brdf::{Brdf, BrdfModel, PreparedBrdf, each_model};
use crate::light::LightTree;
use crate::merge::MergedCut;

/// What shading reads besides the cut: the light tree and the node directions.
#[derive(Clone, Copy, Debug)]
pub struct ShadeContext<'a> {
    /// Lighting per node.
    pub light: &'a LightTree,
    /// Direction per node: the tree's mean directions or the light tree's
    /// light-weighted ones.
    pub node_dirs: &'a [Vec3],
    /// Whether cuts hold visibility alone and the cosine is applied per node.
    pub cosine: bool,
}

impl ShadeContext<'_> {
    /// Outgoing radiance towards `wo` of a vertex with normal `n` and merged cut `cut`.
    pub fn shade(&self, cut: &MergedCut, brdf: &Brdf, n: Vec3, wo: Vec3) -> Vec3 {
        let (indices, values) = (&cut.indices[..], &cut.values[..]);
        each_model!(brdf, m => if self.cosine {
            self.shade_cosine(&m.prepare(n, wo), n, indices, values)
        } else {
            self.shade_with(&m.prepare(n, wo), indices, values)
        })
    }

    fn shade_cosine<P: PreparedBrdf>(
        &self,
        p: &P,
        n: Vec3,
        indices: &[u32],
        values: &[f32],
    ) -> Vec3 {
        let light = self.light.nodes();
        let mut s = Vec3::ZERO;
        if let Some(c) = p.constant() {
            for (&i, &v) in indices.iter().zip(values) {
                let cos = n.dot(self.node_dirs[i as usize]).max(0.0);
                s += (v * cos) * Vec3::from(light[i as usize]);
            }
            return s * c;
        }
        for (&i, &v) in indices.iter().zip(values) {
            let w = self.node_dirs[i as usize];
            let cos = n.dot(w).max(0.0);
            s += ((v * cos) * Vec3::from(light[i as usize])) * p.eval(w);
        }
        s
    }

    fn shade_with<P: PreparedBrdf>(&self, p: &P, indices: &[u32], values: &[f32]) -> Vec3 {
        let light = self.light.nodes();
        if let Some(c) = p.constant() {
            let mut s = Vec3::ZERO;
            for (&i, &v) in indices.iter().zip(values) {
                s += v * Vec3::from(light[i as usize]);
            }
            return s * c;
        }
        let mut s = Vec3::ZERO;
        for (&i, &v) in indices.iter().zip(values) {
            let l = Vec3::from(light[i as usize]);
            s += (v * l) * p.eval(self.node_dirs[i as usize]);
        }
        s
    }

    /// The same sum over every leaf, given Ṽ at each leaf (leaf order): the no-cut
    /// discretisation the brute-force reference uses.
    pub fn shade_leaves(&self, vis_cos: &[f32], brdf: &Brdf, n: Vec3, wo: Vec3) -> Vec3 {
        let count = vis_cos.len();
        let first = (count - 1) as u32;
        each_model!(brdf, m => {
            let p = m.prepare(n, wo);
            let light = self.light.nodes();
            let mut s = Vec3::ZERO;
            for (k, &v) in vis_cos.iter().enumerate() {
                if v != 0.0 {
                    let i = (first + k as u32) as usize;
                    s += (v * Vec3::from(light[i])) * p.eval(self.node_dirs[i]);
                }
            }
            s
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::{BlinnPhong, Lambert};
    use crate::cut::{Cut, CutCoding, CutStreams, ValueCoding};
    use crate::merge::{MergeOp, MergedCut, counter_merge};
    use crate::select::{CutSelector, ErrorMeasure, SelectParams};
    use crate::sphere::{RepulsionParams, generate_directions};
    use crate::tree::{DirectionTree, LeafOrdering};

    #[test]
    fn full_leaf_cut_equals_leaf_shading() {
        let d = generate_directions(&RepulsionParams::with_log2_n(10)).unwrap();
        let t = DirectionTree::build(&d, LeafOrdering::MedianSplit).unwrap();
        let leaves: Vec<[f64; 3]> = t
            .leaf_dirs()
            .iter()
            .map(|d| [1.0 + d.y as f64, 0.5, 2.0 * d.x.abs() as f64])
            .collect();
        let lt = LightTree::from_leaves(10, &leaves, t.leaf_dirs());
        let ctx = ShadeContext {
            light: &lt,
            node_dirs: t.node_dirs(),
            cosine: false,
        };
        let n = Vec3::new(0.3, 0.9, 0.1).normalize();
        let f: Vec<f32> = t.leaf_dirs().iter().map(|d| n.dot(*d).max(0.0)).collect();
        let cut = CutSelector::new(10).select(
            &f,
            &SelectParams {
                max_error: 0.0,
                max_solid_angle: 1e-6,
                measure: ErrorMeasure::MeanAbsolute,
            },
        );
        assert_eq!(cut.len(), 1024);
        let packed = CutStreams::pack(10, CutCoding::Height, ValueCoding::F32, [&cut]);
        let mut m = MergedCut::default();
        counter_merge(
            10,
            &[packed.height_cut(0)],
            &MergeOp::product(1).with_zero_skip(true),
            &mut m,
        );
        for brdf in [
            Brdf::Lambert(Lambert::default()),
            Brdf::BlinnPhong(BlinnPhong {
                exponent: 70.0,
                ..Default::default()
            }),
        ] {
            let wo = Vec3::new(-0.2, 0.8, 0.4).normalize();
            let a = ctx.shade(&m, &brdf, n, wo);
            let b = ctx.shade_leaves(&f, &brdf, n, wo);
            assert!(
                (a - b).abs().max_element() < 1e-4 * b.max_element(),
                "{a} vs {b}"
            );
        }
        let _ = Cut::default();
    }
}
