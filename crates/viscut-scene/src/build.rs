//! From a scene to an engine: meshes made ready, data files found or precomputed
//! ([`crate::data_files`]), the environment loaded and projected onto the light tree
//! (`../shared/design/METHOD.md`, "Light tree"), the camera framed.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use glam::Vec3;
use viscut_core::field::Footprint;
use viscut_core::light::EnvProjector;
use viscut_core::occluder::PlanarOccluder;
use viscut_core::tree::{DirectionTree, build_direction_tree};
use viscut_mesh::{LoadOptions, Mesh, Weld, load, primitives};
use viscut_precompute::{PrecomputeParams, PrecomputeReport};
use viscut_render::RenderError;
use viscut_render::camera::Camera;
use viscut_render::engine::{Engine, Environment, GroundSvcParams, Object, ObjectKind};
use viscut_render::envmap::load_envmap;

use crate::BuildError;
pub use crate::data_files::BuildOptions;
use crate::data_files::{DataFiles, DataRequest};
use crate::object::{
    GROUND_RESOLUTION, GROUND_SIZE, GroundOcclusion, ObjectSpec, PrimitiveSpec, SPHERE_DIAMETER,
    SPHERE_SUBDIVISIONS, TEAPOT_SEGMENTS,
};
use crate::scene::Scene;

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
) -> Result<Mesh, BuildError> {
    Ok(object_geometry(scene, i, warnings)?.0)
}

/// The geometry of object `i` of the scene and its per-vertex albedo, if its file has
/// one and the object uses it (`file_albedo`).
pub fn object_geometry(
    scene: &Scene,
    i: usize,
    warnings: &mut Vec<String>,
) -> Result<(Mesh, Option<Vec<Vec3>>), BuildError> {
    let o = &scene.file.objects[i];
    Ok(match (&o.mesh, &o.primitive) {
        // A mesh file is fitted while it loads, in double precision.
        (Some(path), _) => {
            let (mesh, albedo) = mesh_file(&scene.resolve(path), o, warnings)?;
            (mesh, albedo.filter(|_| o.file_albedo))
        }
        (None, Some(p)) => {
            let mut mesh = primitive_mesh(p);
            if let Some(f) = o.fit
                && !o.is_ground()
            {
                mesh.fit(f);
            }
            let albedo = match &o.albedo_from {
                Some(a) => albedo_from(scene, o, &mesh, a, warnings)?,
                None => None,
            };
            (mesh, albedo)
        }
        (None, None) => unreachable!("scenes are checked"),
    })
}

/// A ground's albedo carried from another mesh seen from above
/// ([`viscut_mesh::transfer`]).
fn albedo_from(
    scene: &Scene,
    o: &ObjectSpec,
    mesh: &Mesh,
    a: &crate::object::AlbedoSource,
    warnings: &mut Vec<String>,
) -> Result<Option<Vec<Vec3>>, BuildError> {
    let path = scene.resolve(&a.mesh);
    let opts = LoadOptions {
        gltf_node: a.node,
        ..LoadOptions::default()
    };
    let l = load(&path, &opts)?;
    let Some(values) = l.albedo else {
        warnings.push(format!(
            "{}: has no per-vertex albedo to give the ground {}",
            path.display(),
            o.name.as_deref().unwrap_or("ground")
        ));
        return Ok(None);
    };
    let at = Vec3::from(o.translation);
    let turn = o.rotation.map_or(glam::Quat::IDENTITY, |r| r.to_quat());
    let points: Vec<Vec3> = mesh.positions.iter().map(|p| turn * *p + at).collect();
    Ok(Some(viscut_mesh::transfer::sample_from_above(
        &l.mesh.positions,
        &l.mesh.triangles,
        &values,
        Vec3::from(a.translation),
        &points,
    )))
}

