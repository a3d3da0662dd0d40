//! Visibility cuts fields: where the sample points are and how a point is looked up
//! (METHOD.md, "Cuts" (VCF sampling) and "Rendering", step 2).
//!
//! Around an object with bounding sphere (centre c, radius r), S concentric spheres
//! (default 32) with radii from r_in = 0.2 r to r_out = 10 r; each holds 6 × G × G points
//! (default G = 32): a G × G grid of cell centres on each face of a cube, projected onto
//! the sphere.
//!
//! # Radii (choice)
//!
//! [`RadiusSpacing::Linear`] (default, the paper's likely reading): r_i = r_in + i (r_out −
//! r_in)/(S − 1). [`RadiusSpacing::Geometric`]: r_i = r_in (r_out/r_in)^(i/(S−1)), denser
//! near the object, where occlusion changes fastest.
//!
//! # Cube faces
//!
//! Face f = 2a + (0 for +, 1 for −) has major axis a; with (b, c) = (a + 1, a + 2) mod 3,
//! its point of grid cell (i, j) is the direction of (p_a, p_b, p_c) = (±1, u_i, v_j),
//! u_i = −1 + (2i + 1)/G. The index of point (sphere s, face f, j, i) is
//! ((s · 6 + f) · G + j) · G + i.
//!
//! # Lookup
//!
//! For a point x relative to c, at distance d = |x|:
//!
//! - d > r_out: outside the field, object j occludes nothing (METHOD.md);
//! - r_i ≤ d ≤ r_{i+1}: the two enclosing spheres, radial weight t = (d − r_i)/(r_{i+1} − r_i);
//! - d < r_in (choice): clamped to the innermost sphere, t = 0 (such points are inside or
//!   right against the object, where its field says "occluded" almost everywhere).
//!
//! On each sphere, x's direction falls on one face at continuous grid coordinates
//! (x_g, y_g) = ((u + 1) G/2 − ½, (v + 1) G/2 − ½); the 4 surrounding cell centres get
//! bilinear weights. Near a face edge some of them lie off the face: such a neighbour is
//! the point (±1, u_i, v_j) on the face's extended plane, which is mapped to the nearest
//! cell centre of the face it projects onto. So the 8 points and trilinear weights are
//! always defined and continuous across face edges, and the weights sum to 1.

use glam::Vec3;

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

impl RadiusSpacing {
    /// Stable numeric code used in data files.
    pub fn code(self) -> u32 {
        match self {
            RadiusSpacing::Linear => 0,
            RadiusSpacing::Geometric => 1,
        }
    }

    /// Inverse of [`RadiusSpacing::code`].
    pub fn from_code(c: u32) -> Option<Self> {
        match c {
            0 => Some(RadiusSpacing::Linear),
            1 => Some(RadiusSpacing::Geometric),
            _ => None,
        }
    }
}

impl std::str::FromStr for RadiusSpacing {
    type Err = CoreError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "linear" => Ok(RadiusSpacing::Linear),
            "geometric" => Ok(RadiusSpacing::Geometric),
            _ => Err(CoreError::InvalidParameter(format!(
                "unknown radius spacing {s:?} (expected linear or geometric)"
            ))),
        }
    }
}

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

/// Unnormalised point (±1, u_i, v_j) of face f's (possibly extended) grid.
fn face_point_raw(f: usize, i: i64, j: i64, g: usize) -> Vec3 {
    let a = f / 2;
    let sign = if f.is_multiple_of(2) { 1.0 } else { -1.0 };
    let u = -1.0 + (2 * i + 1) as f32 / g as f32;
    let v = -1.0 + (2 * j + 1) as f32 / g as f32;
    let mut p = [0.0f32; 3];
    p[a] = sign;
    p[(a + 1) % 3] = u;
    p[(a + 2) % 3] = v;
    Vec3::from(p)
}

fn face_point(f: usize, i: i64, j: i64, g: usize) -> Vec3 {
    face_point_raw(f, i, j, g).normalize()
}

/// Face and continuous (u, v) ∈ [−1, 1]² of a direction.
fn face_uv(d: Vec3) -> (usize, f32, f32) {
    let ad = d.abs();
    let a = if ad.x >= ad.y && ad.x >= ad.z {
        0
    } else if ad.y >= ad.z {
        1
    } else {
        2
    };
    let p = d.to_array();
    let m = p[a];
    let f = 2 * a + usize::from(m < 0.0);
    (f, p[(a + 1) % 3] / m.abs(), p[(a + 2) % 3] / m.abs())
}

/// Cell index within a sphere of the cell centre nearest to direction `d`.
fn nearest_cell(d: Vec3, g: usize) -> u32 {
    let (f, u, v) = face_uv(d);
    let to =
        |t: f32| ((((t + 1.0) * 0.5) * g as f32).floor() as i64).clamp(0, g as i64 - 1) as usize;
    ((f * g + to(v)) * g + to(u)) as u32
}

