//! Precomputation parameter overrides, shared by scene files (`[precompute]`) and the
//! command line (`--svc-error 0.01` …): each given field replaces the default.
//!
//! One list (the `precompute_overrides!` macro) declares every override once: its doc (the
//! help text), its `clap` attributes, its type, and how it sets [`PrecomputeParams`].
//! The struct, [`PrecomputeOverrides::apply`] and [`PrecomputeOverrides::merged`] are
//! made from it.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};
use viscut_core::cut::{CutCoding, ValueCoding};
use viscut_core::field::RadiusSpacing;
use viscut_core::select::ErrorMeasure;
use viscut_core::svc::SvcFunction;
use viscut_core::tree::LeafOrdering;
use viscut_precompute::PrecomputeParams;

/// Declares [`PrecomputeOverrides`] from one list of fields: `doc`, `name: Type
/// [clap arguments]`, then `=> |params, value| how it sets the parameters` (fields
/// without one are not parameters). `apply` sets the fields in the order listed.
macro_rules! precompute_overrides {
    ($(
        $(#[$meta:meta])*
        $field:ident : $ty:ty [$($arg:tt)*]
        $(=> |$p:ident, $v:ident| $set:expr)?
    ),* $(,)?) => {
        /// Overrides of [`PrecomputeParams`] and where data files go.
        #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
        #[cfg_attr(feature = "clap", derive(clap::Args))]
        #[serde(default, deny_unknown_fields)]
        pub struct PrecomputeOverrides {
            $(
                $(#[$meta])*
                #[cfg_attr(feature = "clap", arg($($arg)*))]
                #[serde(skip_serializing_if = "Option::is_none")]
                pub $field: Option<$ty>,
            )*
        }

        impl PrecomputeOverrides {
            /// Applies the overrides given over `p`.
            pub fn apply(&self, p: &mut PrecomputeParams) {
                $($(
                    if let Some($v) = self.$field {
                        let $p = &mut *p;
                        $set;
                    }
                )?)*
            }

            /// These overrides, then `other`'s where it gives one.
            pub fn merged(&self, other: &Self) -> Self {
                Self {
                    $($field: other.$field.clone().or_else(|| self.$field.clone()),)*
                }
            }
        }
    };
}

precompute_overrides! {
    /// log2 of the number of directions N (6..=16; default 15).
    log2_n: u32 [long, value_name = "K"] => |p, k| set_log2_n(p, k),
    /// Seed of the direction generator.
    direction_seed: u64 [long] => |p, v| p.directions.seed = v,
    /// Leaf ordering of the direction tree: median-split (default) or hilbert.
    ordering: LeafOrdering [long] => |p, v| p.ordering = v,
    /// What SVCs hold: visibility (default; cosine at shading) or visibility-cosine (the paper).
    svc_function: SvcFunction [long] => |p, v| p.svc_function = v,
    /// SVC error threshold (default 0).
    svc_error: f32 [long] => |p, v| p.svc.max_error = v,
    /// SVC solid-angle threshold in steradians (default 0.0125).
    svc_solid_angle: f32 [long] => |p, v| p.svc.max_solid_angle = v,
    /// Error measure of both selections: mean-absolute (default) or integrated.
    error_measure: ErrorMeasure [long] => |p, m| {
        p.svc.measure = m;
        p.vcf.measure = m;
    },
    /// VCF error threshold (default 0: only equal regions merge).
    vcf_error: f32 [long] => |p, v| p.vcf.max_error = v,
    /// Number of VCF spheres (default 32).
    spheres: u32 [long] => |p, v| p.field.spheres = v,
    /// VCF grid cells per cube-face edge (default 32).
    grid: u32 [long] => |p, v| p.field.grid = v,
    /// Innermost VCF radius in bounding radii (default 0.2).
    inner: f32 [long] => |p, v| p.field.inner = v,
    /// Outermost VCF radius in bounding radii (default 10).
    outer: f32 [long] => |p, v| p.field.outer = v,
    /// VCF radius spacing: linear or geometric.
    spacing: RadiusSpacing [long] => |p, v| p.field.spacing = v,
    /// Whether objects over a ground keep a ground field (default true).
    ground_field: bool [long, value_name = "BOOL"] => |p, v| p.ground_field.enabled = v,
    /// Ground-field rings evenly spaced out to `ground_near` (default 96).
    ground_rings: u32 [long] => |p, v| p.ground_field.near_rings = v,
    /// Ground-field rings geometrically spaced beyond (default 32).
    ground_far_rings: u32 [long] => |p, v| p.ground_field.far_rings = v,
    /// Ground-field points per ring (default 512).
    ground_sectors: u32 [long] => |p, v| p.ground_field.sectors = v,
    /// Radius of the evenly spaced rings in bounding radii (default 2).
    ground_near: f32 [long] => |p, v| p.ground_field.near = v,
    /// Ground-field refinement near contact: cells within this many bounding radii of the surface may be split (default 0.03; 0: none).
    ground_contact: f32 [long] => |p, v| p.ground_field.contact = v,
    /// Smallest refined ground-field cell edge in bounding radii (default 0.002).
    ground_contact_cell: f32 [long] => |p, v| p.ground_field.contact_cell = v,
    /// A ground-field cell is split when its corner cuts spread over more than this fraction of the cosine-weighted sky (default 0.001).
    ground_contact_spread: f32 [long] => |p, v| p.ground_field.contact_spread = v,
    /// At most this many ground-field refinement points per base point (default 1; the highest-scoring cells first).
    ground_contact_budget: f32 [long] => |p, v| p.ground_field.contact_budget = v,
    /// Cut coding: height (the paper; default) or index (the baseline).
    coding: CutCoding [long] => |p, v| p.coding = v,
    /// SVC value coding: bit (default: binary visibility), u8 or f32.
    svc_values: ValueCoding [long] => |p, v| p.svc_values = v,
    /// VCF value coding: bit (default), u8 or f32.
    vcf_values: ValueCoding [long] => |p, v| p.vcf_values = v,
    /// Ray origin offset in bounding radii (default 1e-4).
    ray_offset: f32 [long] => |p, v| p.ray_offset = v,
    /// Folder for data files (scene files: relative to the scene).
    #[serde(rename = "cache")]
    data_dir: PathBuf [long = "cache", id = "cache", value_name = "DIR"],
}

/// Sets N = 2^k, keeping the solid-angle threshold at least one leaf.
fn set_log2_n(p: &mut PrecomputeParams, k: u32) {
    let n = (1u64 << k.min(30)) as f32;
    p.directions.log2_n = k;
    p.svc.max_solid_angle = p
        .svc
        .max_solid_angle
        .max(4.0 * std::f32::consts::PI / n * 1.01);
}

impl PrecomputeOverrides {
    /// The precomputation parameters: defaults with these overrides.
    pub fn params(&self) -> PrecomputeParams {
        let mut p = PrecomputeParams::default();
        self.apply(&mut p);
        p
    }
}
