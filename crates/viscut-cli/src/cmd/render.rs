//! `viscut render`: render a scene to PNG or EXR, precomputing what is missing.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use viscut_render::compare::VertexColors;
use viscut_render::image_io::write_image;
use viscut_scene::bake::bake_glb;

use super::common::SceneArgs;
use viscut_render::engine::PointParallax;
use viscut_render::raster::{DetailReport, GroundDetail, draw_detailed};

/// Arguments of `viscut render`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Output image (.png tone-mapped sRGB, .exr linear).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also write the vertex colours (.vcol), for `viscut compare`.
    #[arg(long, value_name = "FILE")]
    pub vertex_colors: Option<PathBuf>,
    /// Also write the scene as glTF binary (.glb): every object in world coordinates
    /// with its vertices' lit, shadowed colours in COLOR_0 (linear, after exposure and
    /// tone mapping, as the PNG shows them) and an unlit material.
    #[arg(long, value_name = "FILE.glb")]
    pub bake: Option<PathBuf>,
    /// Ground pixels shaded per pixel from the fields: where a ground triangle's vertex
    /// colours differ (outlines, the default), nowhere (off: every pixel interpolates
    /// its triangle), or everywhere on the ground (all).
    #[arg(long, value_enum, default_value_t = DetailArg::Outlines)]
    pub ground_detail: DetailArg,
    /// With --ground-detail outlines: the luminance contrast between a triangle's
    /// vertices above which its pixels are shaded per pixel.
    #[arg(long, default_value_t = GroundDetail::DEFAULT_CONTRAST, allow_negative_numbers = true)]
    pub detail_contrast: f32,
    /// Shade the per-pixel ground points with the fields' bilinear blend alone, without
    /// the parallax correction of the brightest directions (docs/DESIGN.md, "Shadow
    /// outlines per pixel").
    #[arg(long)]
    pub no_parallax: bool,
    /// How the parallax correction takes a field corner's view to a ground point:
    /// through the point of the ray nearest the object's centre (centre), or by
    /// interpolating the corners' signed distances to the outline (outline).
    #[arg(long, value_enum, default_value_t = PivotArg::Centre, conflicts_with = "no_parallax")]
    pub parallax: PivotArg,
    /// Print timings as JSON.
    #[arg(long)]
    pub json: bool,
}

/// `--parallax`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PivotArg {
    /// Through the point of the ray nearest the object's centre.
    Centre,
    /// The corners' signed distances to the outline, interpolated.
    Outline,
}

/// `--ground-detail`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum DetailArg {
    /// Every ground pixel interpolates its triangle's vertex colours.
    Off,
    /// Pixels of triangles whose vertex colours differ by more than the contrast.
    Outlines,
    /// Every ground pixel.
    All,
}

impl Args {
    /// The ground detail asked for.
    fn ground_detail(&self) -> Result<GroundDetail> {
        Ok(match self.ground_detail {
            DetailArg::Off => GroundDetail::Off,
            DetailArg::All => GroundDetail::All,
            DetailArg::Outlines => {
                let c = self.detail_contrast;
                if !(c.is_finite() && c > 0.0) {
                    bail!("--detail-contrast must be a positive number, got {c}");
                }
                GroundDetail::Outlines { contrast: c }
            }
        })
    }
}

#[derive(serde::Serialize)]
struct Timings {
    build: f64,
    merge: f64,
    shade: f64,
    draw: f64,
    write: f64,
    vertices: usize,
    mean_cut_size: f64,
    ground_detail: DetailReport,
}

/// Runs `viscut render`.
pub fn run(a: Args) -> Result<()> {
    if let Some(p) = &a.bake
        && !p.extension().is_some_and(|x| x.eq_ignore_ascii_case("glb"))
    {
        bail!("--bake {}: the baked scene is written as .glb", p.display());
    }
    let detail = a.ground_detail()?;
    let outputs = [Some(&a.output), a.vertex_colors.as_ref(), a.bake.as_ref()];
    super::common::check_outputs(outputs.into_iter().flatten().map(|p| p.as_path()))?;
    let mut b = a.scene.build()?;
    let first = b.engine.last_times();
    let im = &b.scene.file.image;
    let t = Instant::now();
    let parallax = match (a.no_parallax, a.parallax) {
        (true, _) => PointParallax::Off,
        (false, PivotArg::Centre) => PointParallax::default(),
        (false, PivotArg::Outline) => PointParallax::outline(),
    };
    let (img, detailed) = draw_detailed(&mut b.engine, &b.camera, im.size(), detail, parallax)?;
    let draw = t.elapsed().as_secs_f64();
    let t = Instant::now();
    write_image(&a.output, &img, im.exposure, im.tonemap)?;
    if let Some(p) = &a.vertex_colors {
        vertex_colors(&b.engine).write(p)?;
    }
    if let Some(p) = &a.bake {
        let aspect = im.width as f32 / im.height as f32;
        let bytes = bake_glb(&b.engine, &b.camera, aspect, (im.exposure, im.tonemap))
            .map_err(|k| anyhow::anyhow!("{}: {k}", p.display()))?;
        viscut_core::atomic::write_atomic(p, &bytes)
            .with_context(|| format!("writing {}", p.display()))?;
    }
    let write = t.elapsed().as_secs_f64();
    let tm = Timings {
        build: b.build_seconds,
        merge: first.merge,
        shade: first.shade,
        draw,
        write,
        vertices: b.engine.vertex_count(),
        mean_cut_size: b.engine.mean_cut_size(),
        ground_detail: detailed,
    };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&tm)?);
    } else if !a.scene.quiet {
        println!(
            "{}: {} vertices, mean merged cut {:.0} nodes; build {:.2} s, merge {:.3} s, shade {:.3} s, draw {:.3} s",
            a.output.display(),
            tm.vertices,
            tm.mean_cut_size,
            tm.build,
            tm.merge,
            tm.shade,
            tm.draw
        );
        if detailed.points > 0 {
            println!(
                "  ground detail: {} of {} ground samples shaded per pixel in {:.3} s",
                detailed.points, detailed.ground_samples, detailed.seconds
            );
        }
    }
    Ok(())
}

/// The engine's vertex colours by object.
pub fn vertex_colors(e: &viscut_render::engine::Engine) -> VertexColors {
    VertexColors {
        objects: e
            .objects()
            .iter()
            .enumerate()
            .map(|(i, o)| (o.name.clone(), e.colors(i).to_vec()))
            .collect(),
    }
}
