//! Precomputation parameters, their defaults and why.
//!
//! | name | default | meaning |
//! |---|---|---|
//! | `directions` | N = 2^15, seed 1, 30 iterations | the sample directions (METHOD.md: 32,768 or 65,536) |
//! | `ordering` | median-split | leaf ordering of the direction tree |
//! | `svc.max_error` | 0.02 | SVC error threshold, mean absolute deviation of Ṽ_s within a node |
//! | `svc.max_solid_angle` | 0.0125 sr | SVC solid-angle threshold: nodes of at most 32 leaves at N = 32,768 |
//! | `vcf.max_error` | 0 | VCF error threshold: only regions of equal visibility merge (METHOD.md: "under 0.25") |
//! | `vcf.max_solid_angle` | none | METHOD.md: no solid-angle threshold for VCFs |
//! | `field` | 32 spheres, 6 × 32 × 32, 0.2 r .. 10 r, linear | VCF sample points |
//! | `coding` | height | cut positions: 4-bit heights (the paper), or indices (the baseline) |
//! | `svc_values` | u8 | SVC values: 8 bits, a step of 1/255 ≈ 0.004, well below the error threshold |
//! | `vcf_values` | bit | VCF values: 1 bit, exact for a zero error threshold |
//! | `ray_offset` | 10⁻⁴ | origin offset along the normal and t_near, in bounding radii |
//!
//! The SVC thresholds were chosen on the bunny so that per-vertex shading errors stay
//! under 1% against the brute-force reference for diffuse and Blinn-Phong α = 70
//! (`docs/BENCHMARKS.md` has the sweep): the solid-angle limit keeps the BRDF and the
//! cosine nearly constant within a node even for a sharp lobe, the error limit keeps
//! shadow boundaries resolved.

use viscut_core::cut::{CutCoding, ValueCoding};
use viscut_core::field::FieldParams;
use viscut_core::select::{ErrorMeasure, SelectParams};
use viscut_core::sphere::RepulsionParams;
use viscut_core::tree::LeafOrdering;

use crate::PrecomputeError;

/// Everything that decides an object's precomputed data.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PrecomputeParams {
    /// The sample directions.
    pub directions: RepulsionParams,
    /// Leaf ordering of the direction tree.
    pub ordering: LeafOrdering,
    /// SVC thresholds.
    pub svc: SelectParams,
    /// VCF thresholds.
    pub vcf: SelectParams,
    /// VCF sample points.
    pub field: FieldParams,
    /// How cut positions are stored.
    pub coding: CutCoding,
    /// How SVC values are stored.
    pub svc_values: ValueCoding,
    /// How VCF values are stored.
    pub vcf_values: ValueCoding,
    /// Ray offset in bounding radii.
    pub ray_offset: f32,
}

impl Default for PrecomputeParams {
    fn default() -> Self {
        Self {
            directions: RepulsionParams::default(),
            ordering: LeafOrdering::MedianSplit,
            svc: SelectParams {
                max_error: 0.02,
                max_solid_angle: 0.0125,
                measure: ErrorMeasure::MeanAbsolute,
            },
            vcf: SelectParams {
                max_error: 0.0,
                max_solid_angle: f32::INFINITY,
                measure: ErrorMeasure::MeanAbsolute,
            },
            field: FieldParams::default(),
            coding: CutCoding::Height,
            svc_values: ValueCoding::U8,
            vcf_values: ValueCoding::Bit,
            ray_offset: 1e-4,
        }
    }
}

impl PrecomputeParams {
    /// Small parameters for tests and quick looks: N = 2^k and a coarse field.
    pub fn small(log2_n: u32, spheres: u32, grid: u32) -> Self {
        let n = (1u64 << log2_n) as f32;
        Self {
            directions: RepulsionParams::with_log2_n(log2_n),
            svc: SelectParams {
                max_error: 0.02,
                // The same solid angle per node as the default at N = 32,768, at least one leaf.
                max_solid_angle: 0.0125f32.max(4.0 * std::f32::consts::PI / n * 1.01),
                measure: ErrorMeasure::MeanAbsolute,
            },
            field: FieldParams {
                spheres,
                grid,
                ..FieldParams::default()
            },
            ..Self::default()
        }
    }

    /// Checks every parameter.
    pub fn validate(&self) -> Result<(), PrecomputeError> {
        let core = |e: viscut_core::CoreError| PrecomputeError::Params(e.to_string());
        self.svc.validate().map_err(core)?;
        self.vcf.validate().map_err(core)?;
        self.field.validate().map_err(core)?;
        if !(viscut_core::sphere::MIN_LOG2_N..=viscut_core::sphere::MAX_LOG2_N).contains(&self.directions.log2_n) {
            return Err(PrecomputeError::Params(format!(
                "log2 of the direction count must be within {}..={}, got {}",
                viscut_core::sphere::MIN_LOG2_N,
                viscut_core::sphere::MAX_LOG2_N,
                self.directions.log2_n
            )));
        }
        if self.vcf_values == ValueCoding::Bit && self.vcf.max_error > 0.0 {
            return Err(PrecomputeError::Params(
                "1-bit VCF values need a zero VCF error threshold (interpolated values are not binary); use --vcf-values u8".into(),
            ));
        }
        if self.svc_values == ValueCoding::Bit {
            return Err(PrecomputeError::Params("SVC values are not binary (they carry the cosine); use u8 or f32".into()));
        }
        if !(self.ray_offset >= 0.0 && self.ray_offset < 0.1) {
            return Err(PrecomputeError::Params(format!("ray offset must be within [0, 0.1) bounding radii, got {}", self.ray_offset)));
        }
        Ok(())
    }
}
