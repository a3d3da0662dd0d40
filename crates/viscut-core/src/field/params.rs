//! Sampling parameters of the fields (METHOD.md, "Cuts", VCF sampling): S spheres of
//! 6 G² points with radii from `inner` r to `outer` r, spaced by [`RadiusSpacing`], and
//! the rings and sectors of a ground field.

use crate::error::CoreError;

/// How the field's sphere radii are spaced.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum RadiusSpacing {
    /// Evenly spaced radii.
    #[default]
    Linear,
    /// Geometrically spaced radii.
    Geometric,
}

viscut_choice::choices! {
    RadiusSpacing, "radius spacing", CoreError, CoreError::InvalidParameter;
    Linear => "linear",
    Geometric => "geometric",
}

viscut_choice::codes! { RadiusSpacing: u32; Linear = 0, Geometric = 1 }

/// Sampling parameters of a field.
///
/// | name | default | meaning |
/// |---|---|---|
/// | `spheres` | 32 | S, concentric spheres |
/// | `grid` | 32 | G, grid cells per cube-face edge |
/// | `inner` | 0.2 | r_in / r |
/// | `outer` | 10 | r_out / r |
/// | `spacing` | linear | how radii are spaced |
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FieldParams {
    /// Number of spheres S.
    pub spheres: u32,
    /// Grid cells per face edge G.
    pub grid: u32,
    /// Innermost radius over the bounding radius.
    pub inner: f32,
    /// Outermost radius over the bounding radius.
    pub outer: f32,
    /// Radius spacing.
    pub spacing: RadiusSpacing,
}

impl Default for FieldParams {
    fn default() -> Self {
        Self {
            spheres: 32,
            grid: 32,
            inner: 0.2,
            outer: 10.0,
            spacing: RadiusSpacing::Linear,
        }
    }
}

impl FieldParams {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), CoreError> {
        if !(2..=256).contains(&self.spheres) || !(1..=256).contains(&self.grid) {
            return Err(CoreError::InvalidParameter(format!(
                "a field needs 2..=256 spheres and a 1..=256 grid, got {} and {}",
                self.spheres, self.grid
            )));
        }
        if !(self.inner > 0.0 && self.outer > self.inner && self.outer.is_finite()) {
            return Err(CoreError::InvalidParameter(format!(
                "field radii need 0 < inner < outer, got {} and {}",
                self.inner, self.outer
            )));
        }
        Ok(())
    }

    /// Points per sphere, 6 G².
    pub fn points_per_sphere(&self) -> usize {
        6 * (self.grid as usize).pow(2)
    }

    /// Points in all, 6 G² S.
    pub fn point_count(&self) -> usize {
        self.points_per_sphere() * self.spheres as usize
    }
}

/// Sampling parameters of a [`GroundField`](super::GroundField).
///
/// | name | default | meaning |
/// |---|---|---|
/// | `enabled` | true | whether objects over a ground keep a ground field |
/// | `near_rings` | 96 | rings evenly spaced out to ρ_near |
/// | `far_rings` | 32 | rings geometrically spaced from ρ_near to the field's range |
/// | `sectors` | 512 | points per ring |
/// | `near` | 2 | ρ_near / r |
/// | `contact` | 0.03 | refinement near contact: cells within this many r of the surface may be split (0: none) |
/// | `contact_cell` | 0.002 | smallest refined cell edge / r |
/// | `contact_budget` | 2 | at most this many refinement points per base point (1 until BENCHMARKS §29) |
/// | `contact_spread` | 0.001 | a cell is split when its corner cuts spread over more than this cosine-weighted fraction of the sky |
///
/// The defaults put rings 0.021 r apart and points 0.012 r apart along the ring at
/// ρ = r, where an object's base meets the ground, against 0.32 r between the spheres
/// (linear) there: 65,536 points, a third of the spheres' 196,608. The sectors were 256
/// until the per-pixel reference showed that a low sun's long shadow, whose outlines run
/// along the rays from the object and so across the sectors, needs 512 in the far rings
/// (docs/BENCHMARKS.md §25).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GroundFieldParams {
    /// Whether objects over a ground keep a ground field.
    pub enabled: bool,
    /// Evenly spaced rings.
    pub near_rings: u32,
    /// Geometrically spaced rings beyond them.
    pub far_rings: u32,
    /// Points per ring.
    pub sectors: u32,
    /// Radius of the evenly spaced part over the bounding radius.
    pub near: f32,
    /// Cells whose centre lies within this many bounding radii of the object's surface
    /// may be refined (0: no refinement; see [`crate::field::refine`]).
    pub contact: f32,
    /// The smallest refined cell edge, in bounding radii.
    pub contact_cell: f32,
    /// A cell is split when its corner cuts spread over more than this fraction of the
    /// cosine-weighted sky ([`crate::field::refine::spread`]).
    pub contact_spread: f32,
    /// At most this many refinement points per base point (the cells that score
    /// highest are split first when a level would exceed it).
    pub contact_budget: f32,
}

impl Default for GroundFieldParams {
    fn default() -> Self {
        Self {
            enabled: true,
            near_rings: 96,
            far_rings: 32,
            sectors: 512,
            near: 2.0,
            contact: 0.03,
            contact_cell: 0.002,
            contact_spread: 0.001,
            contact_budget: 2.0,
        }
    }
}

impl GroundFieldParams {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), CoreError> {
        if !(1..=4096).contains(&self.near_rings)
            || !(1..=4096).contains(&self.far_rings)
            || !(3..=4096).contains(&self.sectors)
        {
            return Err(CoreError::InvalidParameter(format!(
                "a ground field needs 1..=4096 near and far rings and 3..=4096 sectors, got {}, {} and {}",
                self.near_rings, self.far_rings, self.sectors
            )));
        }
        if !(self.near > 0.0 && self.near.is_finite()) {
            return Err(CoreError::InvalidParameter(format!(
                "a ground field's near radius must be positive, got {}",
                self.near
            )));
        }
        let nonneg = |v: f32| v >= 0.0 && v.is_finite();
        if !(nonneg(self.contact)
            && self.contact_cell > 0.0
            && self.contact_cell.is_finite()
            && nonneg(self.contact_spread))
        {
            return Err(CoreError::InvalidParameter(format!(
                "a ground field's contact refinement needs contact ≥ 0, contact_cell > 0, contact_spread ≥ 0 and contact_budget in 0..=64, got {}, {}, {} and {}",
                self.contact, self.contact_cell, self.contact_spread, self.contact_budget
            )));
        }
        Ok(())
    }

    /// Whether cells near contact are refined.
    pub fn refines(&self) -> bool {
        self.contact > 0.0
    }

    /// Base points (rings × sectors); a refinement adds its own after them.
    pub fn point_count(&self) -> usize {
        (self.near_rings + self.far_rings) as usize * self.sectors as usize
    }
}
