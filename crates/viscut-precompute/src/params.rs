//! Precomputation parameters, their defaults and why.
//!
//! | name | default | meaning |
//! |---|---|---|
//! | `directions` | N = 2^15, seed 1, 30 iterations | the sample directions (METHOD.md: 32,768 or 65,536) |
//! | `ordering` | median-split | leaf ordering of the direction tree |
//! | `svc_function` | visibility | what SVCs hold: V_s (cosine at shading) or, as the paper, V_s · cos |
//! | `svc.max_error` | 0 | SVC error threshold (mean absolute deviation within a node); 0 keeps visibility exact |
//! | `svc.max_solid_angle` | 0.0125 sr | SVC solid-angle threshold: nodes of at most 32 leaves at N = 32,768 |
//! | `vcf.max_error` | 0 | VCF error threshold: only regions of equal visibility merge (METHOD.md: "under 0.25") |
//! | `vcf.max_solid_angle` | none | METHOD.md: no solid-angle threshold for VCFs |
//! | `field` | 32 spheres, 6 × 32 × 32, 0.2 r .. 10 r, linear | VCF sample points |
//! | `ground_field` | 96 + 32 rings × 512 sectors, even to 2 r | ground-field points (only with a `ground_height`) |
//! | `ground_height` | none | the ground plane's height in the object's frame; a scene sets it for every object over a ground |
//! | `coding` | height | cut positions: 4-bit heights (the paper), or indices (the baseline) |
//! | `svc_values` | bit | SVC values: 1 bit (binary visibility); u8 (a step of 1/255) for V_s · cos |
//! | `vcf_values` | bit | VCF values: 1 bit, exact for a zero error threshold |
//! | `ray_offset` | 10⁻⁴ | origin offset along the normal and t_near, in bounding radii |
//!
//! With visibility SVCs the cut is exact and the solid-angle limit alone decides how
//! well the cosine and the BRDF are sampled within a node; `docs/BENCHMARKS.md` has the
//! sweep on the bunny against the brute-force reference. The paper's configuration is
//! `svc_function = "visibility-cosine"`, `svc_error = 0.02`, `svc_values = "u8"`.

use viscut_core::cut::{CutCoding, ValueCoding};
use viscut_core::field::{FieldParams, GroundFieldParams};
use viscut_core::select::{ErrorMeasure, SelectParams};
use viscut_core::sphere::RepulsionParams;
use viscut_core::svc::SvcFunction;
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
    /// What SVCs hold.
    pub svc_function: SvcFunction,
    /// SVC thresholds.
    pub svc: SelectParams,
    /// VCF thresholds.
    pub vcf: SelectParams,
    /// VCF sample points.
    pub field: FieldParams,
    /// Ground-field sample points.
    pub ground_field: GroundFieldParams,
    /// Height of the ground plane in the object's frame: with one (and
    /// `ground_field.enabled`) the object keeps a ground field on that plane.
    pub ground_height: Option<f32>,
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
            svc_function: SvcFunction::Visibility,
            svc: SelectParams {
                max_error: 0.0,
                max_solid_angle: 0.0125,
                measure: ErrorMeasure::MeanAbsolute,
            },
            vcf: SelectParams {
                max_error: 0.0,
                max_solid_angle: f32::INFINITY,
                measure: ErrorMeasure::MeanAbsolute,
            },
            field: FieldParams::default(),
            ground_field: GroundFieldParams::default(),
            ground_height: None,
            coding: CutCoding::Height,
            svc_values: ValueCoding::Bit,
            vcf_values: ValueCoding::Bit,
            ray_offset: 1e-4,
        }
    }
}

impl PrecomputeParams {
    /// The ground height a ground field is made for: `ground_height` when the ground
    /// field is enabled.
    pub fn ground_field_height(&self) -> Option<f32> {
        self.ground_height.filter(|_| self.ground_field.enabled)
    }