/// The 4 cell centres around direction `d` and their bilinear weights.
fn bilinear(d: Vec3, g: usize) -> ([u32; 4], [f32; 4]) {
    let (f, u, v) = face_uv(d);
    let xg = (u + 1.0) * 0.5 * g as f32 - 0.5;
    let yg = (v + 1.0) * 0.5 * g as f32 - 0.5;
    let (x0, y0) = (xg.floor(), yg.floor());
    let (tx, ty) = (xg - x0, yg - y0);
    let (x0, y0) = (x0 as i64, y0 as i64);
    let mut cells = [0u32; 4];
    let mut w = [0.0f32; 4];
    for (k, (dx, dy)) in [(0, 0), (1, 0), (0, 1), (1, 1)].into_iter().enumerate() {
        let (i, j) = (x0 + dx, y0 + dy);
        cells[k] = if (0..g as i64).contains(&i) && (0..g as i64).contains(&j) {
            ((f * g + j as usize) * g + i as usize) as u32
        } else {
            nearest_cell(face_point_raw(f, i, j, g).normalize(), g)
        };
        w[k] = (if dx == 1 { tx } else { 1.0 - tx }) * (if dy == 1 { ty } else { 1.0 - ty });
    }
    (cells, w)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geo() -> FieldGeometry {
        FieldGeometry::new(
            FieldParams {
                spheres: 4,
                grid: 8,
                ..Default::default()
            },
            Vec3::new(1.0, 2.0, 3.0),
            0.5,
        )
        .unwrap()
    }

    #[test]
    fn lookup_at_a_sample_point_returns_it() {
        let g = geo();
        for idx in [0usize, 17, 100, 383, 384 + 200, g.point_count() - 1] {
            let p = g.point(idx);
            let l = g.lookup(p).unwrap();
            let (k, w) = l
                .weights
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.total_cmp(b.1))
                .unwrap();
            assert!(*w > 0.999, "point {idx}: {l:?}");
            assert_eq!(l.points[k] as usize, idx);
        }
    }

    #[test]
    fn weights_sum_to_one_and_interpolate_position() {
        let g = geo();
        let mut rng = 12345u64;
        let mut next = || {
            rng = rng
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((rng >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
        };
        for _ in 0..5000 {
            let dir = Vec3::new(next(), next(), next()).normalize();
            let d = 0.1 + 5.0 * (next() + 1.0) / 2.0 * 0.95;
            let x = g.centre() + dir * d;
            let l = g.lookup(x).unwrap();
            let sum: f32 = l.weights.iter().sum();
            assert!((sum - 1.0).abs() < 1e-5);
            // The interpolated direction of the sample points is close to x's direction.
            let mut acc = Vec3::ZERO;
            for k in 0..8 {
                acc += (g.point(l.points[k] as usize) - g.centre()).normalize() * l.weights[k];
            }
            assert!(acc.normalize().dot(dir) > 0.99, "{dir} vs {acc}");
        }
        assert!(g.lookup(g.centre() + Vec3::X * 5.01).is_none());
    }

    #[test]
    fn lookup_is_continuous_across_face_edges() {
        let g = geo();
        // Two points on either side of the +X/+Y edge get nearly the same field value
        // for a smooth function of the sample points.
        let f = |l: &FieldLookup| -> f32 {
            (0..8)
                .map(|k| l.weights[k] * (g.point(l.points[k] as usize) - g.centre()).normalize().z)
                .sum()
        };
        let a = g
            .lookup(g.centre() + Vec3::new(1.0, 0.999, 0.3).normalize() * 2.0)
            .unwrap();
        let b = g
            .lookup(g.centre() + Vec3::new(0.999, 1.0, 0.3).normalize() * 2.0)
            .unwrap();
        assert!((f(&a) - f(&b)).abs() < 0.02, "{} vs {}", f(&a), f(&b));
    }

    #[test]
    fn radii_follow_the_spacing() {
        let g = FieldGeometry::new(FieldParams::default(), Vec3::ZERO, 1.0).unwrap();
        assert!((g.radii()[0] - 0.2).abs() < 1e-6 && (g.range() - 10.0).abs() < 1e-5);
        assert_eq!(g.point_count(), 196_608);
        let geo = FieldGeometry::new(
            FieldParams {
                spacing: RadiusSpacing::Geometric,
                ..Default::default()
            },
            Vec3::ZERO,
            1.0,
        )
        .unwrap();
        assert!((geo.radii()[1] / geo.radii()[0] - geo.radii()[31] / geo.radii()[30]).abs() < 1e-4);
        assert!(
            FieldGeometry::new(
                FieldParams {
                    inner: 2.0,
                    outer: 1.0,
                    ..Default::default()
                },
                Vec3::ZERO,
                1.0
            )
            .is_err()
        );
    }
}
