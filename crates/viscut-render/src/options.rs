//! Precomputation parameter overrides, shared by scene files (`[precompute]`) and the
//! command line (`--svc-error 0.01` …): each given field replaces the default.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};
use viscut_core::cut::{CutCoding, ValueCoding};
use viscut_core::field::RadiusSpacing;
use viscut_core::format::SvcFunction;
use viscut_core::select::ErrorMeasure;
use viscut_core::tree::LeafOrdering;
use viscut_precompute::PrecomputeParams;

/// Overrides of [`PrecomputeParams`] and where data files go.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(default, deny_unknown_fields)]
pub struct PrecomputeOverrides {
    /// log2 of the number of directions N (6..=16; default 15).
    #[cfg_attr(feature = "clap", arg(long, value_name = "K"))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub log2_n: Option<u32>,
    /// Seed of the direction generator.
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub direction_seed: Option<u64>,
    /// Leaf ordering of the direction tree: median-split or hilbert.
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ordering: Option<LeafOrdering>,
    /// What SVCs hold: visibility (default; cosine at shading) or visibility-cosine (the paper).
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub svc_function: Option<SvcFunction>,
    /// SVC error threshold (default 0).
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub svc_error: Option<f32>,
    /// SVC solid-angle threshold in steradians (default 0.0125).
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub svc_solid_angle: Option<f32>,
    /// Error measure of both selections: mean-absolute or integrated.
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error_measure: Option<ErrorMeasure>,
    /// VCF error threshold (default 0: only equal regions merge).
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vcf_error: Option<f32>,
    /// Number of VCF spheres (default 32).
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spheres: Option<u32>,
    /// VCF grid cells per cube-face edge (default 32).
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub grid: Option<u32>,
    /// Innermost VCF radius in bounding radii (default 0.2).
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inner: Option<f32>,
    /// Outermost VCF radius in bounding radii (default 10).
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outer: Option<f32>,
    /// VCF radius spacing: linear or geometric.
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spacing: Option<RadiusSpacing>,
    /// Whether objects over a ground keep a ground field (default true).
    #[cfg_attr(feature = "clap", arg(long, value_name = "BOOL"))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ground_field: Option<bool>,
    /// Ground-field rings evenly spaced out to `ground_near` (default 96).
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ground_rings: Option<u32>,
    /// Ground-field rings geometrically spaced beyond (default 32).
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ground_far_rings: Option<u32>,
    /// Ground-field points per ring (default 256).
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ground_sectors: Option<u32>,
    /// Radius of the evenly spaced rings in bounding radii (default 2).
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ground_near: Option<f32>,
    /// Cut coding: height (the paper) or index (the baseline).
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coding: Option<CutCoding>,
    /// SVC value coding: u8 or f32.
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub svc_values: Option<ValueCoding>,
    /// VCF value coding: bit, u8 or f32.
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vcf_values: Option<ValueCoding>,
    /// Ray origin offset in bounding radii (default 1e-4).
    #[cfg_attr(feature = "clap", arg(long))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ray_offset: Option<f32>,
    /// Folder for data files (scene files: relative to the scene).
    #[cfg_attr(feature = "clap", arg(long, value_name = "DIR"))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cache: Option<PathBuf>,
}

impl PrecomputeOverrides {
    /// Applies the overrides given over `p`.
    pub fn apply(&self, p: &mut PrecomputeParams) {
        if let Some(k) = self.log2_n {
            let n = (1u64 << k.min(30)) as f32;
            p.directions.log2_n = k;
            // Keep the solid-angle threshold at least one leaf.
            p.svc.max_solid_angle = p
                .svc
                .max_solid_angle
                .max(4.0 * std::f32::consts::PI / n * 1.01);
        }
        macro_rules! set {
            ($($field:ident => $target:expr),* $(,)?) => {
                $(if let Some(v) = self.$field { $target = v; })*
            };
        }
        set! {
            direction_seed => p.directions.seed,
            ordering => p.ordering,
            svc_function => p.svc_function,
            svc_error => p.svc.max_error,
            svc_solid_angle => p.svc.max_solid_angle,
            vcf_error => p.vcf.max_error,
            spheres => p.field.spheres,
            grid => p.field.grid,
            inner => p.field.inner,
            outer => p.field.outer,
            spacing => p.field.spacing,
            ground_field => p.ground_field.enabled,
            ground_rings => p.ground_field.near_rings,
            ground_far_rings => p.ground_field.far_rings,
            ground_sectors => p.ground_field.sectors,
            ground_near => p.ground_field.near,
            coding => p.coding,
            svc_values => p.svc_values,
            vcf_values => p.vcf_values,
            ray_offset => p.ray_offset,
        }
        if let Some(m) = self.error_measure {
            p.svc.measure = m;
            p.vcf.measure = m;
        }
    }

    /// These overrides, then `other`'s where it gives one.
    pub fn merged(&self, other: &Self) -> Self {
        macro_rules! pick {
            ($($f:ident),*) => { Self { $($f: other.$f.clone().or_else(|| self.$f.clone())),* } };
        }
        pick!(
            log2_n,
            direction_seed,
            ordering,
            svc_function,
            svc_error,
            svc_solid_angle,
            error_measure,
            vcf_error,
            spheres,
            grid,
            inner,
            outer,
            spacing,
            ground_field,
            ground_rings,
            ground_far_rings,
            ground_sectors,
            ground_near,
            coding,
            svc_values,
            vcf_values,
            ray_offset,
            cache
        )
    }
}