    /// Small parameters for tests and quick looks: N = 2^k and a coarse field.
    pub fn small(log2_n: u32, spheres: u32, grid: u32) -> Self {
        let n = (1u64 << log2_n) as f32;
        Self {
            directions: RepulsionParams::with_log2_n(log2_n),
            svc: SelectParams {
                // The same solid angle per node as the default at N = 32,768, at least one leaf.
                max_solid_angle: 0.0125f32.max(4.0 * std::f32::consts::PI / n * 1.01),
                ..Self::default().svc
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
        self.ground_field.validate().map_err(core)?;
        if self.ground_height.is_some_and(|h| !h.is_finite()) {
            return Err(PrecomputeError::Params(
                "the ground height must be finite".into(),
            ));
        }
        if !(viscut_core::sphere::MIN_LOG2_N..=viscut_core::sphere::MAX_LOG2_N)
            .contains(&self.directions.log2_n)
        {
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
        if self.svc_values == ValueCoding::Bit
            && (self.svc_function != SvcFunction::Visibility || self.svc.max_error > 0.0)
        {
            return Err(PrecomputeError::Params(
                "1-bit SVC values need visibility SVCs with a zero error threshold (V_s · cos and merged clusters are not binary); use --svc-values u8".into(),
            ));
        }
        if !(self.ray_offset >= 0.0 && self.ray_offset < 0.1) {
            return Err(PrecomputeError::Params(format!(
                "ray offset must be within [0, 0.1) bounding radii, got {}",
                self.ray_offset
            )));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The message `validate` refuses `p` with.
    fn refusal(p: &PrecomputeParams) -> String {
        p.validate().expect_err("refused").to_string()
    }

    #[test]
    fn the_defaults_and_the_small_parameters_are_valid() {
        PrecomputeParams::default().validate().unwrap();
        for k in [6, 8, 10, 15] {
            let p = PrecomputeParams::small(k, 2, 2);
            p.validate().unwrap();
            // At least one leaf's solid angle per SVC node.
            let leaf = 4.0 * std::f32::consts::PI / (1u64 << k) as f32;
            assert!(p.svc.max_solid_angle > leaf, "k = {k}");
        }
        assert_eq!(
            PrecomputeParams::small(15, 32, 32).svc,
            PrecomputeParams::default().svc
        );
    }

    #[test]
    fn out_of_range_parameters_are_refused_with_a_reason() {
        let ok = PrecomputeParams::small(8, 2, 2);
        let mut p = ok.clone();
        p.ground_height = Some(f32::NAN);
        assert_eq!(
            refusal(&p),
            "invalid precomputation parameters: the ground height must be finite"
        );
        let mut p = ok.clone();
        p.directions.log2_n = 17;
        assert_eq!(
            refusal(&p),
            "invalid precomputation parameters: log2 of the direction count must be within 6..=16, got 17"
        );
        let mut p = ok.clone();
        p.ray_offset = 0.1;
        assert_eq!(
            refusal(&p),
            "invalid precomputation parameters: ray offset must be within [0, 0.1) bounding radii, got 0.1"
        );
        p.ray_offset = f32::NAN;
        assert!(refusal(&p).contains("ray offset must be within"));
        let mut p = ok.clone();
        p.svc.max_error = -1.0;
        assert_eq!(
            refusal(&p),
            "invalid precomputation parameters: invalid parameter: error threshold must be finite and ≥ 0, got -1"
        );
        let mut p = ok.clone();
        p.field.spheres = 1;
        assert!(refusal(&p).contains("a field needs 2..=256 spheres"));
    }

    #[test]
    fn one_bit_values_need_binary_cuts() {
        let ok = PrecomputeParams::small(8, 2, 2);
        let mut p = ok.clone();
        p.vcf.max_error = 0.1;
        assert!(refusal(&p).starts_with(
            "invalid precomputation parameters: 1-bit VCF values need a zero VCF error threshold"
        ));
        p.vcf_values = ValueCoding::U8;
        p.validate().unwrap();
        let mut p = ok.clone();
        p.svc_function = SvcFunction::VisibilityCosine;
        assert!(refusal(&p).contains("1-bit SVC values need visibility SVCs"));
        p.svc_function = SvcFunction::Visibility;
        p.svc.max_error = 0.02;
        assert!(refusal(&p).ends_with("use --svc-values u8"));
        p.svc_values = ValueCoding::U8;
        p.validate().unwrap();
    }

    #[test]
    fn the_ground_field_needs_its_switch_and_a_height() {
        let mut p = PrecomputeParams::default();
        assert_eq!(p.ground_field_height(), None);
        p.ground_height = Some(-0.5);
        assert_eq!(p.ground_field_height(), Some(-0.5));
        p.ground_field.enabled = false;
        assert_eq!(p.ground_field_height(), None);
    }
}
