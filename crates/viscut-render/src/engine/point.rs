//! Colours of arbitrary points of a ground, between its vertices (issue 13, "Crisp
//! shadow edges"): each point is merged and shaded exactly as a ground vertex standing
//! there would be (`../shared/design/METHOD.md`, "Rendering", steps 2–3: the ground's
//! analytic SVC times the other objects' field lookups at the point and the other
//! grounds' cuts, then equation (3)), but nothing is cached: a renderer asks for the
//! points its pixels show where the ground's vertex colours change too fast for a
//! triangle to interpolate (`crate::raster::detail`).

use std::sync::Arc;

use glam::{Quat, Vec3};
use rayon::prelude::*;
use viscut_core::merge::MergedCut;
use viscut_core::shade::ShadeContext;
use viscut_core::svc::SvcFunction;

use super::Engine;
use super::contact::{ContactShading, CorrectionScratch, ParallaxInputs, corrected_color};
use super::object::Receiver;
use super::parallax::{Parallax, Pivot};
use crate::RenderError;

/// Whether a ground point's brightest directions are corrected for parallax
/// (`super::parallax`; a choice, docs/DESIGN.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PointParallax {
    /// As at a vertex: the field's bilinear blend, but near contact as the engine's
    /// [`ContactShading`] says.
    Off,
    /// The `count` brightest leaves (those with at least 1% of the brightest's
    /// luminance) read through each corner's parallax.
    Bright {
        /// How many leaves at most.
        count: usize,
    },
    /// The same leaves, each corner's signed angular distance to the outline
    /// interpolated instead of its visibility; for a turned object, each corner's cut
    /// is read at the nearest leaf of the direction turned into its frame.
    Outline {
        /// How many leaves at most.
        count: usize,
    },
}

impl PointParallax {
    /// How many of the brightest leaves are corrected by default.
    pub const BRIGHT_LEAVES: usize = 64;

    /// [`PointParallax::Outline`] with the default count.
    pub fn outline() -> Self {
        PointParallax::Outline {
            count: Self::BRIGHT_LEAVES,
        }
    }
}

impl Default for PointParallax {
    fn default() -> Self {
        PointParallax::Bright {
            count: Self::BRIGHT_LEAVES,
        }
    }
}

/// A point of a ground to colour: where, and its albedo factor (1 without a texture).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundPoint {
    /// World position, on the ground's plane.
    pub x: Vec3,
    /// The ground's per-vertex albedo interpolated at the point (ignored where it has
    /// none).
    pub albedo: Vec3,
}

impl Engine {
    /// The colours of points of ground `g` for a viewer at `eye`, each merged and shaded
    /// as a vertex of the ground there would be, with the engine's current objects,
    /// lighting and fidelity, and the brightest directions corrected for parallax as
    /// `parallax` says. Refused for an object that is not a ground.
    pub fn ground_point_colors(
        &mut self,
        g: usize,
        points: &[GroundPoint],
        eye: Vec3,
        parallax: PointParallax,
    ) -> Result<Vec<Vec3>, RenderError> {
        let Some(obj) = self.objects.get(g) else {
            return Err(RenderError::NoObject {
                index: g,
                count: self.objects.len(),
            });
        };
        if !obj.is_ground() {
            return Err(RenderError::NotAGround {
                object: obj.name.clone(),
            });
        }
        if points.is_empty() {
            return Ok(Vec::new());
        }
        let merged: Vec<(MergedCut, Quat)> = self.merge_points(g, points);
        let mut frames: Vec<Quat> = Vec::new();
        for (_, f) in &merged {
            if !frames.contains(f) {
                frames.push(*f);
            }
        }
        let mut kept = self.cache.frames_to_shade(true);
        kept.extend(frames.iter().copied());
        self.lighting.prepare_frames(&self.tree, (&frames, &kept));
        let inputs = self.parallax_inputs(parallax);
        let lighting = &self.lighting;
        let cosine = self.ground.function == SvcFunction::Visibility;
        let contexts: Vec<(Quat, ShadeContext<'_>)> = frames
            .iter()
            .map(|&f| {
                let l = lighting.frame_light(&self.tree, f);
                (
                    f,
                    ShadeContext::new(l.light, l.dirs, cosine).with_records(l.records),
                )
            })
            .collect();
        let par = inputs.as_ref().map(|i| {
            let pivot = match parallax {
                PointParallax::Off => None,
                PointParallax::Bright { .. } => Some(Pivot::Centre),
                PointParallax::Outline { .. } => i.outline.as_ref().map(Pivot::Outline),
            };
            i.parallax((&self.tree, &self.objects, g), pivot, self.contact, cosine)
        });
        let shader = PointShader {
            obj: &self.objects[g],
            g,
            eye,
            cosine,
            contexts: &contexts,
            par: par.as_ref(),
        };
        Ok(merged
            .par_iter()
            .zip(points)
            .map_init(CorrectionScratch::default, |scratch, (m, p)| {
                shader.color(m, p, scratch)
            })
            .collect())
    }

    /// What the parallax correction reads: `None` for [`PointParallax::Off`] with
    /// [`ContactShading::Blend`], or a light with no leaf to correct. Without a
    /// correction elsewhere the engine's own inputs serve, as at its vertices.
    fn parallax_inputs(&mut self, parallax: PointParallax) -> Option<Arc<ParallaxInputs>> {
        let (count, outline) = match parallax {
            PointParallax::Off => return self.contact_inputs(),
            PointParallax::Bright { count } => (count, self.contact == ContactShading::Outline),
            PointParallax::Outline { count } => (count, true),
        };
        let scene = (&*self.tree, &self.lighting.light, &self.objects[..]);
        ParallaxInputs::new(scene, count, outline).map(Arc::new)
    }

    /// The merged cut of each point of ground `g`, and its frame.
    fn merge_points(&self, g: usize, points: &[GroundPoint]) -> Vec<(MergedCut, Quat)> {
        let pass = self.merge_pass(None);
        let obj = &self.objects[g];
        points
            .par_iter()
            .map_init(Default::default, |scratch, p| {
                let at = Receiver {
                    object: g,
                    vertex: 0,
                    kind: &obj.kind,
                    x: p.x,
                    normal: Some(obj.world_normal(0)),
                };
                let mut out = MergedCut::default();
                let f = pass.merge_all(&at, scratch, &mut out);
                (out, f)
            })
            .collect()
    }
}

/// Shades merged points of one ground.
struct PointShader<'a> {
    obj: &'a super::Object,
    g: usize,
    eye: Vec3,
    cosine: bool,
    contexts: &'a [(Quat, ShadeContext<'a>)],
    /// The parallax correction, if any.
    par: Option<&'a Parallax<'a>>,
}

impl PointShader<'_> {
    /// The colour of point `p` with merged cut `m` in frame `f`, its brightest leaves
    /// corrected for parallax where it was merged in the world frame.
    fn color(
        &self,
        (m, f): &(MergedCut, Quat),
        p: &GroundPoint,
        scratch: &mut CorrectionScratch,
    ) -> Vec3 {
        let (_, ctx) = self
            .contexts
            .iter()
            .find(|(h, _)| h == f)
            .expect("a context for every frame");
        let n = self.obj.world_normal(0);
        let wo = (self.eye - p.x).normalize_or(n);
        let inv = f.inverse();
        let shading = self.obj.vertex_shading();
        corrected_color(
            self.par,
            ((self.g, p.x), (m, *f)),
            (ctx, inv * n, inv * wo, self.cosine),
            scratch,
            |shade| shading.color_at(p.albedo, shade),
        )
    }
}
