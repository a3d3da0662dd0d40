//! glTF 2.0's metallic-roughness material (the specification's appendix B, "BRDF
//! Implementation"): a GGX specular lobe with Schlick Fresnel over a Lambertian base,
//! mixed between a dielectric and a metal by `metallic`:
//!
//! ```text
//!     s        = D(h) · Vis(ω_i, ω_o)          (GGX, α = roughness²)
//!     Vis      = 1 / ((cos θ_i + √(α² + (1 − α²) cos²θ_i)) (cos θ_o + √(α² + (1 − α²) cos²θ_o)))
//!     q        = (1 − ω_o·h)⁵
//!     dielectric = mix(c/π, s, 0.04 + 0.96 q)  (fresnel_mix with ior 1.5)
//!     metal      = s · (c + (1 − c) q)         (conductor_fresnel, f0 = c)
//!     f_r      = mix(dielectric, metal, metallic)
//! ```
//!
//! with c the base colour. D is that of [`super::Ggx`]; Vis is the appendix's separable
//! Smith form (the Khronos sample viewer uses the height-correlated form of
//! [`super::Ggx`] instead, at most a few per cent apart). What the appendix
//! approximates is approximated here too: single scattering, no energy compensation,
//! and a dielectric whose diffuse part is weighted by 1 − F(ω_o·h) of the half vector
//! of each light direction, so that a white dielectric seen at grazing angles reflects
//! more than it receives (1.2 at 80° for roughness 0.3); a white metal never does.
//! f_r is affine in c, which is what lets a per-vertex albedo multiply the base colour
//! exactly ([`super::Brdf::with_base`]).
//!
//! | name | type | default | meaning |
//! |---|---|---|---|
//! | `base_color` | colour | (0.8, 0.8, 0.8) | `baseColorFactor` (times the texture, per vertex) |
//! | `metallic` | 0..=1 | 0 | `metallicFactor` |
//! | `roughness` | 0.02..=1 | 0.5 | `roughnessFactor` (0 is raised to 0.02: α = 0 has no lobe) |

use glam::Vec3;

use super::ggx::lobe_terms;
use super::{BrdfModel, MIN_COS, ParamVisitor, PreparedBrdf, ScalarParam};
use crate::lanes::{LANES, Lanes};

/// The smallest roughness the model takes (α = 4·10⁻⁴).
pub const MIN_ROUGHNESS: f32 = 0.02;

/// glTF's metallic-roughness BRDF.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MetallicRoughness {
    /// Base colour c (linear).
    pub base_color: [f32; 3],
    /// Metalness: 0 a dielectric, 1 a metal.
    pub metallic: f32,
    /// Perceptual roughness (α = roughness²).
    pub roughness: f32,
}

impl Default for MetallicRoughness {
    fn default() -> Self {
        Self {
            base_color: [0.8; 3],
            metallic: 0.0,
            roughness: 0.5,
        }
    }
}

/// The metallic-roughness BRDF at one vertex.
#[derive(Clone, Copy, Debug)]
pub struct PreparedMetallicRoughness {
    base: Vec3,
    metallic: f32,
    a2: f32,
    n: Vec3,
    wo: Vec3,
    /// cos θ_o + √(α² + (1 − α²) cos²θ_o).
    lambda_o: f32,
}

impl PreparedMetallicRoughness {
    /// f_r = c · a + b for one direction, as the pair (a, b).
    #[inline(always)]
    fn terms(&self, x: f32, y: f32, z: f32) -> (f32, f32) {
        let a2 = self.a2;
        let (cos_i, d, q) = lobe_terms(self.n, self.wo, a2, (x, y, z));
        let lit = cos_i > 0.0;
        let c = if lit { cos_i } else { 1.0 };
        let vis = 1.0 / ((c + (c * c * (1.0 - a2) + a2).sqrt()) * self.lambda_o);
        let s = if lit { d * vis } else { 0.0 };
        let fd = 0.04 + 0.96 * q;
        let m = self.metallic;
        let a = (1.0 - m) * (1.0 - fd) * std::f32::consts::FRAC_1_PI + m * s * (1.0 - q);
        let b = s * ((1.0 - m) * fd + m * q);
        (a, b)
    }
}

impl PreparedBrdf for PreparedMetallicRoughness {
    #[inline(always)]
    fn eval(&self, wi: Vec3) -> Vec3 {
        let (a, b) = self.terms(wi.x, wi.y, wi.z);
        self.base * a + Vec3::splat(b)
    }

    #[inline(always)]
    fn eval_lanes(&self, w: &[Lanes; 3], f: &mut [Lanes; 3]) {
        let mut a = [0.0; LANES];
        let mut b = [0.0; LANES];
        for j in 0..LANES {
            (a[j], b[j]) = self.terms(w[0][j], w[1][j], w[2][j]);
        }
        for (c, fc) in f.iter_mut().enumerate() {
            let base = self.base[c];
            for j in 0..LANES {
                fc[j] = base * a[j] + b[j];
            }
        }
    }
}

impl BrdfModel for MetallicRoughness {
    type Prepared = PreparedMetallicRoughness;

    fn prepare(&self, n: Vec3, wo: Vec3) -> PreparedMetallicRoughness {
        let alpha = self.roughness * self.roughness;
        let a2 = alpha * alpha;
        let cos_o = n.dot(wo).max(MIN_COS);
        PreparedMetallicRoughness {
            base: Vec3::from(self.base_color),
            metallic: self.metallic,
            a2,
            n,
            wo,
            lambda_o: cos_o + (cos_o * cos_o * (1.0 - a2) + a2).sqrt(),
        }
    }

    fn visit(&mut self, v: &mut dyn ParamVisitor) {
        v.color("base_color", &mut self.base_color);
        v.scalar(ScalarParam {
            name: "metallic",
            value: &mut self.metallic,
            min: 0.0,
            max: 1.0,
            logarithmic: false,
        });
        v.scalar(ScalarParam {
            name: "roughness",
            value: &mut self.roughness,
            min: MIN_ROUGHNESS,
            max: 1.0,
            logarithmic: false,
        });
    }
}
