//! From a scene to an engine: meshes made ready, data files found or precomputed,
//! the environment loaded and projected.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use glam::Vec3;
use viscut_core::format::DataFile;
use viscut_core::light::EnvProjector;
use viscut_core::occluder::PlanarOccluder;
use viscut_core::tree::{DirectionTree, build_direction_tree};
use viscut_mesh::{LoadOptions, Mesh, NormalMode, Weld, load, primitives};
use viscut_precompute::{
    PrecomputeParams, PrecomputeReport, Precomputer, find_vcf_donor, source_hash, vcf_hash,
};
use viscut_trace::Backend;

use crate::RenderError;
use crate::camera::Camera;
use crate::engine::{Engine, Environment, MergeMethod, Object, ObjectKind};
use crate::envmap::load_envmap;
use crate::scene::{Primitive, Scene};

/// Default ground size and grid (the paper's bunny scene: a 65 × 65 ground grid).
pub const GROUND_SIZE: f32 = 6.0;
/// Default ground grid vertices per side.
pub const GROUND_RESOLUTION: u32 = 65;

/// How a scene is turned into an engine.
#[derive(Clone, Debug)]
pub struct BuildOptions {
    /// Ray tracing back end for precomputation.
    pub backend: Backend,
    /// Progress bars on standard error.
    pub progress: bool,
    /// The merge traversal (its coding decides which data files are used).
    pub method: MergeMethod,
    /// Recompute data even when a current file exists.
    pub force: bool,
}

impl Default for BuildOptions {
    fn default() -> Self {
        Self {
            backend: Backend::best(),
            progress: false,
            method: MergeMethod::Counter,
            force: false,
        }
    }
}

/// What building did.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct BuildReport {
    /// Data files used, with whether each was computed now.
    pub data_files: Vec<(PathBuf, bool)>,
    /// Precomputation reports of the files computed now.
    pub precomputed: Vec<PrecomputeReport>,
    /// Seconds spent building the direction tree.
    pub tree_seconds: f64,
    /// Seconds spent loading and projecting the environment.
    pub env_seconds: f64,
    /// Warnings (mesh repairs, map repairs).
    pub warnings: Vec<String>,
}

/// A mesh object made ready: geometry in its frame, ready to precompute.
pub struct PreparedMesh {
    /// The geometry.
    pub mesh: Mesh,
    /// The data file for it.
    pub data_path: PathBuf,
}

/// Makes the geometry of object `i` of the scene.
pub fn object_mesh(
    scene: &Scene,
    i: usize,
    warnings: &mut Vec<String>,
) -> Result<Mesh, RenderError> {
    let o = &scene.file.objects[i];
    let mut mesh = match (&o.mesh, o.primitive) {
        (Some(path), _) => {
            let path = scene.resolve(path);
            let opts = LoadOptions {
                weld: o.weld.map_or(Weld::Off, Weld::Tolerance),
                normals: o
                    .normals
                    .as_deref()
                    .map(|n| n.parse::<NormalMode>().map_err(RenderError::Other))
                    .transpose()?
                    .unwrap_or_default(),
            };
            let l = load(&path, &opts)?;
            warnings.extend(
                l.warnings
                    .into_iter()
                    .map(|w| format!("{}: {w}", path.display())),
            );
            l.mesh
        }
        (None, Some(Primitive::Teapot)) => primitives::teapot(o.resolution.unwrap_or(8)),
        (None, Some(Primitive::Sphere)) => {
            let r = o.size.unwrap_or(1.0) / 2.0;
            let mut s = primitives::icosphere(r, o.resolution.unwrap_or(4));
            for p in &mut s.positions {
                p.y += r;
            }
            s
        }
        (None, Some(Primitive::Ground)) => primitives::ground(
            o.size.unwrap_or(GROUND_SIZE),
            o.resolution.unwrap_or(GROUND_RESOLUTION),
        ),
        (None, None) => unreachable!("scenes are checked"),
    };
    if let Some(f) = o.fit
        && o.primitive != Some(Primitive::Ground)
    {
        mesh.fit(f);
    }
    Ok(mesh)
}

