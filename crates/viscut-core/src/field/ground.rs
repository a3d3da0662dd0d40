//! The ground field (see [`crate::field`], "Ground fields"): points on rings around the
//! axis through the object's centre, on the plane y = h of the object's frame where its
//! ground receivers lie; ρ_k evenly spaced out to ρ_near, then geometrically out to
//! ρ_max = sqrt(r_out² − (h − c_y)²), M sectors per ring, point (k, m) at index k · M + m.
//! A lookup takes the two enclosing rings and sectors with bilinear weights; where the
//! weighted corners lie on both sides of the object's [`Footprint`], only those on the
//! point's side keep their weights (renormalised).

use std::sync::Arc;

use glam::Vec3;

use super::footprint::Footprint;
use super::params::GroundFieldParams;
use super::refine::{Refinement, Rings};
use super::spheres::FieldGeometry;
use crate::error::CoreError;

/// A ground field's geometry: points on the plane y = `height` of the object's frame
/// (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct GroundField {
    params: GroundFieldParams,
    centre: Vec3,
    radius: f32,
    radii: Vec<f32>,
    refinement: Refinement,
    /// The object's footprint and which sample points lie inside it (`None` without one).
    sides: Option<Arc<Sides>>,
}

/// A footprint and the side of it each sample point is on.
#[derive(Debug, PartialEq)]
struct Sides {
    footprint: Footprint,
    /// Bit i: sample point i lies inside the footprint.
    inside: Vec<u64>,
}

/// The 4 ground-field points around a position and their bilinear weights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundLookup {
    /// Point indices.
    pub points: [u32; 4],
    /// Weights, summing to 1.
    pub weights: [f32; 4],
}

impl GroundField {
    /// The ground field of `field`'s object on the plane y = `height` (object frame),
    /// which must cut the field's outermost sphere.
    pub fn new(
        params: GroundFieldParams,
        field: &FieldGeometry,
        height: f32,
    ) -> Result<Self, CoreError> {
        params.validate()?;
        let c = field.centre();
        let dy = height - c.y;
        let range2 = field.range().powi(2) - dy * dy;
        if !(height.is_finite() && range2 > 0.0) {
            return Err(CoreError::InvalidParameter(format!(
                "the ground plane y = {height} does not cut the object's field (centre height {}, range {})",
                c.y,
                field.range()
            )));
        }
        let range = range2.sqrt();
        let near = (params.near * field.radius()).min(range * 0.5);
        let (k, m) = (params.near_rings as usize, params.far_rings as usize);
        let step = near / k as f32;
        let mut radii: Vec<f32> = (1..=k).map(|i| i as f32 * step).collect();
        radii.extend((1..=m).map(|i| near * (range / near).powf(i as f32 / m as f32)));
        *radii.last_mut().unwrap() = range;
        Ok(Self {
            params,
            centre: Vec3::new(c.x, height, c.z),
            radius: field.radius(),
            radii,
            refinement: Refinement::default(),
            sides: None,
        })
    }

    /// This field with `refinement`'s points after its base points (see
    /// [`crate::field::refine`]); `refinement` must come from this field's ring grid.
    pub fn with_refinement(mut self, refinement: Refinement) -> Self {
        self.refinement = refinement;
        // The footprint's sides are of the points there were.
        self.sides = None;
        self
    }

    /// This field with the object's footprint on its plane (see the module docs); set
    /// after the refinement, whose points it classifies too (a later refinement drops
    /// it).
    pub fn with_footprint(mut self, footprint: Footprint) -> Self {
        let mut inside = vec![0u64; self.point_count().div_ceil(64)];
        for i in 0..self.point_count() {
            let p = self.point(i);
            if footprint.contains(p.x, p.z) {
                inside[i / 64] |= 1 << (i % 64);
            }
        }
        // A footprint no sample point lies in changes no lookup.
        self.sides = inside
            .iter()
            .any(|&w| w != 0)
            .then(|| Arc::new(Sides { footprint, inside }));
        self
    }

    /// The object's footprint on the plane, if it has one that holds sample points.
    pub fn footprint(&self) -> Option<&Footprint> {
        self.sides.as_deref().map(|s| &s.footprint)
    }

    /// `l` at `x` with only the corners on `x`'s side of the footprint weighted, where
    /// its corners lie on both sides (see the module docs).
    fn separated(&self, x: Vec3, mut l: GroundLookup) -> GroundLookup {
        let Some(sides) = self.sides.as_deref() else {
            return l;
        };
        let is_inside = |i: u32| {
            sides
                .inside
                .get(i as usize / 64)
                .is_some_and(|w| w & (1 << (i % 64)) != 0)
        };
        let side_of = l.points.map(is_inside);
        let weighted = |side: bool| (0..4).any(|i| l.weights[i] > 0.0 && side_of[i] == side);
        if !(weighted(true) && weighted(false)) {
            return l;
        }
        let side = sides.footprint.contains(x.x, x.z);
        let kept: f32 = (0..4)
            .filter(|&i| side_of[i] == side)
            .map(|i| l.weights[i])
            .sum();
        for i in 0..4 {
            l.weights[i] = if side_of[i] == side {
                l.weights[i] / kept
            } else {
                0.0
            };
        }
        l
    }

