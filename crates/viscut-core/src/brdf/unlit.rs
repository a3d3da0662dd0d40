//! An unlit surface (glTF's `KHR_materials_unlit`): its colour is shown as it is,
//! whatever the lighting. It reflects nothing (f_r = 0); shading returns its colour
//! ([`super::Brdf::emitted`]) times the per-vertex albedo, which is how a baked scene
//! (`viscut render --bake`) shows its baked colours when it is opened again.
//!
//! | name | type | default | meaning |
//! |---|---|---|---|
//! | `color` | colour | (1, 1, 1) | the colour shown (times the per-vertex albedo) |

use glam::Vec3;

use super::{BrdfModel, ParamVisitor, PreparedBrdf};

/// An unlit material.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Unlit {
    /// The colour shown.
    pub color: [f32; 3],
}

impl Default for Unlit {
    fn default() -> Self {
        Self { color: [1.0; 3] }
    }
}

/// Unlit at one vertex: reflects nothing.
#[derive(Clone, Copy, Debug)]
pub struct PreparedUnlit;

impl PreparedBrdf for PreparedUnlit {
    #[inline(always)]
    fn eval(&self, _wi: Vec3) -> Vec3 {
        Vec3::ZERO
    }
    fn constant(&self) -> Option<Vec3> {
        Some(Vec3::ZERO)
    }
}

impl BrdfModel for Unlit {
    type Prepared = PreparedUnlit;

    fn prepare(&self, _n: Vec3, _wo: Vec3) -> PreparedUnlit {
        PreparedUnlit
    }

    fn visit(&mut self, v: &mut dyn ParamVisitor) {
        v.color("color", &mut self.color);
    }
}
