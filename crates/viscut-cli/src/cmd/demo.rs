//! `viscut demo`: the embedded default scene — the Newell teapot and a sphere on a
//! ground plane under the built-in sky — precomputed, rendered, edited (a move, a
//! material, the lighting), checked against the brute-force reference, with timings.
//! Needs no input file.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use glam::Vec3;
use viscut_core::brdf::ParamValue;
use viscut_render::compare::{error_stats, relative_errors};
use viscut_render::image_io::Tonemap;
use viscut_render::image_io::write_image;
use viscut_scene::reference::{ReferenceOptions, reference_colors};
use viscut_scene::scene::Scene;
use viscut_trace::Backend;

use super::common::{Built, SceneArgs, heat_colors_per_object};
use viscut_render::raster::{ImageSize, draw, draw_colors};

/// The embedded scene. Its precomputation is lighter than the paper's (N = 2^14, fields
/// of 24 spheres × 6 × 24 × 24, ground fields of 64 rings × 128 sectors) so that the whole demo takes about a minute and a half
/// on two cores without Embree.
pub const DEMO_SCENE: &str = r#"
[camera]
position = [2.4, 0.95, 2.6]
target = [0.05, 0.4, 0.05]
fov = 36

[image]
width = 960
height = 540
exposure = -0.5

[environment]
sky = { sun_elevation = 38.0, sun_azimuth = 35.0 }

[precompute]
log2_n = 14
spheres = 24
grid = 24
ground_rings = 48
ground_far_rings = 16
ground_sectors = 128

[[object]]
name = "teapot"
primitive = "teapot"
resolution = 8
fit = 1.0
translation = [-0.3, 0.0, -0.1]
material = { model = "blinn-phong", diffuse = [0.55, 0.26, 0.12], specular = [0.35, 0.3, 0.25], exponent = 40.0 }

[[object]]
name = "sphere"
primitive = "sphere"
size = 0.5
resolution = 4
translation = [0.55, 0.0, 0.45]
material = { model = "ggx", diffuse = [0.08, 0.18, 0.5], f0 = [0.04, 0.04, 0.04], roughness = 0.35 }

[[object]]
name = "ground"
primitive = "ground"
size = 4.0
resolution = 65
material = { model = "lambert", albedo = [0.55, 0.55, 0.52] }
"#;

/// Arguments of `viscut demo`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Folder for the images and the data cache.
    #[arg(short, long, default_value = "viscut-demo")]
    pub out: PathBuf,
    /// Ray tracing back end: bvh or embree (default: the fastest compiled in).
    #[arg(long)]
    pub backend: Option<Backend>,
    /// Write the embedded scene file there too, for `viscut render` or `viscut view`.
    #[arg(long)]
    pub write_scene: bool,
    /// No progress output.
    #[arg(short, long)]
    pub quiet: bool,
}

/// The embedded scene with its cache in `out`.
pub fn demo_scene(out: &std::path::Path) -> Result<Scene> {
    let mut s = Scene::parse(
        DEMO_SCENE,
        std::path::Path::new("<demo>"),
        out,
        &viscut_scene::folders::Folders::none(),
    )?;
    s.file.precompute.data_dir = Some(std::path::absolute(out.join("cache"))?);
    Ok(s)
}

/// Prints a line unless quiet.
struct Say {
    /// No output.
    quiet: bool,
}

impl Say {
    /// Prints `s` unless quiet.
    fn line(&self, s: String) {
        if !self.quiet {
            println!("{s}");
        }
    }
}

/// The scene, its precomputation and the first merge and shade.
fn say_build(say: &Say, b: &Built, build: f64, backend: Backend) {
    let first = b.engine.last_times();
    say.line(format!(
        "demo: {} objects, {} vertices, N = {} directions, back end {}",
        b.engine.objects().len(),
        b.engine.vertex_count(),
        b.engine.tree().leaf_count(),
        backend.name()
    ));
    for r in &b.report.precomputed {
        say.line(format!(
            "  precomputed {} vertices + {} field points + {} ground-field points in {:.1} s (SVC {:.1} s, VCF {:.1} s, ground field {:.1} s)",
            r.vertices,
            r.points,
            r.ground_points,
            r.total_seconds,
            r.svc_seconds,
            r.vcf_seconds,
            r.ground_seconds
        ));
    }
    say.line(format!(
        "  build {build:.1} s; first merge {:.3} s, shade {:.3} s; mean merged cut {:.0} nodes",
        first.merge,
        first.shade,
        b.engine.mean_cut_size()
    ));
}

