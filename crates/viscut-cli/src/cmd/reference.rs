//! `viscut reference`: the brute-force reference of a scene (all N directions traced
//! from every vertex, no cuts), or with `--per-pixel` from the surface seen at every
//! supersample of the image.

use std::path::PathBuf;

use anyhow::Result;
use viscut_render::compare::VertexColors;
use viscut_render::image_io::write_image;
use viscut_render::raster::HdrImage;
use viscut_scene::reference::{Culling, ReferenceOptions, reference_colors, reference_image};
use viscut_trace::Backend;

use super::common::SceneArgs;
use viscut_render::raster::draw_colors;

/// Arguments of `viscut reference`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Output image (.png or .exr).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also write the vertex colours (.vcol).
    #[arg(long, value_name = "FILE", conflicts_with = "per_pixel")]
    pub vertex_colors: Option<PathBuf>,
    /// Trace every direction from the surface seen at each supersample of the image
    /// (the scene's `samples` per side; `--samples 1` traces pixel centres) instead of
    /// from the vertices: shadow outlines resolved per pixel, as a path tracer would.
    #[arg(long)]
    pub per_pixel: bool,
    /// With --per-pixel: also write a mask (.png), white where every supersample of a
    /// pixel shows a ground (for `viscut compare --blocks`).
    #[arg(long, value_name = "FILE", requires = "per_pixel")]
    pub mask: Option<PathBuf>,
}

/// Runs `viscut reference`.
pub fn run(a: Args) -> Result<()> {
    let outputs = [Some(&a.output), a.vertex_colors.as_ref(), a.mask.as_ref()];
    super::common::check_outputs(outputs.into_iter().flatten().map(|p| p.as_path()))?;
    let b = a.scene.build()?;
    let backend = a.scene.backend.unwrap_or_else(Backend::best);
    let opts = ReferenceOptions {
        backend,
        ray_offset: b.scene.precompute_params().ray_offset,
        progress: !a.scene.quiet,
    };
    let im = &b.scene.file.image;
    if a.per_pixel {
        return per_pixel(&a, &b, &opts);
    }
    let (colors, rep) = reference_colors(&b.engine, b.camera.position, &opts)?;
    let img = draw_colors(&b.engine, &b.camera, &colors, im.size());
    write_image(&a.output, &img, im.exposure, im.tonemap)?;
    if let Some(p) = &a.vertex_colors {
        VertexColors {
            objects: b
                .engine
                .objects()
                .iter()
                .zip(&colors)
                .map(|(o, c)| (o.name.clone(), c.clone()))
                .collect(),
        }
        .write(p)?;
    }
    if !a.scene.quiet {
        println!(
            "{}: reference of {} vertices, {}",
            a.output.display(),
            b.engine.vertex_count(),
            rep.summary()
        );
    }
    Ok(())
}

/// `--per-pixel`: the image traced at every supersample, and its ground mask.
fn per_pixel(a: &Args, b: &super::common::Built, opts: &ReferenceOptions) -> Result<()> {
    let im = &b.scene.file.image;
    let e = &b.engine;
    let r = reference_image(
        e,
        (&b.camera, im.size()),
        opts,
        (e.tree(), e.light()),
        Culling::Spheres,
    )?;
    write_image(&a.output, &r.image, im.exposure, im.tonemap)?;
    if let Some(m) = &a.mask {
        let ground = |i: usize| e.objects()[i].is_ground();
        let mask = r.surfaces.pixel_mask(ground);
        let mut img = HdrImage::new(r.image.width, r.image.height);
        for (p, &on) in img.pixels.iter_mut().zip(&mask) {
            *p = [if on { 1.0 } else { 0.0 }; 3];
        }
        write_image(m, &img, 0.0, viscut_render::image_io::Tonemap::Clamp)?;
    }
    if !a.scene.quiet {
        let (w, h) = (r.surfaces.width, r.surfaces.height);
        println!(
            "{}: per-pixel reference of {w} × {h} samples, {}",
            a.output.display(),
            r.report.summary()
        );
    }
    Ok(())
}
