//! Ground receivers near contact (issue 13; docs/DESIGN.md, "Ground vertices near
//! contact").
//!
//! Where an object stands on its ground field's plane, the field's refinement splits
//! the cells beside it (`viscut_core::field::refine`), and a ground vertex whose lookup
//! lands in such a cell sits where the object's outline in its sky moves fastest: a
//! point at distance d from the surface sees that outline move by δ/d radians when it
//! moves by δ. There the bilinear blend of the 4 corners' cuts is a ramp across the
//! cell, and a low sun's shadow edge, one leaf wide, is half lit at every point of it.
//! With [`ContactShading::Outline`] (the default) such a receiver reads the brightest
//! leaves of the light through the corners' signed angular distances to their
//! outlines instead (`super::parallax`, [`super::parallax::Pivot::Outline`]): each
//! corner's distance from leaf k to its outline, blended with the same weights,
//! places the outline inside the cell. The merged cut is kept, and the colour is
//! corrected at those leaves by Δ_k = (warp_k − lin_k) · m_k / lin_k (the parallax
//! module's docs), so everything else — the other leaves, the other objects' spheres,
//! the grounds' exact cuts — is as the merge made it.
//!
//! The correction depends on what the merged cut depends on (the objects' poses) and on
//! the light (which leaves are brightest), so a vertex re-merged after a move is
//! corrected again when it is shaded, and a lighting edit re-shades every vertex as
//! before: the cache stays equal to a full recompute.

use std::sync::Arc;

use glam::{Quat, Vec3};
use viscut_core::light::LightTree;
use viscut_core::merge::MergedCut;
use viscut_core::shade::ShadeContext;
use viscut_core::sphere::NearestDirection;
use viscut_core::tree::DirectionTree;

use super::Engine;
use super::object::{Object, ObjectKind};
use super::parallax::{BrightLeaves, Outline, Parallax, ParallaxScratch, Pivot};

/// How a ground receiver reads an object's ground field where its lookup lands in a cell
/// the refinement near contact split (a choice; docs/DESIGN.md).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactShading {
    /// The bilinear blend of the corners' cuts, as in every other cell.
    Blend,
    /// The brightest leaves through the corners' signed distances to their outlines.
    #[default]
    Outline,
}

viscut_choice::choices! {
    ContactShading, "contact shading", String, |m| m;
    Blend => "blend",
    Outline => "outline",
}

/// How many of the brightest leaves a correction reads (as the per-pixel corrections
/// do by default), and the fraction of the brightest's luminance a leaf must have to be
/// one of them.
const BRIGHT: (usize, f32) = (super::PointParallax::BRIGHT_LEAVES, 0.01);

/// What the parallax corrections read, made once for a light: the leaves corrected, a
/// nearest-leaf lookup, every object's bounding sphere and, for the outline's signed
/// distances, the bright leaves' neighbourhoods.
pub(super) struct ParallaxInputs {
    /// The leaves corrected.
    pub bright: BrightLeaves,
    /// A nearest-leaf lookup.
    pub nearest: NearestDirection,
    /// Every object's bounding sphere (object frame).
    pub spheres: Vec<(Vec3, f32)>,
    /// The bright leaves' neighbourhoods, for [`Pivot::Outline`].
    pub outline: Option<Outline>,
}

impl ParallaxInputs {
    /// The inputs for at most `count` bright leaves of `light` (with the outline's
    /// neighbourhoods if `outline`); `None` for a light with no leaf to correct.
    pub fn new(
        (tree, light, objects): (&DirectionTree, &LightTree, &[Object]),
        count: usize,
        outline: bool,
    ) -> Option<Self> {
        let bright = BrightLeaves::of(light, count, BRIGHT.1);
        if bright.leaves.is_empty() {
            return None;
        }
        let outline = outline.then(|| Outline::of(tree, &bright));
        Some(Self {
            bright,
            nearest: NearestDirection::new(tree.leaf_dirs()),
            spheres: objects.iter().map(|o| o.mesh.bounding_sphere()).collect(),
            outline,
        })
    }