/// Draws the starting state into demo.png (timed).
fn draw_start(say: &Say, b: &Built, out: &Path) -> Result<()> {
    let im = &b.scene.file.image;
    let t = Instant::now();
    let img = draw(&b.engine, &b.camera, im.size());
    let draw = t.elapsed().as_secs_f64();
    write_image(&out.join("demo.png"), &img, im.exposure, im.tonemap)?;
    say.line(format!(
        "  draw {draw:.3} s → {}",
        out.join("demo.png").display()
    ));
    Ok(())
}

/// The reference, then the errors: demo-reference.png and the heat map demo-error.png.
fn check_reference(say: &Say, b: &Built, backend: Backend, out: &Path) -> Result<()> {
    let im = &b.scene.file.image;
    let offset = b.scene.precompute_params().ray_offset;
    let (ref_colors, rep) = reference_colors(
        &b.engine,
        b.camera.position,
        &ReferenceOptions {
            backend,
            ray_offset: offset,
            progress: false,
        },
    )?;
    let ours: Vec<Vec3> = b.engine.all_colors().iter().flatten().copied().collect();
    let theirs: Vec<Vec3> = ref_colors.iter().flatten().copied().collect();
    let err = error_stats(&ours, &theirs);
    let ref_img = draw_colors(&b.engine, &b.camera, &ref_colors, im.size());
    write_image(
        &out.join("demo-reference.png"),
        &ref_img,
        im.exposure,
        im.tonemap,
    )?;
    let e = relative_errors(&ours, &theirs);
    let counts = b.engine.objects().iter().map(|o| o.mesh.positions.len());
    let heat_colors = heat_colors_per_object(&e, counts, 0.1);
    let heat_img = draw_colors(
        &b.engine,
        &b.camera,
        &heat_colors,
        ImageSize {
            samples: 1,
            ..im.size()
        },
    );
    write_image(&out.join("demo-error.png"), &heat_img, 0.0, Tonemap::Clamp)?;
    say.line(format!(
        "  reference: {:.0} Mrays in {:.1} s; error against it: relative RMS {:.2}%, max {:.3} × RMS",
        rep.rays as f64 / 1e6,
        rep.seconds,
        100.0 * err.rel_rms,
        err.max_rel
    ));
    Ok(())
}

/// Interactive edits, as a designer makes them: a material, the lighting, four moves of
/// the sphere; then demo-edited.png.
fn edit(say: &Say, b: &mut Built, out: &Path) -> Result<()> {
    let eye = b.camera.position;
    let mut brdf = b.engine.objects()[0].brdf.clone();
    brdf.set("exponent", ParamValue::Scalar(120.0))?;
    b.engine.set_brdf(0, brdf);
    let t = b.engine.update(eye);
    say.line(format!(
        "  BRDF edit (teapot exponent 40 → 120): shade {:.3} s",
        t.shade
    ));
    b.engine.set_rotation(60f32.to_radians())?;
    let t = b.engine.update(eye);
    say.line(format!(
        "  lighting rotation by 60°: light tree {:.3} s, shade {:.3} s",
        t.light, t.shade
    ));
    let start = b.engine.objects()[1].translation;
    for k in 1..=4 {
        b.engine
            .move_object(1, start + Vec3::new(-0.12 * k as f32, 0.0, 0.05 * k as f32));
        let t = b.engine.update(eye);
        say.line(format!(
            "  move {k} of the sphere: {} vertices merged in {:.3} s, shaded in {:.3} s",
            t.merged, t.merge, t.shade
        ));
    }
    let im = &b.scene.file.image;
    let img = draw(&b.engine, &b.camera, im.size());
    write_image(&out.join("demo-edited.png"), &img, im.exposure, im.tonemap)?;
    Ok(())
}

/// Runs `viscut demo`.
pub fn run(a: Args) -> Result<()> {
    let t_all = Instant::now();
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let scene = demo_scene(&a.out)?;
    if a.write_scene {
        let p = a.out.join("demo.toml");
        viscut_core::atomic::write_atomic(&p, scene.to_toml().as_bytes())
            .with_context(|| format!("writing {}", p.display()))?;
    }
    let args = SceneArgs {
        quiet: a.quiet,
        backend: a.backend,
        ..Default::default()
    };
    let backend = a.backend.unwrap_or_else(Backend::best);
    let t = Instant::now();
    let mut b = args.build_scene(scene)?;
    let build = t.elapsed().as_secs_f64();
    let say = Say { quiet: a.quiet };
    say_build(&say, &b, build, backend);
    draw_start(&say, &b, &a.out)?;
    check_reference(&say, &b, backend, &a.out)?;
    edit(&say, &mut b, &a.out)?;
    say.line(format!(
        "done in {:.1} s; images in {}",
        t_all.elapsed().as_secs_f64(),
        a.out.display()
    ));
    Ok(())
}
