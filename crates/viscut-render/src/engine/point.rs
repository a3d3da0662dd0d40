//! Colours of arbitrary points of a ground, between its vertices (issue 13, "Crisp
//! shadow edges"): each point is merged and shaded exactly as a ground vertex standing
//! there would be (`../shared/design/METHOD.md`, "Rendering", steps 2–3: the ground's
//! analytic SVC times the other objects' field lookups at the point and the other
//! grounds' cuts, then equation (3)), but nothing is cached: a renderer asks for the
//! points its pixels show where the ground's vertex colours change too fast for a
//! triangle to interpolate (`crate::raster::detail`).

use glam::{Quat, Vec3};
use rayon::prelude::*;
use viscut_core::merge::MergedCut;
use viscut_core::shade::ShadeContext;
use viscut_core::svc::SvcFunction;

use super::Engine;
use super::object::Receiver;
use super::parallax::{BrightLeaves, Outline, Parallax, ParallaxScratch, Pivot};
use crate::RenderError;
use viscut_core::sphere::NearestDirection;

/// Whether a ground point's brightest directions are corrected for parallax
/// (`super::parallax`; a choice, docs/DESIGN.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PointParallax {
    /// The field's bilinear blend, as at a vertex.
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
        let inputs = self.parallax_inputs(parallax);
        let par = inputs.as_ref().map(|i| Parallax {
            tree: &self.tree,
            nearest: &i.nearest,
            objects: &self.objects,
            bright: &i.bright,
            spheres: &i.spheres,
            cosine_in_cut: (!cosine).then(|| self.objects[g].world_normal(0)),
            pivot: i.outline.as_ref().map_or(Pivot::Centre, Pivot::Outline),
        });
        let shader = PointShader {
            obj: &self.objects[g],
            g,
            eye,
            cosine,
            contexts: &contexts,
            par: par.as_ref(),
            first: self.tree.leaf_count() - 1,
        };
        Ok(merged
            .par_iter()
            .zip(points)
            .map_init(
                || (ParallaxScratch::default(), Vec::new()),
                |scratch, (m, p)| shader.color(m, p, scratch),
            )
            .collect())
    }

    /// What the parallax correction reads: the leaves it corrects, a nearest-leaf
    /// lookup, and every object's bounding sphere; `None` for [`PointParallax::Off`] or
    /// a light with no leaf to correct.
    fn parallax_inputs(&self, parallax: PointParallax) -> Option<ParallaxInputs> {
        let (count, outline) = match parallax {
            PointParallax::Off => return None,
            PointParallax::Bright { count } => (count, false),
            PointParallax::Outline { count } => (count, true),
        };
        let bright = BrightLeaves::of(&self.lighting.light, count, 0.01);
        if bright.leaves.is_empty() {
            return None;
        }
        let spheres = self
            .objects
            .iter()
            .map(|o| o.mesh.bounding_sphere())
            .collect();
        let outline = outline.then(|| Outline::of(&self.tree, &bright));
        Some(ParallaxInputs {
            outline,
            bright,
            nearest: NearestDirection::new(self.tree.leaf_dirs()),
            spheres,
        })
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

/// What [`Parallax`] borrows.
struct ParallaxInputs {
    /// The leaves corrected.
    bright: BrightLeaves,
    /// A nearest-leaf lookup.
    nearest: NearestDirection,
    /// Every object's bounding sphere (centre, radius).
    spheres: Vec<(Vec3, f32)>,
    /// The bright leaves' neighbourhoods, for [`Pivot::Outline`].
    outline: Option<Outline>,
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
    /// The first leaf's level-order index.
    first: usize,
}

impl PointShader<'_> {
    /// The colour of point `p` with merged cut `m` in frame `f`, its brightest leaves
    /// corrected for parallax where it was merged in the world frame.
    fn color(
        &self,
        (m, f): &(MergedCut, Quat),
        p: &GroundPoint,
        (scratch, deltas): &mut (ParallaxScratch, Vec<(u32, f32)>),
    ) -> Vec3 {
        let (_, ctx) = self
            .contexts
            .iter()
            .find(|(h, _)| h == f)
            .expect("a context for every frame");
        let n = self.obj.world_normal(0);
        let wo = (self.eye - p.x).normalize_or(n);
        let inv = f.inverse();
        let (nf, wof) = (inv * n, inv * wo);
        deltas.clear();
        if let (Some(par), true) = (self.par, *f == Quat::IDENTITY) {
            par.corrections((self.g, p.x), m, scratch, deltas);
            if self.cosine {
                for (k, d) in deltas.iter_mut() {
                    *d *= nf.dot(ctx.node_dirs[self.first + *k as usize]).max(0.0);
                }
            }
        }
        self.obj.vertex_shading().color_at(p.albedo, |b| {
            let c = ctx.shade(m, b, nf, wof);
            if deltas.is_empty() {
                c
            } else {
                c + ctx.shade_leaf_list(deltas, b, nf, wof)
            }
        })
    }
}
