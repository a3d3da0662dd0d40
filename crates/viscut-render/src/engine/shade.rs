//! Vertex colours (`../shared/design/METHOD.md`, "Shading" and "Rendering", step 3): the
//! sum of equation (3) over the vertex's cached merged cut, with the light tree and the
//! object's BRDF ([`viscut_core::shade::ShadeContext`]); l_k and ω_k are looked up by the
//! node's level-order index, f_r uses ω_k and the view direction. Only the vertices the
//! cache marks are shaded, or all of them after a lighting or view change.

use glam::{Quat, Vec3};
use rayon::prelude::*;
use viscut_core::shade::ShadeContext;
use viscut_core::svc::SvcFunction;

use super::Engine;
use super::contact::{CorrectionScratch, corrected_color};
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
    /// Shades the vertices that need it for a viewer at `eye`; returns how many, and the
    /// seconds spent making the light of turned frames. A
    /// vertex merged in a turned frame (`super::frame`) is shaded there: with that
    /// frame's light tree, its normal and view direction taken into the frame.
    pub(super) fn shade(&mut self, eye: Vec3) -> (usize, f64) {
        let contact = self.contact_inputs();
        let all = self.cache.take_shade_all();
        let frames = self.cache.frames_to_shade(all);
        let kept = self.cache.frames_to_shade(true);
        let light_time = self.lighting.prepare_frames(&self.tree, (&frames, &kept));
        let lighting = &self.lighting;
        let mut count = 0;
        for (i, obj) in self.objects.iter().enumerate() {
            let function = match &obj.kind {
                ObjectKind::Mesh { data, .. } => data.params().svc_function,
                ObjectKind::Ground { .. } => self.ground.function,
            };
            let contexts: Vec<(Quat, ShadeContext<'_>)> = frames
                .iter()
                .map(|&f| {
                    let l = lighting.frame_light(&self.tree, f);
                    let ctx =
                        ShadeContext::new(l.light, l.dirs, function == SvcFunction::Visibility)
                            .with_records(l.records);
                    (f, ctx)
                })
                .collect();
            // A ground's vertices near contact read the objects' ground fields as
            // `super::contact` says.
            let cosine = self.ground.function == SvcFunction::Visibility;
            let par = contact
                .as_ref()
                .filter(|_| obj.is_ground())
                .map(|c| c.parallax((&self.tree, &self.objects, i), None, self.contact, cosine));
            let slot = self.cache.shade_slot(i);
            let (merged, frames_of, approximate) = (slot.merged, slot.frames, slot.approximate);
            let shading = obj.vertex_shading();
            count += slot
                .colors
                .par_iter_mut()
                .zip(slot.needs.par_iter_mut())
                .enumerate()
                .filter(|(_, (_, need))| all || **need)
                .map_init(CorrectionScratch::default, |scratch, (v, (c, need))| {
                    *need = false;
                    let f = frames_of[v];
                    let (_, ctx) = contexts
                        .iter()
                        .find(|(g, _)| *g == f)
                        .expect("a context for every frame shaded");
                    let x = obj.to_world(obj.mesh.positions[v]);
                    let n = obj.world_normal(v);
                    let wo = (eye - x).normalize_or(n);
                    let inv = f.inverse();
                    let (n, wo) = (inv * n, inv * wo);
                    if let Some(next) = merged.get(v + 1) {
                        viscut_core::shade::prefetch(next);
                    }
                    let m = &merged[v];
                    // A preview's cut blends no corners, so there is nothing to
                    // correct: it is corrected when merged exactly again.
                    *c = match par.as_ref().filter(|_| !approximate[v]) {
                        None => shading.color(v, |b| ctx.shade(m, b, n, wo)),
                        Some(p) => corrected_color(
                            Some(p),
                            ((i, x), (m, f)),
                            (ctx, n, wo, cosine),
                            scratch,
                            |shade| shading.color(v, shade),
                        ),
                    };
                    1usize
                })
                .sum::<usize>();
        }
        (count, light_time)
    }
}
