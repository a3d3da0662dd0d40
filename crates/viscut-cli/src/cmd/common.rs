//! What several commands share: loading a scene with command-line overrides and
//! building its engine, and the per-object heat-map colours of vertex errors.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use glam::Vec3;
use viscut_precompute::estimate::ResourceCheck;
use viscut_render::camera::Camera;
use viscut_render::compare::heat;
use viscut_render::engine::{ContactShading, Engine, MergeMethod, NodeDirections};
use viscut_scene::build::{BuildOptions, BuildReport, build_engine, scene_camera_checked};
use viscut_scene::folders::Folders;
use viscut_scene::gltf_import::{GroundChoice, scene_from_gltf};
use viscut_scene::overrides::PrecomputeOverrides;
use viscut_scene::rotation::RotationSpec;
use viscut_scene::scene::Scene;
use viscut_trace::Backend;

use super::edits::Edits;

/// The folders a scene file may lead into besides its own.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct AllowArgs {
    /// Let the scene's paths (meshes, map, cache) lead into DIR too; repeatable, and
    /// VISCUT_ALLOW adds a path list. Without it a scene reads and writes only inside
    /// its own folder.
    #[arg(long = "allow", value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
}

impl AllowArgs {
    /// The folders of `--allow` and `VISCUT_ALLOW`.
    pub fn folders(&self) -> Result<Folders> {
        Ok(Folders::allowing_with_env(&self.dirs)?)
    }
}

/// How a scene is read: a TOML scene file, or a glTF scene (`.gltf`, `.glb`).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct InputArgs {
    /// Light the scene with this environment map (.hdr or .exr; replaces the scene's).
    #[arg(long, value_name = "MAP")]
    pub env: Option<PathBuf>,
    /// Of a glTF scene: add no ground (by default its floor-like part becomes the
    /// ground, or one is put under it; docs/DESIGN.md, "glTF scenes").
    #[arg(long)]
    pub no_ground: bool,
}

impl InputArgs {
    /// Reads the scene at `path`, a TOML scene or a glTF file by its extension, and
    /// applies `--env`; a glTF file's warnings are printed.
    pub fn load(&self, path: &Path, folders: &Folders) -> Result<Scene> {
        let gltf = viscut_mesh::MeshFormat::of_path(path) == Some(viscut_mesh::MeshFormat::Gltf);
        let mut scene = if gltf {
            let ground = if self.no_ground {
                GroundChoice::None
            } else {
                GroundChoice::Auto
            };
            let (scene, warnings) = scene_from_gltf(path, ground, folders)?;
            for w in warnings {
                eprintln!("warning: {}: {w}", path.display());
            }
            scene
        } else {
            if self.no_ground {
                bail!(
                    "--no-ground is for glTF scenes; {} is a scene file",
                    path.display()
                );
            }
            Scene::load(path, folders)?
        };
        if let Some(m) = &self.env {
            if !m.is_file() {
                bail!("--env {}: no such file", m.display());
            }
            scene.file.environment.map =
                Some(std::path::absolute(m).with_context(|| format!("--env {}", m.display()))?);
        }
        Ok(scene)
    }
}

/// Options of every command that builds a scene.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct SceneArgs {
    /// The scene: a scene file (TOML) or a glTF scene (.gltf, .glb).
    pub scene: PathBuf,
    #[command(flatten)]
    pub allow: AllowArgs,
    #[command(flatten)]
    pub input: InputArgs,
    #[command(flatten)]
    pub edits: Edits,
    #[command(flatten)]
    pub params: PrecomputeOverrides,
    /// Ray tracing back end: bvh or embree (default: the fastest compiled in).
    #[arg(long)]
    pub backend: Option<Backend>,
    /// Merge traversal: counter (ours), literal (the paper's), overlap (the baseline [2]).
    #[arg(long)]
    pub method: Option<MergeMethod>,
    /// Node directions for shading: light-weighted (default) or mean (METHOD.md's).
    #[arg(long)]
    pub node_directions: Option<NodeDirections>,
    /// How ground vertices near contact read the objects' ground fields: outline
    /// (default: the brightest directions through the corners' signed distances to
    /// their outlines) or blend (the corners' bilinear blend, as elsewhere).
    #[arg(long)]
    pub contact_shading: Option<ContactShading>,
    /// Leave field sample points inside objects out of the interpolation (by default all
    /// 8 are interpolated, as the paper does).
    #[arg(long)]
    pub skip_inside_points: bool,
    /// Recompute data files even when current ones exist.
    #[arg(long)]
    pub force: bool,
    /// Precompute even when the estimated memory or disk exceeds what the machine has.
    #[arg(long)]
    pub no_resource_check: bool,
    /// Let ground-field lookups blend across the objects' footprints on the ground
    /// (docs/DESIGN.md, "The footprint"): as before the footprints, for comparison.
    #[arg(long)]
    pub no_footprints: bool,
    /// No progress output.
    #[arg(short, long)]
    pub quiet: bool,
}

