//! Options shared by several subcommands: precomputation parameters and mesh loading.

use clap::Args as ClapArgs;
use viscut_core::cut::{CutCoding, ValueCoding};
use viscut_core::field::RadiusSpacing;
use viscut_core::select::ErrorMeasure;
use viscut_core::tree::LeafOrdering;
use viscut_mesh::NormalMode;
use viscut_precompute::PrecomputeParams;

/// Precomputation parameters; each overrides the default (or the scene's value).
#[derive(ClapArgs, Debug, Clone, Default)]
pub struct PrecomputeOptions {
    /// log2 of the number of directions N (6..=16; default 15).
    #[arg(long, value_name = "K")]
    pub log2_n: Option<u32>,
    /// Seed of the direction generator.
    #[arg(long)]
    pub direction_seed: Option<u64>,
    /// Leaf ordering of the direction tree: median-split or hilbert.
    #[arg(long)]
    pub ordering: Option<LeafOrdering>,
    /// SVC error threshold (default 0.02).
    #[arg(long)]
    pub svc_error: Option<f32>,
    /// SVC solid-angle threshold in steradians (default 0.0125).
    #[arg(long)]
    pub svc_solid_angle: Option<f32>,
    /// Error measure of both selections: mean-absolute or integrated.
    #[arg(long)]
    pub error_measure: Option<ErrorMeasure>,
    /// VCF error threshold (default 0: only equal regions merge).
    #[arg(long)]
    pub vcf_error: Option<f32>,
    /// Number of VCF spheres (default 32).
    #[arg(long)]
    pub spheres: Option<u32>,
    /// VCF grid cells per cube-face edge (default 32).
    #[arg(long)]
    pub grid: Option<u32>,
    /// Innermost VCF radius in bounding radii (default 0.2).
    #[arg(long)]
    pub inner: Option<f32>,
    /// Outermost VCF radius in bounding radii (default 10).
    #[arg(long)]
    pub outer: Option<f32>,
    /// VCF radius spacing: linear or geometric.
    #[arg(long)]
    pub spacing: Option<RadiusSpacing>,
    /// Cut coding: height (the paper) or index (the baseline).
    #[arg(long)]
    pub coding: Option<CutCoding>,
    /// SVC value coding: u8 or f32.
    #[arg(long)]
    pub svc_values: Option<ValueCoding>,
    /// VCF value coding: bit, u8 or f32.
    #[arg(long)]
    pub vcf_values: Option<ValueCoding>,
    /// Ray origin offset in bounding radii (default 1e-4).
    #[arg(long)]
    pub ray_offset: Option<f32>,
}

impl PrecomputeOptions {
    /// Applies the options given over `p`.
    pub fn apply(&self, p: &mut PrecomputeParams) {
        if let Some(k) = self.log2_n {
            let n = (1u64 << k.min(30)) as f32;
            p.directions.log2_n = k;
            // Keep the solid-angle threshold at least one leaf.
            p.svc.max_solid_angle = p.svc.max_solid_angle.max(4.0 * std::f32::consts::PI / n * 1.01);
        }
        if let Some(s) = self.direction_seed {
            p.directions.seed = s;
        }
        if let Some(o) = self.ordering {
            p.ordering = o;
        }
        if let Some(e) = self.svc_error {
            p.svc.max_error = e;
        }
        if let Some(s) = self.svc_solid_angle {
            p.svc.max_solid_angle = s;
        }
        if let Some(m) = self.error_measure {
            p.svc.measure = m;
            p.vcf.measure = m;
        }
        if let Some(e) = self.vcf_error {
            p.vcf.max_error = e;
        }
        if let Some(s) = self.spheres {
            p.field.spheres = s;
        }
        if let Some(g) = self.grid {
            p.field.grid = g;
        }
        if let Some(i) = self.inner {
            p.field.inner = i;
        }
        if let Some(o) = self.outer {
            p.field.outer = o;
        }
        if let Some(s) = self.spacing {
            p.field.spacing = s;
        }
        if let Some(c) = self.coding {
            p.coding = c;
        }
        if let Some(v) = self.svc_values {
            p.svc_values = v;
        }
        if let Some(v) = self.vcf_values {
            p.vcf_values = v;
        }
        if let Some(o) = self.ray_offset {
            p.ray_offset = o;
        }
    }
}

/// How a mesh file is read and placed.
#[derive(ClapArgs, Debug, Clone, Default)]
pub struct MeshOptions {
    /// Weld vertices closer than this fraction of the bounding-box diagonal.
    #[arg(long, value_name = "TOLERANCE")]
    pub weld: Option<f32>,
    /// Vertex normals: angle, area or file.
    #[arg(long, value_parser = parse_normals)]
    pub normals: Option<NormalMode>,
    /// Scale the mesh so that its largest extent is SIZE, base on y = 0, centred in x, z.
    #[arg(long, value_name = "SIZE")]
    pub fit: Option<f32>,
}

fn parse_normals(s: &str) -> Result<NormalMode, String> {
    s.parse()
}
