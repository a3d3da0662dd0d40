//! Lambertian diffuse reflection: f_r = ρ/π.
//!
//! | name | type | default | meaning |
//! |---|---|---|---|
//! | `albedo` | colour | (0.8, 0.8, 0.8) | ρ, the fraction of light reflected |
//!
//! ∫ f_r cos θ dω = ρ: a white (ρ = 1) Lambert surface passes the white furnace test.

use glam::Vec3;

use super::{BrdfModel, ParamVisitor, PreparedBrdf};

/// Lambertian diffuse BRDF.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Lambert {
    /// Albedo ρ per channel.
    pub albedo: [f32; 3],
}

impl Default for Lambert {
    fn default() -> Self {
        Self { albedo: [0.8; 3] }
    }
}

/// Lambert at one vertex: a constant.
#[derive(Clone, Copy, Debug)]
pub struct PreparedLambert(Vec3);

impl PreparedBrdf for PreparedLambert {
    #[inline(always)]
    fn eval(&self, _wi: Vec3) -> Vec3 {
        self.0
    }
    fn constant(&self) -> Option<Vec3> {
        Some(self.0)
    }
}

impl BrdfModel for Lambert {
    type Prepared = PreparedLambert;

    fn prepare(&self, _n: Vec3, _wo: Vec3) -> PreparedLambert {
        PreparedLambert(Vec3::from(self.albedo) * std::f32::consts::FRAC_1_PI)
    }

    fn visit(&mut self, v: &mut dyn ParamVisitor) {
        v.color("albedo", &mut self.albedo);
    }
}
