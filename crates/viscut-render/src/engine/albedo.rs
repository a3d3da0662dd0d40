//! Per-vertex albedo (a glTF base-colour texture or vertex colours, sampled at the
//! vertices): it multiplies the base colour c of the object's material
//! ([`viscut_core::brdf::Brdf::diffuse`]).
//!
//! Every model is affine in c, and equation (3) of METHOD.md is linear in f_r, so a
//! vertex of albedo a has exactly
//!
//! ```text
//!     L(c ⊙ a) = L(0) + (c ⊙ a) ⊙ (L(1) − L(0))      (per channel)
//! ```
//!
//! where L(b) is the vertex shaded with the base colour set to b: two shadings per
//! vertex, one where L(0) is known to be zero (Lambert, unlit). An object without an
//! albedo is shaded once, with its material as it is.

use glam::Vec3;
use viscut_core::brdf::Brdf;

use super::Object;

/// How an object's vertices turn shadings into colours.
#[derive(Clone, Debug)]
pub struct VertexShading<'a> {
    brdf: &'a Brdf,
    albedo: Option<Albedo<'a>>,
}

#[derive(Clone, Debug)]
struct Albedo<'a> {
    values: &'a [Vec3],
    base: Vec3,
    black: Option<Brdf>,
    white: Brdf,
}

impl Object {
    /// How this object's vertices are coloured.
    pub fn vertex_shading(&self) -> VertexShading<'_> {
        VertexShading {
            brdf: &self.brdf,
            albedo: self.albedo.as_deref().map(|values| {
                let black = self.brdf.with_base([0.0; 3]);
                Albedo {
                    values,
                    base: Vec3::from(self.brdf.diffuse()),
                    // L(0) is zero where the base colour is all the model reflects.
                    black: (!matches!(black, Brdf::Lambert(_) | Brdf::Unlit(_))).then_some(black),
                    white: self.brdf.with_base([1.0; 3]),
                }
            }),
        }
    }
}

impl VertexShading<'_> {
    /// The colour of vertex `v`, given how to shade it with a material.
    #[inline]
    pub fn color(&self, v: usize, shade: impl Fn(&Brdf) -> Vec3) -> Vec3 {
        self.color_with(|a| a.values[v], shade)
    }

    /// The colour of a surface point whose albedo factor is `albedo` (the object's
    /// per-vertex albedo interpolated there; ignored where the object has none).
    #[inline]
    pub fn color_at(&self, albedo: Vec3, shade: impl Fn(&Brdf) -> Vec3) -> Vec3 {
        self.color_with(|_| albedo, shade)
    }

    #[inline]
    fn color_with(&self, albedo: impl Fn(&Albedo) -> Vec3, shade: impl Fn(&Brdf) -> Vec3) -> Vec3 {
        match &self.albedo {
            None => shade(self.brdf),
            Some(a) => {
                let l0 = a.black.as_ref().map_or(Vec3::ZERO, &shade);
                let l1 = shade(&a.white);
                l0 + a.base * albedo(a) * (l1 - l0)
            }
        }
    }
}