/// A built scene.
pub struct Built {
    /// The scene with its edits.
    pub scene: Scene,
    /// The engine, merged and shaded for the camera.
    pub engine: Engine,
    /// The camera.
    pub camera: Camera,
    /// What building did.
    pub report: BuildReport,
    /// Seconds to build (precomputation included).
    pub build_seconds: f64,
}

impl SceneArgs {
    /// Loads the scene and applies the edits (moves excepted: [`SceneArgs::build_scene`]
    /// applies them to the engine) and overrides.
    pub fn load(&self) -> Result<Scene> {
        let mut scene = self.input.load(&self.scene, &self.allow.folders()?)?;
        self.edits.apply(&mut scene)?;
        let mut over = self.params.clone();
        if let Some(c) = &over.data_dir {
            // A cache given on the command line is relative to the working directory.
            over.data_dir = Some(
                std::path::absolute(c).with_context(|| format!("cache folder {}", c.display()))?,
            );
        }
        scene.file.precompute = scene.file.precompute.merged(&over);
        // Check the overrides as the scene's own values are checked.
        scene.precompute_params().validate()?;
        Ok(scene)
    }

    /// Loads and builds the scene, merging and shading once.
    pub fn build(&self) -> Result<Built> {
        let scene = self.load()?;
        self.build_scene(scene)
    }

    /// Builds a loaded scene.
    pub fn build_scene(&self, mut scene: Scene) -> Result<Built> {
        let t = Instant::now();
        let opts = BuildOptions {
            backend: self.backend.unwrap_or_else(Backend::best),
            progress: !self.quiet,
            method: self.method.unwrap_or_default(),
            force: self.force,
            resources: if self.no_resource_check {
                ResourceCheck::Off
            } else {
                ResourceCheck::Machine
            },
            footprints: !self.no_footprints,
        };
        let (mut engine, report) = build_engine(&scene, &opts)
            .with_context(|| format!("building {}", scene.path.display()))?;
        let build_seconds = t.elapsed().as_secs_f64();
        for w in &report.warnings {
            eprintln!("warning: {w}");
        }
        if let Some(d) = self.node_directions {
            engine.set_node_directions(d);
        }
        engine.set_skip_inside(self.skip_inside_points);
        if let Some(c) = self.contact_shading {
            engine.set_contact_shading(c);
        }
        // Moves after building: the data stays the one of the scene's own placement.
        for (i, t) in self.edits.moves(&scene)? {
            engine.move_object(i, t);
            scene.file.objects[i].translation = t.into();
        }
        for (i, q) in self.edits.turns(&scene)? {
            engine.turn_object(i, q)?;
            scene.file.objects[i].rotation = RotationSpec::from_quat(q);
        }
        let (camera, warnings) = scene_camera_checked(&scene, &engine);
        for w in &warnings {
            eprintln!("warning: {}: {w}", scene.path.display());
        }
        engine.update(camera.position);
        Ok(Built {
            scene,
            engine,
            camera,
            report,
            build_seconds,
        })
    }
}

/// Heat-map colours object by object: `errors` (every vertex of the scene, object after
/// object, as [`viscut_render::compare::relative_errors`] gives them) split back into
/// objects of `counts` vertices, each error over `scale` coloured by [`heat`].
pub fn heat_colors_per_object(
    errors: &[f32],
    counts: impl IntoIterator<Item = usize>,
    scale: f32,
) -> Vec<Vec<Vec3>> {
    let mut at = 0;
    counts
        .into_iter()
        .map(|n| {
            let c = errors[at..at + n].iter().map(|x| heat(x / scale)).collect();
            at += n;
            c
        })
        .collect()
}

/// Refuses, before any work, outputs that could not be written (not a regular file, or
/// no folder to hold them), so that a command never leaves some of its files written
/// and fails on the others.
pub fn check_outputs<'a>(paths: impl IntoIterator<Item = &'a Path>) -> Result<()> {
    for p in paths {
        viscut_core::atomic::check_output(p)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heat_colours_are_split_back_into_objects() {
        let errors = [0.0, 0.05, 0.1, 0.2, 0.0, 0.1];
        let c = heat_colors_per_object(&errors, [2, 3, 1], 0.1);
        let sizes: Vec<usize> = c.iter().map(Vec::len).collect();
        assert_eq!(sizes, [2, 3, 1]);
        assert_eq!(c[0], [heat(0.0), heat(0.05 / 0.1)]);
        assert_eq!(c[1], [heat(0.1 / 0.1), heat(0.2 / 0.1), heat(0.0)]);
        assert_eq!(c[2], [heat(1.0)]);
        assert!(heat_colors_per_object(&errors, [], 0.1).is_empty());
    }
}
