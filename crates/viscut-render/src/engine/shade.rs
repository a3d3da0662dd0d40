//! Vertex colours (`../shared/design/METHOD.md`, "Shading" and "Rendering", step 3): the
//! sum of equation (3) over the vertex's cached merged cut, with the light tree and the
//! object's BRDF ([`viscut_core::shade::ShadeContext`]); l_k and ω_k are looked up by the
//! node's level-order index, f_r uses ω_k and the view direction. Only the vertices the
//! cache marks are shaded, or all of them after a lighting or view change.

use glam::Vec3;
use rayon::prelude::*;
use viscut_core::shade::ShadeContext;
use viscut_core::svc::SvcFunction;

use super::Engine;
use super::object::ObjectKind;

/// Which direction of a node shading uses (see [`viscut_core::light::LightTree`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum NodeDirections {
    /// The node's mean direction (METHOD.md).
    Mean,
    /// The centroid of the node's light (default).
    #[default]
    LightWeighted,
}

viscut_choice::choices! {
    NodeDirections, "node directions", String, |m| m;
    Mean => "mean",
    LightWeighted => "light-weighted" | "light",
}

impl Engine {
    /// Shades the vertices that need it for a viewer at `eye`; returns how many.
    pub(super) fn shade(&mut self, eye: Vec3) -> usize {
        self.lighting.update_records(&self.tree);
        let lighting = &self.lighting;
        let node_dirs = lighting.node_dirs(&self.tree);
        let all = self.cache.take_shade_all();
        let mut count = 0;
        for (i, obj) in self.objects.iter().enumerate() {
            let function = match &obj.kind {
                ObjectKind::Mesh { data, .. } => data.params().svc_function,
                ObjectKind::Ground { .. } => self.ground.function,
            };
            let ctx = ShadeContext::new(
                &lighting.light,
                node_dirs,
                function == SvcFunction::Visibility,
            )
            .with_records(lighting.records());
            let slot = self.cache.shade_slot(i);
            let merged = slot.merged;
            let is_ground = matches!(obj.kind, ObjectKind::Ground { .. });
            let shading = obj.vertex_shading();
            count += slot
                .colors
                .par_iter_mut()
                .zip(slot.needs.par_iter_mut())
                .enumerate()
                .filter(|(_, (_, need))| all || **need)
                .map(|(v, (c, need))| {
                    *need = false;
                    let x = obj.mesh.positions[v] + obj.translation;
                    let n = if is_ground {
                        Vec3::Y
                    } else {
                        obj.mesh.normals[v]
                    };
                    let wo = (eye - x).normalize_or(n);
                    let m = &merged[v];
                    *c = shading.color(v, |b| ctx.shade(m, b, n, wo));
                    1usize
                })
                .sum::<usize>();
        }
        count
    }
}
