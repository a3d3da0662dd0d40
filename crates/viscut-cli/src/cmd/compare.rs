//! `viscut compare`: error figures of a result against a reference, for vertex colour
//! files (.vcol) or images (.exr, .png), and an error heat map.

use std::path::{Path, PathBuf};

use anyhow::{Result, bail};
use viscut_render::blocks::{BlockReport, BlockStats, block_errors};
use viscut_render::compare::{
    ErrorStats, VertexColors, checked_error_stats, image_heatmap, relative_errors,
};
use viscut_render::image_io::Tonemap;
use viscut_render::image_io::{read_image, write_image};
use viscut_render::raster::HdrImage;

use super::common::{AllowArgs, SceneArgs, heat_colors_per_object};
use viscut_render::raster::draw_colors;

/// Arguments of `viscut compare`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The result (.vcol, .exr or .png).
    pub result: PathBuf,
    /// The reference (same kind).
    pub reference: PathBuf,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Write an error heat map (.png): black no error, white `--scale` or more.
    #[arg(long, value_name = "FILE")]
    pub heatmap: Option<PathBuf>,
    /// Error at full scale of the heat map, in units of the reference's RMS.
    #[arg(long, default_value_t = 0.1)]
    pub scale: f32,
    /// For images: also the errors of BLOCKS × BLOCKS-pixel blocks (relative RMS each;
    /// median, 90th and 99th percentile, over all blocks and those at shadow outlines).
    #[arg(long, value_name = "BLOCKS")]
    pub blocks: Option<u32>,
    /// With --blocks: only blocks wholly white in this mask (.png or .exr), such as
    /// `viscut reference --per-pixel --mask` writes for the ground.
    #[arg(long, value_name = "FILE", requires = "blocks")]
    pub mask: Option<PathBuf>,
    /// For vertex colour files: the scene, to draw the heat map on its objects.
    #[arg(long, value_name = "SCENE")]
    pub scene: Option<PathBuf>,
    #[command(flatten)]
    pub allow: AllowArgs,
}

/// The comparison: in total and per object (vertex colours only), and block by block
/// (images, with `--blocks`).
#[derive(serde::Serialize)]
struct Report {
    kind: &'static str,
    total: ErrorStats,
    objects: Vec<(String, ErrorStats)>,
    #[serde(skip_serializing_if = "Option::is_none")]
    blocks: Option<BlockReport>,
}

/// The file's extension, lower case.
fn ext(p: &Path) -> String {
    p.extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .unwrap_or_default()
}

