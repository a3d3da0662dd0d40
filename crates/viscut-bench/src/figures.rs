//! Figs. 8 and 9 of the paper, rendered by our engine, with the brute-force reference
//! beside each.
//!
//! - Fig. 8: the teapot scene with the right teapot translated through 4 positions.
//! - Fig. 9: the bunny diffuse only, Blinn-Phong α = 15 and α = 70.

use std::path::PathBuf;

use glam::Vec3;
use serde::Serialize;
use viscut_core::brdf::{BlinnPhong, Brdf, Lambert};
use viscut_render::RenderError;
use viscut_render::compare::{ErrorStats, error_stats};
use viscut_render::engine::Engine;
use viscut_render::image_io::write_image;
use viscut_scene::build::{build_engine, scene_camera};
use viscut_scene::reference::{ReferenceOptions, reference_colors};
use viscut_scene::scene::Scene;

use crate::engines::colors;
use crate::{BenchError, BenchOptions, BenchScene, load_scene};
use viscut_render::raster::{draw, draw_colors};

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

/// Where the figures go and how their references are traced.
struct Studio<'a> {
    /// The bench's options (the back end).
    opts: &'a BenchOptions,
    /// The figures' folder.
    dir: PathBuf,
}

impl Studio<'_> {
    /// Renders `e` from its scene's camera, with the reference beside it, as
    /// `<name>.png` and `<name>-reference.png`.
    fn shoot(
        &self,
        scene: &Scene,
        e: &mut Engine,
        name: &str,
        caption: String,
    ) -> Result<FigureImage, BenchError> {
        let (opts, dir) = (self.opts, &self.dir);
        let cam = scene_camera(scene, e);
        e.update(cam.position);
        let im = &scene.file.image;
        let ours = dir.join(format!("{name}.png"));
        write_image(&ours, &draw(e, &cam, im.size()), im.exposure, im.tonemap)
            .map_err(RenderError::from)?;
        let (r, _) = reference_colors(
            e,
            cam.position,
            &ReferenceOptions {
                backend: opts.backend,
                ray_offset: scene.precompute_params().ray_offset,
                progress: false,
            },
        )?;
        let reference = dir.join(format!("{name}-reference.png"));
        write_image(
            &reference,
            &draw_colors(e, &cam, &r, im.size()),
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
}

/// Fig. 8: the teapot scene with the right teapot translated through 4 positions.
fn fig8(c: &Studio, out: &mut Vec<FigureImage>) -> Result<(), BenchError> {
    let s = load_scene(BenchScene::Teapot, c.opts)?;
    let (mut e, _) = build_engine(&s, &c.opts.build_options())?;
    let start = Vec3::from(s.file.objects[1].translation);
    for k in 0..4 {
        let t = start + Vec3::new(-0.22 * k as f32, 0.0, 0.28 * k as f32);
        e.move_object(1, t);
        out.push(c.shoot(
            &s,
            &mut e,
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
    Ok(())
}

/// Fig. 9: the bunny diffuse only, Blinn-Phong α = 15 and α = 70.
fn fig9(c: &Studio, out: &mut Vec<FigureImage>) -> Result<(), BenchError> {
    let s = load_scene(BenchScene::Bunny, c.opts)?;
    let (mut e, _) = build_engine(&s, &c.opts.build_options())?;
    let base = e.objects()[0].brdf.diffuse();
    let blinn_phong = |exponent| {
        Brdf::BlinnPhong(BlinnPhong {
            diffuse: base,
            specular: [0.25; 3],
            exponent,
            ..Default::default()
        })
    };
    let looks = [
        (
            "fig9-a",
            "Fig. 9 (a): diffuse only".to_string(),
            Brdf::Lambert(Lambert { albedo: base }),
        ),
        (
            "fig9-b",
            "Fig. 9 (b): Blinn-Phong α = 15".to_string(),
            blinn_phong(15.0),
        ),
        (
            "fig9-c",
            "Fig. 9 (c): Blinn-Phong α = 70".to_string(),
            blinn_phong(70.0),
        ),
    ];
    for (name, caption, brdf) in looks {
        e.set_brdf(0, brdf);
        out.push(c.shoot(&s, &mut e, name, caption)?);
    }
    Ok(())
}

/// Renders Figs. 8 and 9 (and references) into `<out>/figures`.
pub fn write_figures(opts: &BenchOptions) -> Result<Vec<FigureImage>, BenchError> {
    let dir = opts.out.join("figures");
    std::fs::create_dir_all(&dir).map_err(|e| BenchError::Io(dir.clone(), e))?;
    let c = Studio { opts, dir };
    let mut out = Vec::new();
    if opts.scenes.contains(&BenchScene::Teapot) {
        fig8(&c, &mut out)?;
    }
    if opts.scenes.contains(&BenchScene::Bunny) {
        fig9(&c, &mut out)?;
    }
    Ok(out)
}