/// Loads a mesh file with the object's weld, normals and glTF node; its warnings name
/// the file.
fn mesh_file(
    path: &Path,
    o: &ObjectSpec,
    warnings: &mut Vec<String>,
) -> Result<(Mesh, Option<Vec<Vec3>>), BuildError> {
    let opts = LoadOptions {
        weld: o.weld.map_or(Weld::Off, Weld::Tolerance),
        normals: o.normals.unwrap_or_default(),
        fit: o.fit.map(f64::from),
        gltf_node: o.node,
        ..LoadOptions::default()
    };
    let l = load(path, &opts)?;
    warnings.extend(
        l.warnings
            .into_iter()
            .map(|w| format!("{}: {w}", path.display())),
    );
    Ok((l.mesh, l.albedo))
}

/// The mesh of a built-in shape (a sphere stands on y = 0).
fn primitive_mesh(p: &PrimitiveSpec) -> Mesh {
    match p {
        PrimitiveSpec::Teapot(t) => primitives::teapot(t.segments.unwrap_or(TEAPOT_SEGMENTS)),
        PrimitiveSpec::Sphere(s) => {
            let r = s.diameter.unwrap_or(SPHERE_DIAMETER) / 2.0;
            let mut m = primitives::icosphere(r, s.subdivisions.unwrap_or(SPHERE_SUBDIVISIONS));
            for p in &mut m.positions {
                p.y += r;
            }
            m
        }
        PrimitiveSpec::Ground(g) => primitives::ground(
            g.size.unwrap_or(GROUND_SIZE),
            g.resolution.unwrap_or(GROUND_RESOLUTION),
        ),
    }
}

/// Builds the direction tree of a scene's parameters.
pub fn scene_tree(params: &PrecomputeParams) -> Result<DirectionTree, BuildError> {
    Ok(build_direction_tree(&params.directions, params.ordering)?)
}

/// Loads the scene's environment.
pub fn scene_environment(
    scene: &Scene,
    tree: &DirectionTree,
    warnings: &mut Vec<String>,
) -> Result<Environment, BuildError> {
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
) -> Result<(Engine, BuildReport), BuildError> {
    let mut report = BuildReport::default();
    let mut params = scene.precompute_params();
    params.coding = opts.method.coding();
    params
        .validate()
        .map_err(|e| RenderError::Other(e.to_string()))?;
    let t = Instant::now();
    let tree = Arc::new(scene_tree(&params)?);
    report.tree_seconds = t.elapsed().as_secs_f64();
    let mut build = ObjectBuild {
        scene,
        params: &params,
        data: DataFiles::new(scene.data_dir(), opts, &tree),
        warnings: &mut report.warnings,
    };
    let objects = (0..scene.file.objects.len())
        .map(|i| build.object(i))
        .collect::<Result<Vec<_>, _>>()?;
    report.data_files = std::mem::take(&mut build.data.used);
    report.precomputed = std::mem::take(&mut build.data.precomputed);
    let t = Instant::now();
    let env = scene_environment(scene, &tree, &mut report.warnings)?;
    report.env_seconds = t.elapsed().as_secs_f64();
    let ground = GroundSvcParams {
        select: params.svc,
        function: params.svc_function,
    };
    let engine = Engine::with_ground_svc(tree, objects, env, opts.method, ground)?;
    Ok((engine, report))
}

/// Making the engine's objects of a scene, one by one.
struct ObjectBuild<'a> {
    scene: &'a Scene,
    params: &'a PrecomputeParams,
    data: DataFiles<'a>,
    warnings: &'a mut Vec<String>,
}

