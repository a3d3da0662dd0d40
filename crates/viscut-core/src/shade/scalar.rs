//! The plain per-node loop of equation (3): one node at a time, f_r through
//! [`PreparedBrdf::eval`] (libm's `powf` and `expf`). The kernels are tested against it,
//! and timings compare with it.

use glam::Vec3;

use super::ShadeContext;
use crate::brdf::PreparedBrdf;

impl ShadeContext<'_> {
    pub(super) fn scalar_cosine<P: PreparedBrdf>(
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

    pub(super) fn scalar_plain<P: PreparedBrdf>(
        &self,
        p: &P,
        indices: &[u32],
        values: &[f32],
    ) -> Vec3 {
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
}