fn sanitise(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The data file path of a mesh in a cache folder.
pub fn data_path(cache: &Path, name: &str, mesh: &Mesh, params: &PrecomputeParams) -> PathBuf {
    let h = source_hash(mesh, params);
    let hex: String = h[..8].iter().map(|b| format!("{b:02x}")).collect();
    cache.join(format!(
        "{}-{hex}-{}.vcut",
        sanitise(name),
        params.coding.name()
    ))
}

/// Builds the direction tree of a scene's parameters.
pub fn scene_tree(params: &PrecomputeParams) -> Result<DirectionTree, RenderError> {
    Ok(build_direction_tree(&params.directions, params.ordering)?)
}

/// Loads the scene's environment.
pub fn scene_environment(
    scene: &Scene,
    tree: &DirectionTree,
    warnings: &mut Vec<String>,
) -> Result<Environment, RenderError> {
    let spec = &scene.file.environment;
    let (map, name) = match &spec.map {
        Some(m) => {
            let path = scene.resolve(m);
            let l = load_envmap(&path)?;
            warnings.extend(
                l.warnings
                    .iter()
                    .map(|w| format!("{}: {w}", path.display())),
            );
            (l.map, path.display().to_string())
        }
        None => (spec.sky.render()?, "built-in sky".to_string()),
    };
    let projector = EnvProjector::new(
        tree,
        map.width(),
        map.height(),
        EnvProjector::DEFAULT_SUBSAMPLES,
    )?;
    Ok(Environment {
        map: Arc::new(map),
        projector: Arc::new(projector),
        rotation: spec.rotation.to_radians(),
        intensity: spec.intensity,
        background: spec.background,
        name,
    })
}

/// Builds an engine for the scene, precomputing data that is missing or stale.
pub fn build_engine(
    scene: &Scene,
    opts: &BuildOptions,
) -> Result<(Engine, BuildReport), RenderError> {
    let mut report = BuildReport::default();
    let mut params = scene.precompute_params();
    params.coding = opts.method.coding();
    params
        .validate()
        .map_err(|e| RenderError::Other(e.to_string()))?;
    let t = Instant::now();
    let tree = Arc::new(scene_tree(&params)?);
    report.tree_seconds = t.elapsed().as_secs_f64();
    let cache = scene.cache_dir();
    let mut files: HashMap<PathBuf, Arc<DataFile>> = HashMap::new();
    let mut objects = Vec::new();
    for i in 0..scene.file.objects.len() {
        let spec = &scene.file.objects[i];
        let name = scene.object_name(i);
        let mesh = object_mesh(scene, i, &mut report.warnings)?;
        let kind = if spec.primitive == Some(Primitive::Ground) {
            let (lo, hi) = mesh.bounds();
            ObjectKind::Ground {
                occluder: PlanarOccluder::ground(
                    0.0,
                    (lo.x + hi.x) / 2.0,
                    (lo.z + hi.z) / 2.0,
                    (hi.x - lo.x) / 2.0,
                    (hi.z - lo.z) / 2.0,
                ),
            }
        } else {
            // Named after the source, not the object: instances of one mesh share a file.
            let source = match (&spec.mesh, spec.primitive) {
                (Some(m), _) => m
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| name.clone()),
                (None, Some(p)) => format!("{p:?}").to_lowercase(),
                (None, None) => name.clone(),
            };
            // An object over a ground keeps a ground field on its plane (the first
            // ground whose plane cuts the object's field; grounds lie at y = 0 of
            // their frame).
            let field = viscut_precompute::run::field_geometry(&mesh, &params)?;
            let mut params = params.clone();
            params.ground_height = scene
                .file
                .objects
                .iter()
                .filter(|g| g.primitive == Some(Primitive::Ground))
                .map(|g| g.translation[1] - spec.translation[1])
                .find(|h| (h - field.centre().y).abs() < field.range());
            let params = &params;
            let path = data_path(&cache, &source, &mesh, params);
            let data = match files.get(&path) {
                Some(d) => d.clone(),
                None => {
                    let hash = source_hash(&mesh, params);
                    let current = !opts.force && DataFile::open(&path, Some(&hash)).is_ok();
                    if !current {
                        std::fs::create_dir_all(&cache).map_err(|e| RenderError::Io {
                            path: cache.clone(),
                            source: e,
                        })?;
                        if opts.progress {
                            eprintln!(
                                "precomputing {name} ({} vertices) into {}",
                                mesh.positions.len(),
                                path.display()
                            );
                        }
                        let donor = if opts.force {
                            None
                        } else {
                            find_vcf_donor(&cache, &vcf_hash(&mesh, params), &path)
                        };
                        let mut job = Precomputer::new(&mesh, params);
                        job.backend = opts.backend;
                        job.progress = opts.progress;
                        job.tree = Some(&tree);
                        job.vcf_donor = donor.as_ref();
                        if let (Some(d), true) = (&donor, opts.progress) {
                            eprintln!("  taking the VCF cuts over from {}", d.path().display());
                        }
                        report.precomputed.push(job.run(&path)?);
                    }
                    report.data_files.push((path.clone(), !current));
                    let d = Arc::new(DataFile::open(&path, Some(&hash))?);
                    files.insert(path.clone(), d.clone());
                    d
                }
            };
            let field = data
                .params()
                .field
                .as_ref()
                .expect("mesh data has a field")
                .geometry()?;
            let ground = data
                .params()
                .ground
                .as_ref()
                .map(|g| g.geometry(&field))
                .transpose()?;
            ObjectKind::Mesh {
                data,
                field,
                ground,
            }
        };
        objects.push(Object {
            name,
            mesh: Arc::new(mesh),
            translation: Vec3::from(spec.translation),
            brdf: spec.material.clone(),
            kind,
        });
    }
    let t = Instant::now();
    let env = scene_environment(scene, &tree, &mut report.warnings)?;
    report.env_seconds = t.elapsed().as_secs_f64();
    let engine = Engine::new(
        tree,
        objects,
        env,
        opts.method,
        params.svc,
        params.svc_function,
    )?;
    Ok((engine, report))
}

/// The scene's camera (framing the objects where the file does not say).
pub fn scene_camera(scene: &Scene, engine: &Engine) -> Camera {
    let c = &scene.file.camera;
    let (centre, radius) = engine.bounds();
    let fov = c.fov.to_radians();
    let framed = Camera::framing(centre, radius, fov);
    Camera {
        position: c.position.map(Vec3::from).unwrap_or(framed.position),
        target: c.target.map(Vec3::from).unwrap_or(centre),
        up: Vec3::from(c.up),
        fov_y: fov,
    }
}
