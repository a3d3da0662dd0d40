//! `viscut precompute`: one mesh in, one data file out.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use viscut_mesh::{LoadOptions, Weld, load};
use viscut_precompute::{PrecomputeError, PrecomputeParams, Precomputer};
use viscut_trace::Backend;

use viscut_mesh::NormalMode;
use viscut_scene::overrides::PrecomputeOverrides;

/// Arguments of `viscut precompute`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The mesh (.obj, .ply, .gltf, .glb).
    pub input: PathBuf,
    /// The data file to write (its folder must exist, unless --parents).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Create the output's missing parent folders.
    #[arg(long)]
    pub parents: bool,
    /// Weld vertices closer than this fraction of the bounding-box diagonal.
    #[arg(long, value_name = "TOLERANCE")]
    pub weld: Option<f32>,
    /// Vertex normals: angle, area or file.
    #[arg(long)]
    pub normals: Option<NormalMode>,
    /// Scale the mesh so that its largest extent is SIZE, base on y = 0, centred in x, z.
    #[arg(long, value_name = "SIZE")]
    pub fit: Option<f32>,
    #[command(flatten)]
    pub params: PrecomputeOverrides,
    /// Keep a ground field on the plane y = H of the mesh's frame (after --fit, the
    /// ground under it is y = 0), for receivers on a ground the mesh stands on.
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub ground_height: Option<f32>,
    /// Ray tracing back end: bvh or embree (default: the fastest compiled in).
    #[arg(long)]
    pub backend: Option<Backend>,
    /// Vertices per SVC chunk (the unit of resumption).
    #[arg(long, default_value_t = 2048)]
    pub chunk_vertices: usize,
    /// Field points per VCF chunk (default: one sphere).
    #[arg(long)]
    pub chunk_points: Option<usize>,
    /// Run even when the estimated memory or disk (traced from a sample of the cuts
    /// before the run) exceeds what the machine has.
    #[arg(long)]
    pub no_resource_check: bool,
    /// No progress bar.
    #[arg(short, long)]
    pub quiet: bool,
    /// Print the run's report as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs `viscut precompute`.
pub fn run(a: Args) -> Result<()> {
    if a.input
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
    {
        bail!(
            "{} is a scene; `viscut precompute` takes one mesh. `viscut render {}` precomputes what the scene's objects lack, then renders",
            a.input.display(),
            a.input.display()
        );
    }
    if let Some(s) = a.fit
        && !(s > 0.0 && s.is_finite())
    {
        bail!("--fit needs a positive size, got {s}");
    }
    let opts = LoadOptions {
        weld: a.weld.map_or(Weld::Off, Weld::Tolerance),
        normals: a.normals.unwrap_or_default(),
        fit: a.fit.map(f64::from),
        ..LoadOptions::default()
    };
    let loaded = load(&a.input, &opts)?;
    for w in &loaded.warnings {
        eprintln!("warning: {}: {w}", a.input.display());
    }
    let mesh = loaded.mesh;
    let mut params = PrecomputeParams::default();
    a.params.apply(&mut params);
    params.ground_height = a.ground_height;
    if a.parents {
        viscut_core::atomic::create_parents(&a.output)
            .with_context(|| format!("creating the folder of {}", a.output.display()))?;
    }
    let mut job = Precomputer::new(&mesh, &params);
    if let Some(b) = a.backend {
        job.backend = b;
    }
    job.chunk_vertices = a.chunk_vertices;
    job.chunk_points = a.chunk_points;
    job.progress = !a.quiet;
    if a.no_resource_check {
        job.resources = viscut_precompute::estimate::ResourceCheck::Off;
    }
    let report = job
        .run(&a.output)
        .map_err(|e| match e {
            // The run checks the output before any work; the flag that helps is ours.
            PrecomputeError::Output(io) if io.kind() == std::io::ErrorKind::NotFound => {
                anyhow::anyhow!("cannot write the output: {io}, or pass --parents")
            }
            e => e.into(),
        })
        .with_context(|| format!("precomputing {}", a.input.display()))?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        let mrays = |r: u64, s: f64| if s > 0.0 { r as f64 / s / 1e6 } else { 0.0 };
        println!(
            "{}: {} vertices, {} field points, {} ground-field points, back end {}\n  {:.1} MB of data (estimated {:.1} MB from {} sampled cuts; peak memory estimated {:.1} MB)\n  SVC {:.1} s ({:.1} Mrays/s), VCF {:.1} s ({:.1} Mrays/s, {:.1}% of rays culled), ground field {:.1} s ({:.1} Mrays/s), total {:.1} s; {} chunks resumed, {} computed",
            a.output.display(),
            report.vertices,
            report.points,
            report.ground_points,
            report.backend,
            report.data_bytes as f64 / 1e6,
            report.estimate.data_bytes as f64 / 1e6,
            report.estimate.sampled,
            report.estimate.memory_bytes as f64 / 1e6,
            report.svc_seconds,
            mrays(report.svc_rays, report.svc_seconds),
            report.vcf_seconds,
            mrays(report.vcf_rays, report.vcf_seconds),
            100.0 * report.vcf_culled as f64 / (report.vcf_culled + report.vcf_rays).max(1) as f64,
            report.ground_seconds,
            mrays(report.ground_rays, report.ground_seconds),
            report.total_seconds,
            report.chunks_resumed,
            report.chunks_computed
        );
    }
    Ok(())
}
