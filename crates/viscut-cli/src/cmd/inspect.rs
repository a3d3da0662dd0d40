//! `viscut inspect`: what a data file holds and what it would weigh in the other coding.

use std::path::PathBuf;

use anyhow::Result;
use viscut_core::format::{DataFile, DataParams, SectionStats};

/// Arguments of `viscut inspect`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The data file.
    pub file: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// What `--json` prints.
#[derive(serde::Serialize)]
struct Report<'a> {
    file: String,
    file_bytes: usize,
    params: &'a DataParams,
    stats: viscut_core::format::DataStats,
    height_bytes: usize,
    baseline_bytes: usize,
    ratio: f64,
}

/// The parameters: directions, codings, thresholds, the fields.
fn print_params(p: &DataParams) {
    println!(
        "  N = {} ({} ordering), coding {}, SVC values {}, VCF values {}",
        1u64 << p.directions.log2_n,
        p.ordering.name(),
        p.coding.name(),
        p.svc_values.name(),
        p.vcf_values.name()
    );
    println!(
        "  SVC thresholds: error {} ({:?}), solid angle {} sr; VCF: error {}",
        p.svc.max_error, p.svc.measure, p.svc.max_solid_angle, p.vcf.max_error
    );
    if let Some(field) = &p.field {
        println!(
            "  field: {} spheres × 6 × {} × {}, radii {}–{} × r ({:?}), centre {:?}, r = {}",
            field.params.spheres,
            field.params.grid,
            field.params.grid,
            field.params.inner,
            field.params.outer,
            field.params.spacing,
            field.centre,
            field.radius
        );
    }
    if let Some(g) = &p.ground {
        println!(
            "  ground field: plane y = {}, {} + {} rings × {} sectors, evenly spaced to {} × r",
            g.height, g.params.near_rings, g.params.far_rings, g.params.sectors, g.params.near
        );
    }
}

/// A section's cuts: sizes, histograms, bytes in every coding.
fn print_section(name: &str, s: &SectionStats) {
    println!(
        "  {name}: {} cuts, {} nodes; size min {} median {} mean {:.1} p95 {} max {}",
        s.cuts, s.nodes, s.min, s.median, s.mean, s.p95, s.max
    );
    let hist: Vec<String> = s
        .histogram
        .iter()
        .enumerate()
        .filter(|(_, c)| **c > 0)
        .map(|(b, c)| format!("{}–{}: {c}", 1u64 << b, (2u64 << b) - 1))
        .collect();
    println!("    histogram: {}", hist.join(", "));
    let lin: Vec<String> = s
        .linear_histogram
        .iter()
        .enumerate()
        .map(|(b, c)| {
            let w = s.linear_width();
            let a = s.min + b as u32 * w;
            format!("{}–{}: {c}", a, a + w - 1)
        })
        .collect();
    println!("    in 10 equal buckets: {}", lin.join(", "));
    println!(
        "    bytes: height-coded {} ({:.2} MB), index-coded {} ({:.2} MB), baseline index + f32 {} ({:.2} MB)",
        s.height_bytes,
        s.height_bytes as f64 / 1e6,
        s.index_bytes,
        s.index_bytes as f64 / 1e6,
        s.baseline_bytes,
        s.baseline_bytes as f64 / 1e6
    );
}

/// Runs `viscut inspect`.
pub fn run(a: Args) -> Result<()> {
    let f = DataFile::open(&a.file, None)?;
    let stats = f.stats();
    let (hb, bb) = (stats.height_bytes(), stats.baseline_bytes());
    let r = Report {
        file: a.file.display().to_string(),
        file_bytes: f.file_bytes(),
        params: f.params(),
        stats,
        height_bytes: hb,
        baseline_bytes: bb,
        ratio: hb as f64 / bb as f64,
    };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
        return Ok(());
    }
    println!("{} ({} bytes)", r.file, r.file_bytes);
    print_params(f.params());
    print_section("SVC", &r.stats.svc);
    if let Some(v) = &r.stats.vcf {
        print_section("VCF", v);
    }
    if let Some(g) = &r.stats.ground {
        print_section("ground field", g);
    }
    println!(
        "  all cuts: height-coded {:.2} MB, baseline {:.2} MB, ratio {:.3}",
        hb as f64 / 1e6,
        bb as f64 / 1e6,
        r.ratio
    );
    Ok(())
}
