//! Normalised Blinn-Phong: f_r = ρ_d/π + ρ_s · c(α) · (n·h)^α, h = (ω_i + ω_o)/|ω_i + ω_o|.
//!
//! | name | type | default | meaning |
//! |---|---|---|---|
//! | `diffuse` | colour | (0.5, 0.5, 0.5) | ρ_d |
//! | `specular` | colour | (0.4, 0.4, 0.4) | ρ_s |
//! | `exponent` | 1..=10,000 | 15 | α (the paper edits α: 15 and 70 in its Fig. 9) |
//! | `normalisation` | `exact` or `common` | `exact` | c(α), below |
//!
//! # Normalisation (choice)
//!
//! `exact` (the default): c(α) = (α + 2)(α + 4) / (8π (2^(−α/2) + α)), the factor (F.
//! Giesen, "Derivation of Phong and Blinn-Phong BRDF normalization factors", 2009) that
//! makes the lobe's directional albedo ∫ c (n·h)^α cos θ_i dω_i exactly 1 at normal
//! incidence, where it is largest; so ρ_d + ρ_s ≤ 1 conserves energy. `common`: the
//! widespread approximation (α + 8)/(8π) (Akenine-Möller et al., *Real-Time
//! Rendering*), which overshoots the exact factor by about 8/α at normal incidence (2.71
//! against 2.63 at α = 60) and matches renderers that use it.
//!
//! The lobe is reciprocal (h is symmetric in ω_i and ω_o).

use glam::Vec3;

use super::{
    BrdfModel, ParamVisitor, PreparedBrdf, ScalarParam, lanes_diffuse_plus, lanes_inv_length,
};
use crate::lanes::{self, LANES, Lanes};

/// Normalised Blinn-Phong BRDF.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BlinnPhong {
    /// Diffuse albedo ρ_d.
    pub diffuse: [f32; 3],
    /// Specular albedo ρ_s.
    pub specular: [f32; 3],
    /// Exponent α.
    pub exponent: f32,
    /// The lobe's normalisation c(α).
    #[serde(skip_serializing_if = "is_exact")]
    pub normalisation: Normalisation,
}

/// The normalisation c(α) of the specular lobe (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Normalisation {
    /// (α + 2)(α + 4) / (8π (2^(−α/2) + α)): directional albedo 1 at normal incidence.
    #[default]
    Exact,
    /// (α + 8)/(8π), the common approximation.
    Common,
}

fn is_exact(n: &Normalisation) -> bool {
    *n == Normalisation::Exact
}

impl Default for BlinnPhong {
    fn default() -> Self {
        Self {
            diffuse: [0.5; 3],
            specular: [0.4; 3],
            exponent: 15.0,
            normalisation: Normalisation::Exact,
        }
    }
}

/// c(α), the exact normal-incidence normalisation.
pub fn normalisation(alpha: f32) -> f32 {
    let a = alpha as f64;
    ((a + 2.0) * (a + 4.0) / (8.0 * std::f64::consts::PI * ((-a / 2.0).exp2() + a))) as f32
}

/// (α + 8)/(8π), the common approximation of [`normalisation`].
pub fn common_normalisation(alpha: f32) -> f32 {
    ((alpha as f64 + 8.0) / (8.0 * std::f64::consts::PI)) as f32
}

impl Normalisation {
    /// c(α) of this form.
    pub fn factor(self, alpha: f32) -> f32 {
        match self {
            Normalisation::Exact => normalisation(alpha),
            Normalisation::Common => common_normalisation(alpha),
        }
    }
}

/// Blinn-Phong at one vertex.
#[derive(Clone, Copy, Debug)]
pub struct PreparedBlinnPhong {
    diffuse: Vec3,
    specular: Vec3,
    alpha: f32,
    n: Vec3,
    wo: Vec3,
    /// Below this n·h the lobe is under 10⁻⁸ of its peak and is skipped.
    cutoff: f32,
}

impl PreparedBrdf for PreparedBlinnPhong {
    #[inline(always)]
    fn eval(&self, wi: Vec3) -> Vec3 {
        let h = (wi + self.wo).normalize_or_zero();
        let nh = self.n.dot(h);
        if nh <= self.cutoff {
            return self.diffuse;
        }
        self.diffuse + self.specular * nh.powf(self.alpha)
    }

    #[inline(always)]
    fn eval_lanes(&self, w: &[Lanes; 3], f: &mut [Lanes; 3]) {
        let (n, wo) = (self.n, self.wo);
        let mut nh = [0.0; LANES];
        for j in 0..LANES {
            let (hx, hy, hz) = (w[0][j] + wo.x, w[1][j] + wo.y, w[2][j] + wo.z);
            let inv = lanes_inv_length(hx * hx + hy * hy + hz * hz);
            nh[j] = n.x * (hx * inv) + n.y * (hy * inv) + n.z * (hz * inv);
        }
        let s = lanes::pow_above(&nh, self.cutoff, self.alpha);
        lanes_diffuse_plus(self.diffuse, self.specular, &s, f);
    }
}

impl BrdfModel for BlinnPhong {
    type Prepared = PreparedBlinnPhong;

    fn prepare(&self, n: Vec3, wo: Vec3) -> PreparedBlinnPhong {
        PreparedBlinnPhong {
            diffuse: Vec3::from(self.diffuse) * std::f32::consts::FRAC_1_PI,
            specular: Vec3::from(self.specular) * self.normalisation.factor(self.exponent),
            alpha: self.exponent,
            n,
            wo,
            cutoff: (1e-8f32).powf(1.0 / self.exponent).max(0.0),
        }
    }

    fn visit(&mut self, v: &mut dyn ParamVisitor) {
        v.color("diffuse", &mut self.diffuse);
        v.color("specular", &mut self.specular);
        v.scalar(ScalarParam {
            name: "exponent",
            value: &mut self.exponent,
            min: 1.0,
            max: 10_000.0,
            logarithmic: true,
        });
    }
}
