//! Environment lighting: equirectangular maps, their projection onto the N sample
//! directions, and the light tree (METHOD.md, "Rendering", step 1).
//!
//! # Orientation
//!
//! As Mitsuba 3 reads such a map (Y up, `../shared/data/README.md`): texel (row r,
//! column c) of a W × H map is the direction with φ = 2π(c + ½)/W, θ = π(r + ½)/H,
//! d = (sin φ sin θ, cos θ, −cos φ sin θ). Row 0 is straight up; the image centre looks
//! along +Z. Rotating the environment by ψ about the vertical axis moves the map's
//! content at azimuth φ to the world azimuth φ + ψ.
//!
//! # Projection (energy-preserving)
//!
//! Leaf k of the direction tree holds the lighting integrated over its direction's
//! region, l_k = ∫_{cell_k} L(ω) dω, where cell_k is the direction's spherical Voronoi
//! cell (the directions nearest to it). Each texel is split into s × s sub-texels
//! (default s = 4); each sub-texel goes, whole, to the leaf nearest its centre, weighted
//! by its exact solid angle (2π/(W s)) · (cos θ_top − cos θ_bottom). Since sub-texel
//! areas sum exactly to the sphere's, Σ_k l_k equals the map's integral up to float
//! rounding (sums are kept in f64), and a sun a few texels wide lands, unblurred, in the
//! few leaves whose cells it covers.
//!
//! The assignment of sub-texels to leaves is computed once ([`EnvProjector`]), as runs
//! along each sub-row. A rotation by a whole number of sub-columns (2π/(W s): 0.088° for
//! W = 1024, s = 4) is then a cyclic shift of the map along the rows, and the projection
//! is a sum over runs of per-row prefix sums: milliseconds, not a new nearest-direction
//! search. Rotations are rounded to that step (choice), which keeps energy exact for
//! every angle.
//!
//! # The light tree
//!
//! The leaves hold l_k; every inner node the sum of its two children, so a node's value
//! is the lighting integrated over its solid angle Ω_k, as equation (3) wants. Nodes are
//! stored by level-order index.

use glam::Vec3;
use rayon::prelude::*;

use crate::error::CoreError;
use crate::sphere::NearestDirection;
use crate::tree::DirectionTree;

/// Linear RGB.
pub type Rgb = [f32; 3];

/// An equirectangular environment map (linear RGB, row 0 up).
#[derive(Clone, Debug, PartialEq)]
pub struct EnvMap {
    width: usize,
    height: usize,
    texels: Vec<Rgb>,
}

impl EnvMap {
    /// A map from row-major texels. Non-finite texels are refused; negative ones (lossy
    /// compression ringing) are clamped to 0 and counted in the returned number.
    pub fn new(
        width: usize,
        height: usize,
        mut texels: Vec<Rgb>,
    ) -> Result<(Self, usize), CoreError> {
        if width < 2 || height < 1 || texels.len() != width * height {
            return Err(CoreError::InvalidEnvironment(format!(
                "{width} × {height} map with {} texels",
                texels.len()
            )));
        }
        let mut clamped = 0;
        for (i, t) in texels.iter_mut().enumerate() {
            for c in t.iter_mut() {
                if !c.is_finite() {
                    return Err(CoreError::InvalidEnvironment(format!(
                        "texel (row {}, column {}) is not finite",
                        i / width,
                        i % width
                    )));
                }
                if *c < 0.0 {
                    *c = 0.0;
                    clamped += 1;
                }
            }
        }
        Ok((
            Self {
                width,
                height,
                texels,
            },
            clamped,
        ))
    }

    /// Width in texels.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in texels.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Row-major texels.
    pub fn texels(&self) -> &[Rgb] {
        &self.texels
    }

    /// Texel at (row, column).
    pub fn texel(&self, row: usize, col: usize) -> Rgb {
        self.texels[row * self.width + col]
    }

    /// Direction of texel centre (row, column).
    pub fn texel_direction(&self, row: usize, col: usize) -> Vec3 {
        let phi = std::f32::consts::TAU * (col as f32 + 0.5) / self.width as f32;
        let theta = std::f32::consts::PI * (row as f32 + 0.5) / self.height as f32;
        spherical_direction(theta, phi)
    }