    /// The corrections of ground `g`'s receivers: through `pivot` in cells of the base
    /// grid (`None`: none there), and near contact as `contact` says.
    pub fn parallax<'a>(
        &'a self,
        (tree, objects, g): (&'a DirectionTree, &'a [Object], usize),
        pivot: Option<Pivot<'a>>,
        contact: ContactShading,
        cosine: bool,
    ) -> Parallax<'a> {
        Parallax {
            tree,
            nearest: &self.nearest,
            objects,
            bright: &self.bright,
            spheres: &self.spheres,
            cosine_in_cut: (!cosine).then(|| objects[g].world_normal(0)),
            pivot,
            contact: match contact {
                ContactShading::Outline => self.outline.as_ref(),
                ContactShading::Blend => None,
            },
        }
    }
}

/// Per-thread buffers of [`corrected_color`].
pub(super) type CorrectionScratch = (ParallaxScratch, Vec<(u32, f32)>);

/// The colour shade(m) of a ground receiver at world point x of ground `g`, with its
/// merged cut `m` in frame `f`, its normal `n` and view direction `wo` taken into that
/// frame, plus the parallax corrections `par` makes at its brightest leaves (only where
/// it was merged in the world frame); `cosine`: the ground's SVC holds visibility alone,
/// so the corrections take the cosine at shading. `color` applies the receiver's
/// albedo to a BRDF-weighted sum.
pub(super) fn corrected_color(
    par: Option<&Parallax<'_>>,
    ((g, x), (m, f)): ((usize, Vec3), (&MergedCut, Quat)),
    (ctx, n, wo, cosine): (&ShadeContext<'_>, Vec3, Vec3, bool),
    (scratch, deltas): &mut CorrectionScratch,
    color: impl FnOnce(&dyn Fn(&viscut_core::brdf::Brdf) -> Vec3) -> Vec3,
) -> Vec3 {
    deltas.clear();
    if let (Some(par), true) = (par, f == Quat::IDENTITY) {
        par.corrections((g, x), m, scratch, deltas);
        if cosine {
            let first = par.tree.leaf_count() - 1;
            for (k, d) in deltas.iter_mut() {
                *d *= n.dot(ctx.node_dirs[first + *k as usize]).max(0.0);
            }
        }
    }
    color(&|b| {
        let c = ctx.shade(m, b, n, wo);
        if deltas.is_empty() {
            c
        } else {
            c + ctx.shade_leaf_list(deltas, b, n, wo)
        }
    })
}

impl Engine {
    /// How ground receivers near contact read the objects' ground fields
    /// ([`ContactShading`]); a change re-shades every vertex at the next update.
    pub fn set_contact_shading(&mut self, c: ContactShading) {
        if self.contact != c {
            self.contact = c;
            self.cache.invalidate_all_shading();
        }
    }

    /// How ground receivers near contact read the objects' ground fields.
    pub fn contact_shading(&self) -> ContactShading {
        self.contact
    }

    /// The inputs of the ground vertices' corrections near contact for the current
    /// light, made at the first shading after a lighting edit; `None` with
    /// [`ContactShading::Blend`], without an object that has a ground field, or for a
    /// light with no leaf to correct.
    pub(super) fn contact_inputs(&mut self) -> Option<Arc<ParallaxInputs>> {
        let fields = self.objects.iter().any(|o| {
            matches!(
                o.kind,
                ObjectKind::Mesh {
                    ground: Some(_),
                    ..
                }
            )
        });
        if self.contact == ContactShading::Blend || !fields {
            return None;
        }
        if self.contact_cache.is_none() {
            let made = ParallaxInputs::new(
                (&self.tree, &self.lighting.light, &self.objects),
                BRIGHT.0,
                true,
            );
            self.contact_cache = Some(made.map(Arc::new));
        }
        self.contact_cache.clone().flatten()
    }
}
