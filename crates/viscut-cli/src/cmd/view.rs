//! `viscut view`: the interactive viewer; with `--screenshot`, one frame to a PNG.

use std::path::PathBuf;

use anyhow::{Result, anyhow, bail};
use viscut_scene::build::BuildOptions;
use viscut_trace::Backend;

use super::common::{AllowArgs, InputArgs};
use super::demo::demo_scene;

/// Arguments of `viscut view`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The scene: a scene file (TOML) or a glTF scene (.gltf, .glb); default the
    /// embedded demo scene.
    pub scene: Option<PathBuf>,
    #[command(flatten)]
    pub allow: AllowArgs,
    #[command(flatten)]
    pub input: InputArgs,
    /// Render one frame of the viewer, save it as PNG and exit.
    #[arg(long, value_name = "FILE")]
    pub screenshot: Option<PathBuf>,
    /// Lighter precomputation (N = 2^12, fields of 8 × 6 × 8 × 8, ground fields of 40 × 64), for a quick look.
    #[arg(long)]
    pub quick: bool,
    /// Folder for the demo scene's data (default viscut-demo).
    #[arg(long, default_value = "viscut-demo")]
    pub demo_dir: PathBuf,
    /// Ray tracing back end for precomputation.
    #[arg(long)]
    pub backend: Option<Backend>,
    /// Measure frames per second while a BRDF slider moves and the time from releasing
    /// a dragged object to its shadows updated; write them as JSON and exit.
    #[arg(long, value_name = "FILE")]
    pub measure: Option<PathBuf>,
    /// Window size in points, WIDTHxHEIGHT.
    #[arg(long, default_value = "1280x800")]
    pub size: String,
}

/// Runs `viscut view`.
pub fn run(a: Args) -> Result<()> {
    let mut scene = match &a.scene {
        Some(p) => a.input.load(p, &a.allow.folders()?)?,
        None => {
            std::fs::create_dir_all(&a.demo_dir)?;
            let s = demo_scene(&a.demo_dir)?;
            if a.input.env.is_some() {
                bail!("--env is for a scene given by path; the demo scene has its own lighting");
            }
            if a.input.no_ground {
                bail!("--no-ground is for glTF scenes");
            }
            s
        }
    };
    if a.quick {
        let p = &mut scene.file.precompute;
        p.log2_n = Some(12);
        p.spheres = Some(8);
        p.grid = Some(8);
        p.ground_rings = Some(32);
        p.ground_far_rings = Some(8);
        p.ground_sectors = Some(64);
    }
    let (w, h) = a
        .size
        .split_once('x')
        .ok_or_else(|| anyhow!("--size wants WIDTHxHEIGHT, got {:?}", a.size))?;
    let size = [w.trim().parse::<f32>()?, h.trim().parse::<f32>()?];
    let opts = viscut_view::ViewOptions {
        scene,
        scene_path: a.scene.clone(),
        build: BuildOptions {
            backend: a.backend.unwrap_or_else(Backend::best),
            progress: true,
            ..Default::default()
        },
        screenshot: a.screenshot.clone(),
        size,
        measure: a.measure.clone(),
    };
    if let Some(p) = viscut_view::run(opts).map_err(anyhow::Error::msg)? {
        println!(
            "{} saved to {}",
            if a.measure.is_some() {
                "measurement"
            } else {
                "screenshot"
            },
            p.display()
        );
    }
    Ok(())
}