    /// Exact solid angle of a texel of `row`.
    pub fn texel_solid_angle(&self, row: usize) -> f64 {
        let h = self.height as f64;
        let (t0, t1) = (
            std::f64::consts::PI * row as f64 / h,
            std::f64::consts::PI * (row + 1) as f64 / h,
        );
        std::f64::consts::TAU / self.width as f64 * (t0.cos() - t1.cos())
    }

    /// ∫ L dω over the sphere, per channel.
    pub fn integral(&self) -> [f64; 3] {
        let mut s = [0.0f64; 3];
        for r in 0..self.height {
            let w = self.texel_solid_angle(r);
            for c in 0..self.width {
                let t = self.texel(r, c);
                for k in 0..3 {
                    s[k] += t[k] as f64 * w;
                }
            }
        }
        s
    }

    /// Radiance arriving from world direction `d` with the environment rotated by
    /// `rotation` radians about the vertical axis (bilinear, for backgrounds).
    pub fn radiance(&self, d: Vec3, rotation: f32) -> Rgb {
        let d = d.normalize_or(Vec3::Y);
        let theta = d.y.clamp(-1.0, 1.0).acos();
        let phi = d.x.atan2(-d.z) - rotation;
        let u = (phi / std::f32::consts::TAU).rem_euclid(1.0) * self.width as f32 - 0.5;
        let v = (theta / std::f32::consts::PI) * self.height as f32 - 0.5;
        let (c0, tu) = (u.floor(), u - u.floor());
        let (r0, tv) = (v.floor(), v - v.floor());
        let col = |c: f32| (c as i64).rem_euclid(self.width as i64) as usize;
        let row = |r: f32| (r as i64).clamp(0, self.height as i64 - 1) as usize;
        let (ca, cb, ra, rb) = (col(c0), col(c0 + 1.0), row(r0), row(r0 + 1.0));
        let mut out = [0.0; 3];
        for (k, o) in out.iter_mut().enumerate() {
            let top = self.texel(ra, ca)[k] * (1.0 - tu) + self.texel(ra, cb)[k] * tu;
            let bot = self.texel(rb, ca)[k] * (1.0 - tu) + self.texel(rb, cb)[k] * tu;
            *o = top * (1.0 - tv) + bot * tv;
        }
        out
    }

    /// Multiplies every texel by `s`.
    pub fn scale(&mut self, s: f32) {
        for t in &mut self.texels {
            for c in t.iter_mut() {
                *c *= s;
            }
        }
    }
}

/// The direction with polar angle θ (from +Y) and azimuth φ, in the map's convention.
pub fn spherical_direction(theta: f32, phi: f32) -> Vec3 {
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = phi.sin_cos();
    Vec3::new(sp * st, ct, -cp * st)
}

/// Parameters of the built-in procedural sky: a sharp sun over a sky gradient and a
/// dark ground.
///
/// | name | default | meaning |
/// |---|---|---|
/// | `sun_elevation` | 35° | sun height above the horizon, degrees |
/// | `sun_azimuth` | 60° | sun azimuth φ, degrees (map convention) |
/// | `sun_radius` | 1.5° | sun angular radius, degrees (≈ 8 texels across at 1024 × 512) |
/// | `sun_radiance` | 2,000 | sun radiance (per channel, times `sun_color`) |
/// | `sun_color` | (1, 0.95, 0.85) | sun tint |
/// | `zenith` | (0.25, 0.45, 0.95) | sky radiance straight up |
/// | `horizon` | (0.85, 0.9, 1.0) | sky radiance at the horizon |
/// | `ground` | (0.12, 0.12, 0.12) | radiance from below the horizon |
/// | `width` | 1024 | map width (height is half) |
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SkyParams {
    /// Sun elevation, degrees.
    pub sun_elevation: f32,
    /// Sun azimuth, degrees.
    pub sun_azimuth: f32,
    /// Sun angular radius, degrees.
    pub sun_radius: f32,
    /// Sun radiance.
    pub sun_radiance: f32,
    /// Sun tint.
    pub sun_color: Rgb,
    /// Sky radiance at the zenith.
    pub zenith: Rgb,
    /// Sky radiance at the horizon.
    pub horizon: Rgb,
    /// Radiance from below the horizon.
    pub ground: Rgb,
    /// Map width in texels.
    pub width: usize,
}

