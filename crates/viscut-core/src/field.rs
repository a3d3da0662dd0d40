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
//!
//! # Ground fields
//!
//! A receiver on the ground plane under an object sits where the spheres are coarsest
//! for what it needs: right beside the object's base, where its shadow changes fastest
//! (METHOD.md, "Rendering": the ground is an object too). Since objects move along the
//! ground, such receivers always lie on one plane y = h of the object's frame, so the
//! object also keeps a 2-D field there: a [`GroundField`]. Its points lie on rings
//! around the axis through the centre c: `near_rings` rings evenly spaced,
//! ρ_k = (k + 1) Δ with Δ = ρ_near / `near_rings`, out to ρ_near = min(`near` · r,
//! ρ_max / 2), then `far_rings` rings geometrically spaced out to ρ_max =
//! sqrt(r_out² − (h − c_y)²), where the plane leaves the outermost sphere (so both fields
//! end at the same place). Each ring holds `sectors` points at φ_m = 2π m / M. The
//! index of point (ring k, sector m) is k · M + m.
//!
//! Lookup of a point x on the plane (|x_y − h| ≤ 10⁻³ r): ρ and φ of x about the axis;
//! ρ > ρ_max: no occlusion; ρ < ρ_0: clamped to the first ring (choice: that disc is
//! Δ wide and lies under the object); otherwise the two enclosing rings and the two
//! enclosing sectors (wrapping at 2π) with bilinear weights, which sum to 1. Off the
//! plane the spheres are used.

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

/// Sampling parameters of a [`GroundField`].
///
/// | name | default | meaning |
/// |---|---|---|
/// | `enabled` | true | whether objects over a ground keep a ground field |
/// | `near_rings` | 96 | rings evenly spaced out to ρ_near |
/// | `far_rings` | 32 | rings geometrically spaced from ρ_near to the field's range |
/// | `sectors` | 256 | points per ring |
/// | `near` | 2 | ρ_near / r |
///
/// The defaults put rings 0.021 r apart and points 0.025 r apart along the ring at
/// ρ = r, where an object's base meets the ground, against 0.32 r between the spheres
/// (linear) there: 32,768 points, a sixth of the spheres' 196,608.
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
}

impl Default for GroundFieldParams {
    fn default() -> Self {
        Self {
            enabled: true,
            near_rings: 96,
            far_rings: 32,
            sectors: 256,
            near: 2.0,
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
        Ok(())
    }

    /// Points in all.
    pub fn point_count(&self) -> usize {
        (self.near_rings + self.far_rings) as usize * self.sectors as usize
    }
}

/// A ground field's geometry: points on the plane y = `height` of the object's frame
/// (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct GroundField {
    params: GroundFieldParams,
    centre: Vec3,
    radius: f32,
    radii: Vec<f32>,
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
        })
    }

    /// The sampling parameters.
    pub fn params(&self) -> &GroundFieldParams {
        &self.params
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

    /// Number of sample points.
    pub fn point_count(&self) -> usize {
        self.params.point_count()
    }

    /// Whether a point at height `y` (object frame) lies on the field's plane.
    pub fn covers_height(&self, y: f32) -> bool {
        (y - self.centre.y).abs() <= 1e-3 * self.radius
    }

    /// Position (object frame) of sample point `index`.
    pub fn point(&self, index: usize) -> Vec3 {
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
        let idx = |k: usize, s: usize| (k * m + s) as u32;
        Some(GroundLookup {
            points: [idx(k0, s0), idx(k0, s1), idx(k1, s0), idx(k1, s1)],
            weights: [(1.0 - t) * (1.0 - u), (1.0 - t) * u, t * (1.0 - u), t * u],
        })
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

    fn ground() -> GroundField {
        let f = FieldGeometry::new(FieldParams::default(), Vec3::new(1.0, 0.5, -2.0), 0.5).unwrap();
        GroundField::new(
            GroundFieldParams {
                near_rings: 12,
                far_rings: 6,
                sectors: 16,
                ..Default::default()
            },
            &f,
            0.0,
        )
        .unwrap()
    }

    #[test]
    fn ground_field_rings_reach_the_spheres_range() {
        let g = ground();
        let r = g.radii();
        assert_eq!(r.len(), 18);
        assert!(r.windows(2).all(|w| w[1] > w[0]));
        // Evenly spaced out to 2 r = 1, then geometric to where y = 0 leaves the
        // outermost sphere (radius 5, centre 0.5 above the plane).
        assert!((r[11] - 1.0).abs() < 1e-5 && (r[1] - r[0] - 1.0 / 12.0).abs() < 1e-5);
        assert!((g.range() - (25.0f32 - 0.25).sqrt()).abs() < 1e-4);
        assert_eq!(g.point_count(), 18 * 16);
        assert!(g.covers_height(0.0) && !g.covers_height(0.01));
        let f = FieldGeometry::new(FieldParams::default(), Vec3::ZERO, 0.5).unwrap();
        assert!(GroundField::new(GroundFieldParams::default(), &f, 6.0).is_err());
    }

    #[test]
    fn ground_lookup_returns_sample_points_and_interpolates() {
        let g = ground();
        for idx in [0usize, 5, 15, 16, 100, g.point_count() - 1] {
            let l = g.lookup(g.point(idx)).unwrap();
            let k = (0..4)
                .max_by(|&a, &b| l.weights[a].total_cmp(&l.weights[b]))
                .unwrap();
            assert!(l.weights[k] > 0.999, "point {idx}: {l:?}");
            assert_eq!(l.points[k] as usize, idx);
        }
        let mut rng = 99u64;
        let mut next = || {
            rng = rng
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (rng >> 40) as f32 / (1u64 << 24) as f32
        };
        let c = Vec3::new(1.0, 0.0, -2.0);
        for _ in 0..5000 {
            let phi = next() * std::f32::consts::TAU;
            let rho = g.radii()[0] + next() * (g.range() - g.radii()[0]) * 0.999;
            let x = c + Vec3::new(rho * phi.cos(), 0.0, rho * phi.sin());
            let l = g.lookup(x).unwrap();
            assert!((l.weights.iter().sum::<f32>() - 1.0).abs() < 1e-5);
            // Interpolating the points' positions lands near x (exact in ρ, close in φ).
            let p: Vec3 = (0..4)
                .map(|k| g.point(l.points[k] as usize) * l.weights[k])
                .sum();
            let (rx, rp) = ((x - c).length(), (p - c).length());
            assert!((rx - rp).abs() < 0.03 * rx + 1e-4, "{x} vs {p}");
            assert!((x - c).normalize().dot((p - c).normalize()) > 0.99);
        }
        assert!(g.lookup(c + Vec3::X * (g.range() * 1.001)).is_none());
        // Across φ = 0 (sector M − 1 to sector 0) the lookup is continuous.
        let f = |x: Vec3| -> f32 {
            let l = g.lookup(x).unwrap();
            (0..4)
                .map(|k| l.weights[k] * g.point(l.points[k] as usize).z)
                .sum()
        };
        let a = f(c + Vec3::new(2.0, 0.0, 1e-4));
        let b = f(c + Vec3::new(2.0, 0.0, -1e-4));
        assert!((a - b).abs() < 1e-3, "{a} vs {b}");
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
