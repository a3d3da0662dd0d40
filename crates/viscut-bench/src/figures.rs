//! Figs. 8 and 9 of the paper, rendered by our engine, with the brute-force reference
//! beside each.
//!
//! - Fig. 8: the teapot scene with the right teapot translated through 4 positions.
//! - Fig. 9: the bunny diffuse only, Blinn-Phong α = 15 and α = 70.

use std::path::{Path, PathBuf};

use glam::Vec3;
use serde::Serialize;
use viscut_core::brdf::{BlinnPhong, Brdf, Lambert};
use viscut_render::RenderError;
use viscut_render::compare::{ErrorStats, error_stats};
use viscut_render::engine::{Engine, MergeMethod};
use viscut_render::image_io::write_image;
use viscut_scene::build::{BuildOptions, build_engine, scene_camera};
use viscut_scene::reference::reference_colors;
use viscut_scene::scene::Scene;

use crate::{BenchError, BenchOptions, BenchScene, colors, load_scene};

/// One image of a figure.
#[derive(Clone, Debug, Serialize)]
pub struct FigureImage {
    /// Our image.
    pub ours: PathBuf,
    /// The reference's.
    pub reference: PathBuf,
    /// What it shows.
    pub caption: String,
    /// Vertex error against the reference.
    pub error: ErrorStats,
}

fn shoot(
    scene: &Scene,
    e: &mut Engine,
    opts: &BenchOptions,
    dir: &Path,
    name: &str,
    caption: String,
) -> Result<FigureImage, BenchError> {
    let cam = scene_camera(scene, e);
    e.update(cam.position);
    let im = &scene.file.image;
    let ours = dir.join(format!("{name}.png"));
    write_image(
        &ours,
        &e.draw(&cam, im.width, im.height, im.samples),
        im.exposure,
        im.tonemap,
    )
    .map_err(RenderError::from)?;
    let (r, _) = reference_colors(
        e,
        cam.position,
        opts.backend,
        scene.precompute_params().ray_offset,
        false,
    )?;
    let reference = dir.join(format!("{name}-reference.png"));
    write_image(
        &reference,
        &e.draw_colors(&cam, &r, im.width, im.height, im.samples),
        im.exposure,
        im.tonemap,
    )
    .map_err(RenderError::from)?;
    let mine = colors(e);
    let theirs: Vec<Vec3> = r.into_iter().flatten().collect();
    Ok(FigureImage {
        ours,
        reference,
        caption,
        error: error_stats(&mine, &theirs),
    })
}

/// Renders Figs. 8 and 9 (and references) into `<out>/figures`.
pub fn write_figures(opts: &BenchOptions) -> Result<Vec<FigureImage>, BenchError> {
    let dir = opts.out.join("figures");
    std::fs::create_dir_all(&dir).map_err(|e| BenchError::Io(dir.clone(), e))?;
    let build = BuildOptions {
        backend: opts.backend,
        progress: opts.progress,
        method: MergeMethod::Counter,
        force: false,
    };
    let mut out = Vec::new();
    if opts.scenes.contains(&BenchScene::Teapot) {
        let s = load_scene(BenchScene::Teapot, opts)?;
        let (mut e, _) = build_engine(&s, &build)?;
        let start = Vec3::from(s.file.objects[1].translation);
        for k in 0..4 {
            let t = start + Vec3::new(-0.22 * k as f32, 0.0, 0.28 * k as f32);
            e.move_object(1, t);
            out.push(shoot(
                &s,
                &mut e,
                opts,
                &dir,
                &format!("fig8-{}", k + 1),
                format!(
                    "Fig. 8 ({}): right teapot at ({:.2}, {:.2}, {:.2})",
                    k + 1,
                    t.x,
                    t.y,
                    t.z
                ),
            )?);
        }
    }
    if opts.scenes.contains(&BenchScene::Bunny) {
        let s = load_scene(BenchScene::Bunny, opts)?;
        let (mut e, _) = build_engine(&s, &build)?;
        let base = e.objects()[0].brdf.diffuse();
        let looks = [
            (
                "fig9-a",
                "Fig. 9 (a): diffuse only".to_string(),
                Brdf::Lambert(Lambert { albedo: base }),
            ),
            (
                "fig9-b",
                "Fig. 9 (b): Blinn-Phong α = 15".to_string(),
                Brdf::BlinnPhong(BlinnPhong {
                    diffuse: base,
                    specular: [0.25; 3],
                    exponent: 15.0,
                }),
            ),
            (
                "fig9-c",
                "Fig. 9 (c): Blinn-Phong α = 70".to_string(),
                Brdf::BlinnPhong(BlinnPhong {
                    diffuse: base,
                    specular: [0.25; 3],
                    exponent: 70.0,
                }),
            ),
        ];
        for (name, caption, brdf) in looks {
            e.set_brdf(0, brdf);
            out.push(shoot(&s, &mut e, opts, &dir, name, caption)?);
        }
    }
    Ok(out)
}
