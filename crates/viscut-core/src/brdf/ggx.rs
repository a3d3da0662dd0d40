//! GGX (Trowbridge-Reitz) microfacet reflection with a Lambertian base:
//!
//! ```text
//!     f_r = ρ_d/π + D(h) · G₂(ω_i, ω_o) · F(ω_i·h) / (4 cos θ_i cos θ_o)
//!     D(h) = α² / (π ((n·h)² (α² − 1) + 1)²)
//!     G₂ = height-correlated Smith masking-shadowing (Heitz 2014):
//!          G₂/(4 cos θ_i cos θ_o) = ½ / (cos θ_o √(cos²θ_i (1 − α²) + α²)
//!                                      + cos θ_i √(cos²θ_o (1 − α²) + α²))
//!     F = F₀ + (1 − F₀)(1 − ω_i·h)⁵   (Schlick)
//! ```
//!
//! with α = roughness² (the perceptual parameterisation of Burley 2012).
//! ∫ D(h) (n·h) dω_h = 1, and a single-scattering microfacet model never reflects more
//! than it receives; the model is reciprocal.
//!
//! | name | type | default | meaning |
//! |---|---|---|---|
//! | `diffuse` | colour | (0.4, 0.4, 0.4) | ρ_d |
//! | `f0` | colour | (0.04, 0.04, 0.04) | reflectance at normal incidence (0.04: plastics; metals: their colour) |
//! | `roughness` | 0.02..=1 | 0.3 | perceptual roughness, α = roughness² |

use glam::Vec3;

use super::{BrdfModel, MIN_COS, ParamVisitor, PreparedBrdf, ScalarParam, lanes_inv_length};
use crate::lanes::{LANES, Lanes};

/// GGX microfacet BRDF with a Lambertian base.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Ggx {
    /// Diffuse albedo ρ_d.
    pub diffuse: [f32; 3],
    /// Fresnel reflectance at normal incidence F₀.
    pub f0: [f32; 3],
    /// Perceptual roughness (α = roughness²).
    pub roughness: f32,
}

impl Default for Ggx {
    fn default() -> Self {
        Self {
            diffuse: [0.4; 3],
            f0: [0.04; 3],
            roughness: 0.3,
        }
    }
}

/// The GGX normal distribution D(h) for cos θ_h = `nh`.
pub fn ggx_d(alpha: f32, nh: f32) -> f32 {
    let a2 = alpha * alpha;
    let t = nh * nh * (a2 - 1.0) + 1.0;
    a2 / (std::f32::consts::PI * t * t)
}

/// What a GGX lobe needs of one light direction (x, y, z) at normal `n`, viewer
/// `wo`: cos θ_i, D(h) for α² = `a2`, and the Schlick weight (1 − ω·h)⁵ (ω_i·h =
/// ω_o·h), written without branches for the lanes.
#[inline(always)]
pub(crate) fn lobe_terms(
    n: Vec3,
    wo: Vec3,
    a2: f32,
    (x, y, z): (f32, f32, f32),
) -> (f32, f32, f32) {
    let cos_i = n.x * x + n.y * y + n.z * z;
    let (hx, hy, hz) = (x + wo.x, y + wo.y, z + wo.z);
    let inv = lanes_inv_length(hx * hx + hy * hy + hz * hz);
    let (hx, hy, hz) = (hx * inv, hy * inv, hz * inv);
    let nh = n.x * hx + n.y * hy + n.z * hz;
    let nh = if nh > 0.0 { nh } else { 0.0 };
    let t = nh * nh * (a2 - 1.0) + 1.0;
    let d = a2 / (std::f32::consts::PI * t * t);
    let ih = x * hx + y * hy + z * hz;
    let ih = if ih > 0.0 { ih } else { 0.0 };
    let q = 1.0 - if ih < 1.0 { ih } else { 1.0 };
    let q2 = q * q;
    (cos_i, d, q2 * q2 * q)
}

/// GGX at one vertex.
#[derive(Clone, Copy, Debug)]
pub struct PreparedGgx {
    diffuse: Vec3,
    f0: Vec3,
    a2: f32,
    n: Vec3,
    wo: Vec3,
    cos_o: f32,
    lambda_o: f32,
}

impl PreparedBrdf for PreparedGgx {
    #[inline(always)]
    fn eval(&self, wi: Vec3) -> Vec3 {
        let cos_i = self.n.dot(wi);
        if cos_i <= 0.0 {
            return self.diffuse;
        }
        let h = (wi + self.wo).normalize_or_zero();
        let nh = self.n.dot(h).max(0.0);
        let t = nh * nh * (self.a2 - 1.0) + 1.0;
        let d = self.a2 / (std::f32::consts::PI * t * t);
        let lambda_i = (cos_i * cos_i * (1.0 - self.a2) + self.a2).sqrt();
        let vis = 0.5 / (self.cos_o * lambda_i + cos_i * self.lambda_o);
        let ih = wi.dot(h).clamp(0.0, 1.0);
        let f = self.f0 + (Vec3::ONE - self.f0) * (1.0 - ih).powi(5);
        self.diffuse + f * (d * vis)
    }

    #[inline(always)]
    fn eval_lanes(&self, w: &[Lanes; 3], f: &mut [Lanes; 3]) {
        let (n, wo, a2) = (self.n, self.wo, self.a2);
        // Per lane: the lobe D·vis (0 where cos θ_i ≤ 0) and the Schlick weight (1 − ω_i·h)⁵.
        let mut dv = [0.0; LANES];
        let mut p5 = [0.0; LANES];
        for j in 0..LANES {
            let (cos_i, d, q5) = lobe_terms(n, wo, a2, (w[0][j], w[1][j], w[2][j]));
            let lit = cos_i > 0.0;
            let c = if lit { cos_i } else { 1.0 };
            let lambda_i = (c * c * (1.0 - a2) + a2).sqrt();
            let vis = 0.5 / (self.cos_o * lambda_i + c * self.lambda_o);
            dv[j] = if lit { d * vis } else { 0.0 };
            p5[j] = q5;
        }
        for (c, fc) in f.iter_mut().enumerate() {
            let (base, f0) = (self.diffuse[c], self.f0[c]);
            for j in 0..LANES {
                fc[j] = base + (f0 + (1.0 - f0) * p5[j]) * dv[j];
            }
        }
    }
}

impl BrdfModel for Ggx {
    type Prepared = PreparedGgx;

    fn prepare(&self, n: Vec3, wo: Vec3) -> PreparedGgx {
        let alpha = self.roughness * self.roughness;
        let a2 = alpha * alpha;
        let cos_o = n.dot(wo).max(MIN_COS);
        PreparedGgx {
            diffuse: Vec3::from(self.diffuse) * std::f32::consts::FRAC_1_PI,
            f0: Vec3::from(self.f0),
            a2,
            n,
            wo,
            cos_o,
            lambda_o: (cos_o * cos_o * (1.0 - a2) + a2).sqrt(),
        }
    }

    fn visit(&mut self, v: &mut dyn ParamVisitor) {
        v.color("diffuse", &mut self.diffuse);
        v.color("f0", &mut self.f0);
        v.scalar(ScalarParam {
            name: "roughness",
            value: &mut self.roughness,
            min: 0.02,
            max: 1.0,
            logarithmic: false,
        });
    }
}