impl Default for SkyParams {
    fn default() -> Self {
        Self {
            sun_elevation: 35.0,
            sun_azimuth: 60.0,
            sun_radius: 1.5,
            sun_radiance: 2000.0,
            sun_color: [1.0, 0.95, 0.85],
            zenith: [0.25, 0.45, 0.95],
            horizon: [0.85, 0.9, 1.0],
            ground: [0.12, 0.12, 0.12],
            width: 1024,
        }
    }
}

impl SkyParams {
    /// A sky with only the sun (everything else black), for analytic tests.
    pub fn sun_only(elevation: f32, azimuth: f32, radius: f32, radiance: f32) -> Self {
        Self {
            sun_elevation: elevation,
            sun_azimuth: azimuth,
            sun_radius: radius,
            sun_radiance: radiance,
            sun_color: [1.0; 3],
            zenith: [0.0; 3],
            horizon: [0.0; 3],
            ground: [0.0; 3],
            ..Self::default()
        }
    }

    /// Unit direction towards the sun's centre.
    pub fn sun_direction(&self) -> Vec3 {
        let theta = (90.0 - self.sun_elevation).to_radians();
        spherical_direction(theta, self.sun_azimuth.to_radians())
    }

    /// Renders the sky into a map. Texels on the sun's rim are supersampled 8 × 8, so
    /// the disc's energy is right to a fraction of a percent.
    pub fn render(&self) -> Result<EnvMap, CoreError> {
        if !(self.width >= 8 && self.width <= 16384 && self.width.is_multiple_of(2)) {
            return Err(CoreError::InvalidEnvironment(format!(
                "sky width must be even and within 8..=16384, got {}",
                self.width
            )));
        }
        if !(self.sun_radius > 0.0 && self.sun_radius < 45.0 && self.sun_radiance.is_finite()) {
            return Err(CoreError::InvalidEnvironment(
                "sun radius must be within (0°, 45°) and its radiance finite".into(),
            ));
        }
        let (w, h) = (self.width, self.width / 2);
        let sun = self.sun_direction();
        let cos_r = self.sun_radius.to_radians().cos();
        let texel_r = std::f32::consts::PI / h as f32;
        let texels: Vec<Rgb> = (0..h * w)
            .into_par_iter()
            .map(|i| {
                let (r, c) = (i / w, i % w);
                let phi = std::f32::consts::TAU * (c as f32 + 0.5) / w as f32;
                let theta = std::f32::consts::PI * (r as f32 + 0.5) / h as f32;
                let d = spherical_direction(theta, phi);
                let mut out = self.sky(d);
                // Sun coverage of this texel.
                let ang = d.dot(sun).clamp(-1.0, 1.0).acos();
                let rim = self.sun_radius.to_radians() + 1.5 * texel_r;
                if ang < rim {
                    let mut inside = 0;
                    let ss = 8;
                    for a in 0..ss {
                        for b in 0..ss {
                            let ph = std::f32::consts::TAU
                                * (c as f32 + (b as f32 + 0.5) / ss as f32)
                                / w as f32;
                            let th = std::f32::consts::PI
                                * (r as f32 + (a as f32 + 0.5) / ss as f32)
                                / h as f32;
                            if spherical_direction(th, ph).dot(sun) >= cos_r {
                                inside += 1;
                            }
                        }
                    }
                    let f = inside as f32 / (ss * ss) as f32;
                    for k in 0..3 {
                        out[k] = out[k] * (1.0 - f) + f * self.sun_radiance * self.sun_color[k];
                    }
                }
                out
            })
            .collect();
        Ok(EnvMap::new(w, h, texels)?.0)
    }

    fn sky(&self, d: Vec3) -> Rgb {
        if d.y < 0.0 {
            return self.ground;
        }
        // Horizon to zenith by the elevation's sine, with a soft horizon band.
        let t = d.y.clamp(0.0, 1.0).powf(0.6);
        let mut o = [0.0; 3];
        for k in 0..3 {
            o[k] = self.horizon[k] * (1.0 - t) + self.zenith[k] * t;
        }
        o
    }

