//! The self-visibility cut (SVC) as a concept: what an SVC is a cut of, and its value at
//! a leaf direction that nothing occludes (METHOD.md, "Shading" equation (2) and "Cuts",
//! SVC).
//!
//! At a vertex x with normal n the paper's SVC is a cut of Ṽ_s(x, ω) = V_s(x, ω) ·
//! max(0, n·ω), V_s the vertex's visibility against its own object. viscut may instead
//! cut V_s alone, 0 below the tangent plane (n·ω ≤ 0), and apply the cosine at shading
//! ([`SvcFunction`]). Where a direction escapes (V_s = 1) the SVC's function is
//! [`SvcFunction::unoccluded`] of the cosine n·ω; where it is blocked, 0. A planar ground
//! does not shadow itself, so its SVC is that unoccluded value at every leaf
//! ([`ground_leaf_function`]).

use glam::Vec3;

use crate::error::CoreError;

/// What an SVC is a cut of (choice).
///
/// The paper's SVC is Ṽ_s = V_s · max(0, n·ω): [`SvcFunction::VisibilityCosine`]. With
/// [`SvcFunction::Visibility`] (default) the cut holds V_s alone, 0 below the tangent
/// plane, and shading applies the cosine at each node's direction
/// ([`crate::shade::ShadeContext::cosine`]): the cut is then exact (binary, zero error
/// threshold, 1-bit values) and only the solid-angle threshold limits node size.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum SvcFunction {
    /// V_s, with the cosine applied at shading.
    #[default]
    Visibility,
    /// V_s · max(0, n·ω), as the paper.
    VisibilityCosine,
}

impl SvcFunction {
    /// The SVC's leaf function where the direction is not occluded (V_s = 1), given the
    /// cosine n·ω of the leaf direction ω with the normal n: max(0, n·ω) for
    /// [`SvcFunction::VisibilityCosine`], 1 above the tangent plane (n·ω > 0) and 0 on
    /// or below it for [`SvcFunction::Visibility`].
    #[inline]
    pub fn unoccluded(self, cosine: f32) -> f32 {
        match self {
            SvcFunction::VisibilityCosine => cosine.max(0.0),
            SvcFunction::Visibility => f32::from(cosine > 0.0),
        }
    }
}

viscut_choice::choices! {
    SvcFunction, "SVC function", CoreError, CoreError::InvalidParameter;
    Visibility => "visibility",
    VisibilityCosine => "visibility-cosine",
}

viscut_choice::codes! { SvcFunction: u8; Visibility = 0, VisibilityCosine = 1 }

/// The ground's analytic SVC function at every leaf direction (`leaf_dirs`, leaf
/// order): a plane does not shadow itself, so V_s = 1 above it, and with the ground's
/// normal +y the cosine is the direction's y: [`SvcFunction::unoccluded`]`(ω.y)`, 0
/// below the tangent plane.
pub fn ground_leaf_function(function: SvcFunction, leaf_dirs: &[Vec3]) -> Vec<f32> {
    leaf_dirs.iter().map(|d| function.unoccluded(d.y)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unoccluded_values() {
        assert_eq!(SvcFunction::VisibilityCosine.unoccluded(0.25), 0.25);
        assert_eq!(SvcFunction::VisibilityCosine.unoccluded(-0.5), 0.0);
        assert_eq!(SvcFunction::Visibility.unoccluded(0.25), 1.0);
        assert_eq!(SvcFunction::Visibility.unoccluded(0.0), 0.0);
        let dirs = [Vec3::Y, -Vec3::Y, Vec3::new(0.6, 0.8, 0.0)];
        assert_eq!(
            ground_leaf_function(SvcFunction::VisibilityCosine, &dirs),
            [1.0, 0.0, 0.8]
        );
        assert_eq!(
            ground_leaf_function(SvcFunction::Visibility, &dirs),
            [1.0, 0.0, 1.0]
        );
    }
}