/// Draws the vertex errors on the scene's objects into the heat map `h`.
fn vertex_heatmap(a: &Args, h: &Path, r: &VertexColors, b: &VertexColors) -> Result<()> {
    let Some(scene) = &a.scene else {
        bail!("--heatmap on vertex colours needs --scene to draw them")
    };
    let args = SceneArgs {
        scene: scene.clone(),
        allow: a.allow.clone(),
        quiet: true,
        ..Default::default()
    };
    let built = args.build()?;
    let objects = &built.scene.file.objects;
    let matches = objects.len() == r.objects.len()
        && (0..objects.len()).all(|i| {
            built.scene.object_name(i) == r.objects[i].0
                && built.engine.objects()[i].mesh.positions.len() == r.objects[i].1.len()
        });
    if !matches {
        let names = |n: Vec<(String, usize)>| {
            n.iter()
                .map(|(a, c)| format!("{a} ({c})"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        bail!(
            "{} holds the objects {}, but the scene {} has {}",
            a.result.display(),
            names(r.objects.iter().map(|o| (o.0.clone(), o.1.len())).collect()),
            scene.display(),
            names(
                (0..objects.len())
                    .map(|i| (
                        built.scene.object_name(i),
                        built.engine.objects()[i].mesh.positions.len()
                    ))
                    .collect()
            )
        );
    }
    let e = relative_errors(&r.flat(), &b.flat());
    let colors = heat_colors_per_object(&e, r.objects.iter().map(|o| o.1.len()), a.scale);
    let im = &built.scene.file.image;
    let img = draw_colors(&built.engine, &built.camera, &colors, im.size());
    write_image(h, &img, 0.0, Tonemap::Clamp)?;
    Ok(())
}

/// Vertex colour files compared, in total and object by object.
fn compare_vertices(a: &Args) -> Result<Report> {
    let (r, b) = (
        VertexColors::read(&a.result)?,
        VertexColors::read(&a.reference)?,
    );
    if r.objects.len() != b.objects.len()
        || r.objects
            .iter()
            .zip(&b.objects)
            .any(|(x, y)| x.1.len() != y.1.len() || x.0 != y.0)
    {
        bail!(
            "{} and {} do not hold the same objects (names and vertex counts)",
            a.result.display(),
            a.reference.display()
        );
    }
    let total = stats(a, &r.flat(), &b.flat())?;
    if let Some(h) = &a.heatmap {
        vertex_heatmap(a, h, &r, &b)?;
    }
    Ok(Report {
        kind: "vertices",
        total,
        objects: r
            .objects
            .iter()
            .zip(&b.objects)
            // An object of zeros (a black one) has no relative error of its own.
            .map(|(x, y)| (x.0.clone(), viscut_render::compare::error_stats(&x.1, &y.1)))
            .collect(),
        blocks: None,
    })
}

/// The figures of the whole comparison; an error names both files when they have none.
fn stats(a: &Args, r: &[glam::Vec3], b: &[glam::Vec3]) -> Result<ErrorStats> {
    checked_error_stats(r, b).map_err(|e| {
        anyhow::anyhow!(
            "cannot compare {} with {}: {e}",
            a.result.display(),
            a.reference.display()
        )
    })
}

/// Images compared pixel by pixel.
fn compare_images(a: &Args) -> Result<Report> {
    let (r, b) = (read_image(&a.result)?, read_image(&a.reference)?);
    if (r.width, r.height) != (b.width, b.height) {
        bail!(
            "{} is {}×{}, {} is {}×{}",
            a.result.display(),
            r.width,
            r.height,
            a.reference.display(),
            b.width,
            b.height
        );
    }
    let v = |i: &viscut_render::raster::HdrImage| -> Vec<glam::Vec3> {
        i.pixels.iter().map(|p| glam::Vec3::from(*p)).collect()
    };
    let total = stats(a, &v(&r), &v(&b))?;
    if let Some(h) = &a.heatmap {
        write_image(h, &image_heatmap(&r, &b, a.scale), 0.0, Tonemap::Clamp)?;
    }
    let blocks = match a.blocks {
        Some(size) => Some(compare_blocks(a, &r, &b, size)?),
        None => None,
    };
    Ok(Report {
        kind: "pixels",
        total,
        objects: vec![],
        blocks,
    })
}

/// The block errors of `r` against `b`, within `--mask` if given.
fn compare_blocks(a: &Args, r: &HdrImage, b: &HdrImage, size: u32) -> Result<BlockReport> {
    let mask = match &a.mask {
        Some(m) => {
            let img = read_image(m)?;
            if (img.width, img.height) != (b.width, b.height) {
                bail!(
                    "the mask {} is {}×{}, the images {}×{}",
                    m.display(),
                    img.width,
                    img.height,
                    b.width,
                    b.height
                );
            }
            img.pixels.iter().map(|p| p[1] > 0.5).collect()
        }
        None => vec![true; b.pixels.len()],
    };
    block_errors(r, b, &mask, size).map_err(|e| {
        anyhow::anyhow!(
            "cannot compare {} with {} block by block: {e}",
            a.result.display(),
            a.reference.display()
        )
    })
}

/// Prints the report as text.
fn print_text(report: &Report) {
    let t = &report.total;
    println!(
        "{} {}: relative RMS error {:.4}%, max {:.4} × reference RMS, mean absolute {:.4e}",
        t.count,
        report.kind,
        100.0 * t.rel_rms,
        t.max_rel,
        t.mean_abs
    );
    for (name, s) in &report.objects {
        println!(
            "  {name}: {} vertices, relative RMS {:.4}%, max {:.4}",
            s.count,
            100.0 * s.rel_rms,
            s.max_rel
        );
    }
    if let Some(b) = &report.blocks {
        let line = |what: &str, s: &BlockStats| {
            println!(
                "  {what}: {} blocks of {size}×{size}, relative RMS median {:.3}%, 90th {:.3}%, 99th {:.3}%, max {:.3}%",
                s.blocks,
                100.0 * s.median,
                100.0 * s.p90,
                100.0 * s.p99,
                100.0 * s.max,
                size = b.size
            )
        };
        line("blocks", &b.all);
        line("at shadow outlines", &b.outline);
    }
}

/// Runs `viscut compare`.
pub fn run(a: Args) -> Result<()> {
    let report = if ext(&a.result) == "vcol" {
        if a.blocks.is_some() {
            bail!(
                "--blocks compares images; {} holds vertex colours",
                a.result.display()
            );
        }
        compare_vertices(&a)?
    } else {
        compare_images(&a)?
    };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_text(&report);
    }
    Ok(())
}