    /// Analytic irradiance of the sun disc on a plane facing `normal` (unoccluded, disc
    /// wholly above the plane's horizon): π L sin²(δ) cos θ.
    pub fn sun_irradiance(&self, normal: Vec3) -> f32 {
        let s = self.sun_radius.to_radians().sin();
        std::f32::consts::PI * self.sun_radiance * s * s * normal.dot(self.sun_direction()).max(0.0)
    }
}

/// One run of sub-texels assigned to a leaf: sub-columns [start, next run's start).
#[derive(Clone, Copy, Debug)]
struct Run {
    start: u32,
    leaf: u32,
}

/// The precomputed assignment of a W × H map's sub-texels to the leaves of a direction
/// tree (see the module docs).
#[derive(Clone, Debug)]
pub struct EnvProjector {
    width: usize,
    height: usize,
    sub: usize,
    big_h: u32,
    runs: Vec<Run>,
    row_start: Vec<u32>,
    band: Vec<f64>,
    leaf_dirs: Vec<Vec3>,
}

impl EnvProjector {
    /// Default sub-texels per texel edge.
    pub const DEFAULT_SUBSAMPLES: usize = 4;

    /// The assignment for maps of `width` × `height` with `sub` × `sub` sub-texels.
    pub fn new(
        tree: &DirectionTree,
        width: usize,
        height: usize,
        sub: usize,
    ) -> Result<Self, CoreError> {
        if width < 2 || height < 1 || !(1..=16).contains(&sub) {
            return Err(CoreError::InvalidEnvironment(format!(
                "cannot project a {width} × {height} map with {sub} subsamples"
            )));
        }
        let nearest = NearestDirection::new(tree.leaf_dirs());
        let (sw, sh) = (width * sub, height * sub);
        let rows: Vec<Vec<Run>> = (0..sh)
            .into_par_iter()
            .map(|r| {
                let theta = std::f32::consts::PI * (r as f32 + 0.5) / sh as f32;
                let mut runs: Vec<Run> = Vec::new();
                for c in 0..sw {
                    let phi = std::f32::consts::TAU * (c as f32 + 0.5) / sw as f32;
                    let leaf = nearest.nearest(spherical_direction(theta, phi));
                    if runs.last().is_none_or(|l| l.leaf != leaf) {
                        runs.push(Run {
                            start: c as u32,
                            leaf,
                        });
                    }
                }
                runs
            })
            .collect();
        let mut row_start = Vec::with_capacity(sh + 1);
        let mut all = Vec::new();
        for r in rows {
            row_start.push(all.len() as u32);
            all.extend(r);
        }
        row_start.push(all.len() as u32);
        let band = (0..sh)
            .map(|r| {
                let (t0, t1) = (
                    std::f64::consts::PI * r as f64 / sh as f64,
                    std::f64::consts::PI * (r + 1) as f64 / sh as f64,
                );
                std::f64::consts::TAU / sw as f64 * (t0.cos() - t1.cos())
            })
            .collect();
        Ok(Self {
            width,
            height,
            sub,
            big_h: tree.height(),
            runs: all,
            row_start,
            band,
            leaf_dirs: tree.leaf_dirs().to_vec(),
        })
    }

    /// The rotation step: rotations are rounded to whole multiples of it (radians).
    pub fn rotation_step(&self) -> f32 {
        std::f32::consts::TAU / (self.width * self.sub) as f32
    }

