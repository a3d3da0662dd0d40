//! `viscut reference`: the brute-force reference of a scene (all N directions traced
//! from every vertex, no cuts).

use std::path::PathBuf;

use anyhow::Result;
use viscut_render::compare::VertexColors;
use viscut_render::image_io::write_image;
use viscut_scene::reference::{ReferenceOptions, reference_colors};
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
    #[arg(long, value_name = "FILE")]
    pub vertex_colors: Option<PathBuf>,
}

/// Runs `viscut reference`.
pub fn run(a: Args) -> Result<()> {
    let b = a.scene.build()?;
    let backend = a.scene.backend.unwrap_or_else(Backend::best);
    let offset = b.scene.precompute_params().ray_offset;
    let (colors, rep) = reference_colors(
        &b.engine,
        b.camera.position,
        &ReferenceOptions {
            backend,
            ray_offset: offset,
            progress: !a.scene.quiet,
        },
    )?;
    let im = &b.scene.file.image;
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
            "{}: reference of {} vertices, {:.0} Mrays in {:.1} s ({:.1} Mrays/s, {})",
            a.output.display(),
            b.engine.vertex_count(),
            rep.rays as f64 / 1e6,
            rep.seconds,
            rep.rays as f64 / rep.seconds / 1e6,
            rep.backend
        );
    }
    Ok(())
}