impl ObjectBuild<'_> {
    /// Object `i`: its geometry, and its ground occluder or its data and fields.
    fn object(&mut self, i: usize) -> Result<Object, BuildError> {
        let spec = &self.scene.file.objects[i];
        let name = self.scene.object_name(i);
        let (mesh, albedo) = object_geometry(self.scene, i, self.warnings)?;
        let kind = if let Some(PrimitiveSpec::Ground(g)) = spec.primitive {
            ground_kind(&mesh, g.occludes.unwrap_or_default())
        } else {
            self.mesh_kind(spec, &name, &mesh)?
        };
        Ok(Object {
            name,
            mesh: Arc::new(mesh),
            translation: Vec3::from(spec.translation),
            rotation: spec.rotation.map_or(glam::Quat::IDENTITY, |r| r.to_quat()),
            brdf: spec.material.clone(),
            albedo: albedo.map(Arc::from),
            kind,
        })
    }

    /// A mesh object: its data file (found or precomputed) and the fields it holds.
    fn mesh_kind(
        &mut self,
        spec: &ObjectSpec,
        name: &str,
        mesh: &Mesh,
    ) -> Result<ObjectKind, BuildError> {
        // Named after the source, not the object: instances of one mesh share a file.
        let source = spec.source_name().unwrap_or_else(|| name.to_string());
        let params = PrecomputeParams {
            ground_height: self.ground_height(spec, mesh)?,
            ..self.params.clone()
        };
        let data = self.data.get(&DataRequest {
            object: name,
            source: &source,
            mesh,
            params: &params,
        })?;
        let field = data
            .params()
            .field
            .as_ref()
            .expect("mesh data has a field")
            .geometry()?;
        // Where the mesh stands on the ground field's plane (derived from the mesh, not
        // stored: see `Footprint`).
        let footprints = self.data.options().footprints;
        let ground = data.ground_field()?.map(|g| {
            let (h, r) = (g.height(), g.radius());
            if footprints {
                g.with_footprint(Footprint::of_mesh(&mesh.positions, &mesh.triangles, h, r))
            } else {
                g
            }
        });
        Ok(ObjectKind::Mesh {
            data,
            field,
            ground,
        })
    }

    /// An object over a ground keeps a ground field on its plane: the height of the
    /// first ground whose plane cuts the object's field (grounds lie at y = 0 of
    /// their frame), relative to the object.
    fn ground_height(&self, spec: &ObjectSpec, mesh: &Mesh) -> Result<Option<f32>, BuildError> {
        let field = viscut_precompute::run::field_geometry(mesh, self.params)?;
        Ok(self
            .scene
            .file
            .objects
            .iter()
            .filter(|g| g.is_ground())
            .map(|g| g.translation[1] - spec.translation[1])
            .find(|h| (h - field.centre().y).abs() < field.range()))
    }
}

/// A ground object: the planar occluder of its extent in the plane y = 0, or the whole
/// plane.
fn ground_kind(mesh: &Mesh, occludes: GroundOcclusion) -> ObjectKind {
    if occludes == GroundOcclusion::Plane {
        return ObjectKind::Ground {
            occluder: PlanarOccluder::plane(0.0),
        };
    }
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
}

/// The scene's camera (framing the objects where the file does not say).
pub fn scene_camera(scene: &Scene, engine: &Engine) -> Camera {
    scene_camera_checked(scene, engine).0
}

/// [`scene_camera`], with the corrections made to it, as warnings: an up along the
/// line of sight ([`Camera::upright`]), or an eye at the objects' centre when the file
/// gives a position but no target (the eye then steps back along the framing view).
pub fn scene_camera_checked(scene: &Scene, engine: &Engine) -> (Camera, Vec<String>) {
    let c = &scene.file.camera;
    let (centre, radius) = engine.bounds();
    let fov = c.fov.to_radians();
    let framed = Camera::framing(centre, radius, fov);
    let mut warnings = Vec::new();
    let mut camera = Camera {
        position: c.position.map(Vec3::from).unwrap_or(framed.position),
        target: c.target.map(Vec3::from).unwrap_or(centre),
        up: Vec3::from(c.up),
        fov_y: fov,
    };
    if camera.position == camera.target {
        warnings.push(format!(
            "camera.position {:?} is the objects' centre, which it looks at; framing them instead",
            camera.position.to_array()
        ));
        camera.position = framed.position;
    }
    let (camera, w) = camera.upright();
    warnings.extend(w);
    (camera, warnings)
}