    /// Projects `map` (of this projector's size) rotated by `rotation` radians: the
    /// light tree.
    pub fn project(&self, map: &EnvMap, rotation: f32) -> Result<LightTree, CoreError> {
        if map.width != self.width || map.height != self.height {
            return Err(CoreError::InvalidEnvironment(format!(
                "projector is for {} × {} maps, map is {} × {}",
                self.width, self.height, map.width, map.height
            )));
        }
        let n = 1usize << self.big_h;
        let sw = (self.width * self.sub) as i64;
        let shift = ((rotation / self.rotation_step()).round() as i64).rem_euclid(sw);
        let (w, sub) = (self.width, self.sub);
        // Per texel row, the prefix sums over one full turn of sub-columns and a half
        // more, so that any shifted run is one difference.
        let leaves = (0..self.height)
            .into_par_iter()
            .fold(
                || vec![[0.0f64; 3]; n],
                |mut acc, tr| {
                    let mut prefix = vec![[0.0f64; 3]; 2 * w * sub + 1];
                    for j in 0..2 * w * sub {
                        let t = map.texel(tr, (j / sub) % w);
                        for k in 0..3 {
                            prefix[j + 1][k] = prefix[j][k] + t[k] as f64;
                        }
                    }
                    for sr in tr * sub..(tr + 1) * sub {
                        let (a, b) = (self.row_start[sr] as usize, self.row_start[sr + 1] as usize);
                        let band = self.band[sr];
                        for ri in a..b {
                            let run = self.runs[ri];
                            let end = if ri + 1 < b {
                                self.runs[ri + 1].start as i64
                            } else {
                                sw
                            };
                            // World sub-column j shows map sub-column j − shift.
                            let s0 = (run.start as i64 - shift).rem_euclid(sw) as usize;
                            let len = (end - run.start as i64) as usize;
                            let acc_leaf = &mut acc[run.leaf as usize];
                            for k in 0..3 {
                                acc_leaf[k] += (prefix[s0 + len][k] - prefix[s0][k]) * band;
                            }
                        }
                    }
                    acc
                },
            )
            .reduce(
                || vec![[0.0f64; 3]; n],
                |mut a, b| {
                    for (x, y) in a.iter_mut().zip(&b) {
                        for k in 0..3 {
                            x[k] += y[k];
                        }
                    }
                    a
                },
            );
        Ok(LightTree::from_leaves(self.big_h, &leaves, &self.leaf_dirs))
    }
}

/// Lighting integrated over every node's solid angle, by level-order index, with each
/// node's light-weighted mean direction.
///
/// # Node directions (choice)
///
/// Equation (3) evaluates f_r (and, for visibility-only SVCs, the cosine) at one
/// direction ω_k per node. METHOD.md's ω_k is the node's mean direction. The light tree
/// also keeps ω̂_k = normalise(Σ_leaves Y(l_leaf) ω_leaf), Y the luminance: the centroid of
/// the node's light. For a node whose light comes from one bright spot (a sun) ω̂_k is
/// that spot, so the sun is shaded where it is; in general the first-order error of a
/// one-point rule vanishes at the centroid. A leaf's ω̂ is its own direction, so a cut of
/// leaves still shades exactly like the reference. Nodes without light fall back to
/// their mean direction.
#[derive(Clone, Debug, PartialEq)]
pub struct LightTree {
    big_h: u32,
    nodes: Vec<Rgb>,
    dirs: Vec<Vec3>,
}

impl LightTree {
    /// Builds the tree from leaf values (leaf order) and leaf directions, summing
    /// bottom-up in f64.
    pub fn from_leaves(big_h: u32, leaves: &[[f64; 3]], leaf_dirs: &[Vec3]) -> Self {
        let n = 1usize << big_h;
        assert_eq!(leaves.len(), n);
        assert_eq!(leaf_dirs.len(), n);
        let mut sums = vec![[0.0f64; 3]; 2 * n - 1];
        let mut lit = vec![glam::DVec3::ZERO; 2 * n - 1];
        let mut mean = vec![glam::DVec3::ZERO; 2 * n - 1];
        let mut weight = vec![0.0f64; 2 * n - 1];
        for s in 0..n {
            let l = leaves[s];
            let y = (0.2126 * l[0] + 0.7152 * l[1] + 0.0722 * l[2]).max(0.0);
            let d = leaf_dirs[s].as_dvec3();
            sums[n - 1 + s] = l;
            lit[n - 1 + s] = d * y;
            mean[n - 1 + s] = d;
            weight[n - 1 + s] = y;
        }
        for i in (0..n - 1).rev() {
            let (a, b) = (2 * i + 1, 2 * i + 2);
            for k in 0..3 {
                sums[i][k] = sums[a][k] + sums[b][k];
            }
            lit[i] = lit[a] + lit[b];
            mean[i] = mean[a] + mean[b];
            weight[i] = weight[a] + weight[b];
        }
        let dirs = (0..2 * n - 1)
            .map(|i| {
                if i >= n - 1 {
                    return leaf_dirs[i - (n - 1)];
                }
                let l = lit[i].length();
                if weight[i] > 0.0 && l > 1e-6 * weight[i] {
                    (lit[i] / l).as_vec3()
                } else {
                    mean[i].normalize_or(glam::DVec3::Y).as_vec3()
                }
            })
            .collect();
        Self {
            big_h,
            nodes: sums
                .iter()
                .map(|s| [s[0] as f32, s[1] as f32, s[2] as f32])
                .collect(),
            dirs,
        }
    }