    /// The refinement near contact (empty when there is none).
    pub fn refinement(&self) -> &Refinement {
        &self.refinement
    }

    /// The point of the plane on the field's axis (object frame).
    pub fn centre(&self) -> Vec3 {
        self.centre
    }

    /// Number of base points (rings × sectors), which come first.
    pub fn base_point_count(&self) -> usize {
        self.params.point_count()
    }

    /// Whether point `p` is one the refinement near contact added (it comes after the
    /// base points): a lookup with one among its corners landed in a refined cell.
    pub fn is_refinement_point(&self, p: u32) -> bool {
        p as usize >= self.base_point_count()
    }

    fn rings(&self) -> Rings<'_> {
        Rings {
            radii: &self.radii,
            sectors: self.params.sectors,
            centre: self.centre,
        }
    }

    /// The sampling parameters.
    pub fn params(&self) -> &GroundFieldParams {
        &self.params
    }

    /// The object's bounding radius r.
    pub fn radius(&self) -> f32 {
        self.radius
    }

    /// Height of the plane (object frame).
    pub fn height(&self) -> f32 {
        self.centre.y
    }

    /// Radii of the rings.
    pub fn radii(&self) -> &[f32] {
        &self.radii
    }

    /// Radius of the outermost ring: the field's range on the plane.
    pub fn range(&self) -> f32 {
        *self.radii.last().unwrap()
    }

    /// Number of sample points: the base points, then the refinement's.
    pub fn point_count(&self) -> usize {
        self.params.point_count() + self.refinement.point_count()
    }

    /// Whether a point at height `y` (object frame) lies on the field's plane.
    pub fn covers_height(&self, y: f32) -> bool {
        (y - self.centre.y).abs() <= 1e-3 * self.radius
    }

    /// Position (object frame) of sample point `index`.
    pub fn point(&self, index: usize) -> Vec3 {
        if let Some(i) = index.checked_sub(self.base_point_count()) {
            return self.rings().position(self.refinement.lattice(i));
        }
        let m = self.params.sectors as usize;
        let (k, s) = (index / m, index % m);
        let phi = std::f32::consts::TAU * s as f32 / m as f32;
        let r = self.radii[k];
        self.centre + Vec3::new(r * phi.cos(), 0.0, r * phi.sin())
    }

    /// The 4 points around `x` (object frame, on the plane: see
    /// [`GroundField::covers_height`]) with bilinear weights; `None` beyond the range.
    pub fn lookup(&self, x: Vec3) -> Option<GroundLookup> {
        let (dx, dz) = (x.x - self.centre.x, x.z - self.centre.z);
        let rho = (dx * dx + dz * dz).sqrt();
        if !(rho <= self.range()) {
            return None;
        }
        let (k0, t) = if rho <= self.radii[0] {
            (0, 0.0)
        } else {
            let k = self
                .radii
                .partition_point(|&r| r <= rho)
                .clamp(1, self.radii.len() - 1)
                - 1;
            let (ra, rb) = (self.radii[k], self.radii[k + 1]);
            (k, ((rho - ra) / (rb - ra)).clamp(0.0, 1.0))
        };
        let k1 = (k0 + 1).min(self.radii.len() - 1);
        let m = self.params.sectors as usize;
        let s = (dz.atan2(dx) / std::f32::consts::TAU).rem_euclid(1.0) * m as f32;
        let s0f = s.floor();
        let u = s - s0f;
        let s0 = (s0f as usize) % m;
        let s1 = (s0 + 1) % m;
        if k1 > k0 {
            let cell = (k0 * m + s0) as u32;
            if let Some((points, t, u)) = self.refinement.descend(cell, t, u) {
                let l = GroundLookup {
                    points,
                    weights: [(1.0 - t) * (1.0 - u), (1.0 - t) * u, t * (1.0 - u), t * u],
                };
                return Some(self.separated(x, l));
            }
        }
        let idx = |k: usize, s: usize| (k * m + s) as u32;
        let l = GroundLookup {
            points: [idx(k0, s0), idx(k0, s1), idx(k1, s0), idx(k1, s1)],
            weights: [(1.0 - t) * (1.0 - u), (1.0 - t) * u, t * (1.0 - u), t * u],
        };
        Some(self.separated(x, l))
    }
}
