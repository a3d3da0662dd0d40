//! The sphere field of a VCF (METHOD.md, "Cuts" (VCF sampling) and "Rendering", step 2):
//! S concentric spheres around the bounding sphere's centre, radii r_i by the spacing,
//! point (s, f, j, i) at index ((s · 6 + f) · G + j) · G + i. A lookup at distance d
//! takes the two enclosing spheres with radial weight t = (d − r_i)/(r_{i+1} − r_i)
//! (clamped to the innermost sphere below r_in) and the 4 bilinear cube-grid corners on
//! each: 8 points whose trilinear weights sum to 1.

use glam::Vec3;

use super::cube::{bilinear, face_point};
use super::params::{FieldParams, RadiusSpacing};
use crate::error::CoreError;

/// A field's geometry: parameters plus the object's bounding sphere.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldGeometry {
    params: FieldParams,
    centre: Vec3,
    radius: f32,
    radii: Vec<f32>,
}

/// The 8 sample points around a position and their trilinear weights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldLookup {
    /// Point indices.
    pub points: [u32; 8],
    /// Weights, summing to 1.
    pub weights: [f32; 8],
}

impl FieldGeometry {
    /// The field around a bounding sphere (centre, radius) in the object's frame.
    pub fn new(params: FieldParams, centre: Vec3, radius: f32) -> Result<Self, CoreError> {
        params.validate()?;
        if !(radius > 0.0 && radius.is_finite() && centre.is_finite()) {
            return Err(CoreError::InvalidParameter(format!(
                "a field needs a finite bounding sphere, got centre {centre} radius {radius}"
            )));
        }
        let s = params.spheres as usize;
        let (a, b) = (params.inner * radius, params.outer * radius);
        let radii = (0..s)
            .map(|i| {
                let t = i as f32 / (s - 1) as f32;
                match params.spacing {
                    RadiusSpacing::Linear => a + t * (b - a),
                    RadiusSpacing::Geometric => a * (b / a).powf(t),
                }
            })
            .collect();
        Ok(Self {
            params,
            centre,
            radius,
            radii,
        })
    }

    /// The sampling parameters.
    pub fn params(&self) -> &FieldParams {
        &self.params
    }

    /// Centre of the spheres (object frame).
    pub fn centre(&self) -> Vec3 {
        self.centre
    }

    /// The object's bounding radius r.
    pub fn radius(&self) -> f32 {
        self.radius
    }

    /// Radii of the spheres.
    pub fn radii(&self) -> &[f32] {
        &self.radii
    }

    /// Radius of the outermost sphere: the field's range.
    pub fn range(&self) -> f32 {
        *self.radii.last().unwrap()
    }

    /// Number of sample points.
    pub fn point_count(&self) -> usize {
        self.params.point_count()
    }

    /// Position (object frame) of sample point `index`.
    pub fn point(&self, index: usize) -> Vec3 {
        let g = self.params.grid as usize;
        let i = index % g;
        let j = (index / g) % g;
        let f = (index / (g * g)) % 6;
        let s = index / (6 * g * g);
        self.centre + face_point(f, i as i64, j as i64, g) * self.radii[s]
    }

    /// The 8 points around `x` (object frame) with trilinear weights; `None` outside
    /// the outermost sphere.
    pub fn lookup(&self, x: Vec3) -> Option<FieldLookup> {
        let rel = x - self.centre;
        let d = rel.length();
        if !(d <= self.range()) {
            return None;
        }
        let (s0, t) = if d <= self.radii[0] {
            (0, 0.0)
        } else {
            let s = self
                .radii
                .partition_point(|&r| r <= d)
                .clamp(1, self.radii.len() - 1)
                - 1;
            let (ra, rb) = (self.radii[s], self.radii[s + 1]);
            (s, ((d - ra) / (rb - ra)).clamp(0.0, 1.0))
        };
        let dir = if d > 0.0 { rel / d } else { Vec3::Y };
        let g = self.params.grid as usize;
        let (corners, bw) = bilinear(dir, g);
        let per_sphere = (6 * g * g) as u32;
        let mut out = FieldLookup {
            points: [0; 8],
            weights: [0.0; 8],
        };
        let s1 = (s0 + 1).min(self.radii.len() - 1);
        for k in 0..4 {
            out.points[k] = s0 as u32 * per_sphere + corners[k];
            out.weights[k] = bw[k] * (1.0 - t);
            out.points[4 + k] = s1 as u32 * per_sphere + corners[k];
            out.weights[4 + k] = bw[k] * t;
        }
        Some(out)
    }
}