    /// Light-weighted mean direction of every node, by level-order index.
    pub fn dirs(&self) -> &[Vec3] {
        &self.dirs
    }

    /// Height of the tree.
    pub fn height(&self) -> u32 {
        self.big_h
    }

    /// All nodes by level-order index.
    pub fn nodes(&self) -> &[Rgb] {
        &self.nodes
    }

    /// The node with level-order index `i`.
    #[inline(always)]
    pub fn get(&self, i: u32) -> Rgb {
        self.nodes[i as usize]
    }

    /// The leaves, in leaf order.
    pub fn leaves(&self) -> &[Rgb] {
        let n = 1usize << self.big_h;
        &self.nodes[n - 1..]
    }

    /// The total: the root.
    pub fn total(&self) -> Rgb {
        self.nodes[0]
    }

    /// Multiplies every node by `s` (the environment's intensity).
    pub fn scale(&mut self, s: f32) {
        for n in &mut self.nodes {
            for c in n.iter_mut() {
                *c *= s;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sphere::{RepulsionParams, generate_directions};
    use crate::tree::LeafOrdering;

    fn tree(k: u32) -> DirectionTree {
        let d = generate_directions(&RepulsionParams::with_log2_n(k)).unwrap();
        DirectionTree::build(&d, LeafOrdering::MedianSplit).unwrap()
    }

    #[test]
    fn orientation_matches_the_data_readme() {
        let m = EnvMap::new(4, 2, vec![[0.0; 3]; 8]).unwrap().0;
        // Centre of the image looks along +Z; row 0 is up.
        let centre = spherical_direction(std::f32::consts::FRAC_PI_2, std::f32::consts::PI);
        assert!((centre - Vec3::Z).length() < 1e-6);
        assert!(m.texel_direction(0, 0).y > 0.0);
    }

    #[test]
    fn projection_keeps_energy_and_rotation_too() {
        let t = tree(10);
        let sky = SkyParams {
            width: 256,
            ..SkyParams::default()
        };
        let map = sky.render().unwrap();
        let p = EnvProjector::new(&t, map.width(), map.height(), 4).unwrap();
        let want = map.integral();
        for rot in [0.0f32, 0.3, -2.0, 7.0] {
            let lt = p.project(&map, rot).unwrap();
            let total = lt.total();
            for k in 0..3 {
                let rel = (total[k] as f64 - want[k]).abs() / want[k];
                assert!(rel < 1e-5, "rotation {rot}: {} vs {}", total[k], want[k]);
            }
        }
    }

    #[test]
    fn sun_energy_matches_its_disc() {
        let sky = SkyParams::sun_only(40.0, 10.0, 1.5, 1000.0);
        let map = sky.render().unwrap();
        let e = map.integral()[0];
        let r = 1.5f64.to_radians();
        let disc = std::f64::consts::TAU * (1.0 - r.cos()) * 1000.0;
        assert!((e - disc).abs() / disc < 0.01, "{e} vs {disc}");
    }

    #[test]
    fn rotation_moves_the_sun() {
        let t = tree(10);
        let sky = SkyParams {
            width: 256,
            ..SkyParams::sun_only(30.0, 0.0, 3.0, 100.0)
        };
        let map = sky.render().unwrap();
        let p = EnvProjector::new(&t, 256, 128, 2).unwrap();
        let brightest = |rot: f32| {
            let lt = p.project(&map, rot).unwrap();
            let (i, _) = lt
                .leaves()
                .iter()
                .enumerate()
                .max_by(|a, b| a.1[0].total_cmp(&b.1[0]))
                .unwrap();
            t.leaf_dirs()[i]
        };
        let psi = 1.0f32;
        let moved = brightest(psi);
        let want = spherical_direction(60f32.to_radians(), psi);
        assert!(moved.dot(want) > 0.99, "{moved} vs {want}");
        // The background agrees: the sun is seen where the projection puts it.
        assert!(map.radiance(want, psi)[0] > 50.0);
    }
}
