//! Normalised (modified) Phong: f_r = ρ_d/π + ρ_s · (α + 2)/(2π) · max(0, r·ω_i)^α,
//! r = 2 (n·ω_o) n − ω_o, the mirror direction of the viewer.
//!
//! | name | type | default | meaning |
//! |---|---|---|---|
//! | `diffuse` | colour | (0.5, 0.5, 0.5) | ρ_d |
//! | `specular` | colour | (0.4, 0.4, 0.4) | ρ_s |
//! | `exponent` | 1..=10,000 | 30 | α |
//!
//! (α + 2)/(2π) makes ∫ (r·ω_i)^α cos θ_i dω_i exactly 1 at normal incidence, its
//! largest (Lafortune and Willems 1994; Giesen 2009): ρ_d + ρ_s ≤ 1 conserves energy.
//! r(ω_o)·ω_i = r(ω_i)·ω_o, so the model is reciprocal.

use glam::Vec3;

use super::{BrdfModel, ParamVisitor, PreparedBrdf, ScalarParam, lanes_diffuse_plus, reflect};
use crate::lanes::{self, LANES, Lanes};

/// Normalised Phong BRDF.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Phong {
    /// Diffuse albedo ρ_d.
    pub diffuse: [f32; 3],
    /// Specular albedo ρ_s.
    pub specular: [f32; 3],
    /// Exponent α.
    pub exponent: f32,
}

impl Default for Phong {
    fn default() -> Self {
        Self {
            diffuse: [0.5; 3],
            specular: [0.4; 3],
            exponent: 30.0,
        }
    }
}

/// Phong at one vertex.
#[derive(Clone, Copy, Debug)]
pub struct PreparedPhong {
    diffuse: Vec3,
    specular: Vec3,
    alpha: f32,
    r: Vec3,
    cutoff: f32,
}

impl PreparedBrdf for PreparedPhong {
    #[inline(always)]
    fn eval(&self, wi: Vec3) -> Vec3 {
        let c = self.r.dot(wi);
        if c <= self.cutoff {
            return self.diffuse;
        }
        self.diffuse + self.specular * c.powf(self.alpha)
    }

    #[inline(always)]
    fn eval_lanes(&self, w: &[Lanes; 3], f: &mut [Lanes; 3]) {
        let r = self.r;
        let mut c = [0.0; LANES];
        for j in 0..LANES {
            c[j] = r.x * w[0][j] + r.y * w[1][j] + r.z * w[2][j];
        }
        let s = lanes::pow_above(&c, self.cutoff, self.alpha);
        lanes_diffuse_plus(self.diffuse, self.specular, &s, f);
    }
}

impl BrdfModel for Phong {
    type Prepared = PreparedPhong;

    fn prepare(&self, n: Vec3, wo: Vec3) -> PreparedPhong {
        let a = self.exponent;
        PreparedPhong {
            diffuse: Vec3::from(self.diffuse) * std::f32::consts::FRAC_1_PI,
            specular: Vec3::from(self.specular) * ((a + 2.0) / std::f32::consts::TAU),
            alpha: a,
            r: reflect(wo, n),
            cutoff: (1e-8f32).powf(1.0 / a).max(0.0),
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
