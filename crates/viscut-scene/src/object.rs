//! The objects of a scene file (`[[object]]`): a mesh file or a built-in shape, placed
//! by a translation, with a material.
//!
//! The file's keys are flat ([`ObjectKeys`]: `mesh`, `primitive`, `size`,
//! `resolution`, …) and mean different things per shape; a checked object
//! ([`ObjectSpec`]) holds each primitive kind's own typed fields ([`PrimitiveSpec`]).
//!
//! A `ground` is a planar object: a `size` × `size` grid of `resolution`² vertices in the
//! plane y = 0 (moved by its translation) that shadows the objects above it exactly
//! ([`viscut_core::occluder`]) and receives their shadows through their fields.

use std::path::{Path, PathBuf};

use crate::rotation::RotationSpec;
use serde::{Deserialize, Serialize};
use viscut_core::brdf::Brdf;
use viscut_mesh::NormalMode;

/// Default ground size (the paper's bunny scene: a 65 × 65 ground grid).
pub const GROUND_SIZE: f32 = 6.0;
/// Default ground grid vertices per side.
pub const GROUND_RESOLUTION: u32 = 65;
/// Default teapot segments per patch.
pub const TEAPOT_SEGMENTS: u32 = 8;
/// Default sphere diameter.
pub const SPHERE_DIAMETER: f32 = 1.0;
/// Default sphere subdivisions.
pub const SPHERE_SUBDIVISIONS: u32 = 4;

/// Built-in shapes (the `primitive` key).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Primitive {
    /// The Newell teapot.
    Teapot,
    /// An icosphere.
    Sphere,
    /// A ground plane (planar occluder).
    Ground,
}

impl Primitive {
    /// The shape's stable name: objects without a name are called by it, and data
    /// files of primitives are named after it. Spelled out rather than derived from
    /// the variant (`{:?}`), so that renaming a variant keeps users' data files.
    pub fn name(self) -> &'static str {
        match self {
            Primitive::Teapot => "teapot",
            Primitive::Sphere => "sphere",
            Primitive::Ground => "ground",
        }
    }
}

impl Primitive {
    /// The `resolution` values a shape takes: teapot segments per patch up to 64
    /// (32 patches × 65² vertices), icosphere subdivisions up to 8 (655,362 vertices),
    /// ground grid vertices per side 2..=2049 (4.2 million vertices).
    pub fn resolution_range(self) -> (u32, u32) {
        match self {
            Primitive::Teapot => (1, 64),
            Primitive::Sphere => (0, 8),
            Primitive::Ground => (2, 2049),
        }
    }

    /// What `resolution` counts for the shape.
    pub fn resolution_meaning(self) -> &'static str {
        match self {
            Primitive::Teapot => "segments per patch",
            Primitive::Sphere => "icosphere subdivisions",
            Primitive::Ground => "grid vertices per side",
        }
    }
}

/// The teapot's fields.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TeapotSpec {
    /// Segments per patch (key `resolution`; default [`TEAPOT_SEGMENTS`]).
    pub segments: Option<u32>,
}

/// The sphere's fields.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SphereSpec {
    /// Diameter (key `size`; default [`SPHERE_DIAMETER`]).
    pub diameter: Option<f32>,
    /// Icosphere subdivisions (key `resolution`; default [`SPHERE_SUBDIVISIONS`]).
    pub subdivisions: Option<u32>,
}

/// The ground's fields.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GroundSpec {
    /// Edge length of the square (key `size`; default [`GROUND_SIZE`]).
    pub size: Option<f32>,
    /// Grid vertices per side (key `resolution`; default [`GROUND_RESOLUTION`]).
    pub resolution: Option<u32>,
    /// What the ground occludes as (key `occludes`; default [`GroundOcclusion::Patch`]).
    pub occludes: Option<GroundOcclusion>,
}

/// What a ground blocks light as (the `occludes` key of a ground).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GroundOcclusion {
    /// Its square, as drawn (default): exact shadows of a finite floor.
    #[default]
    Patch,
    /// The whole plane it lies in: a floor that reaches past the horizon, as a studio
    /// floor does. Its occlusion cut at a point depends only on the side of the plane
    /// the point is on, so moving an object over it leaves the object's own product of
    /// SVC and ground cut as it was.
    Plane,
}

/// A built-in shape with its own fields.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PrimitiveSpec {
    /// The Newell teapot.
    Teapot(TeapotSpec),
    /// An icosphere standing on y = 0.
    Sphere(SphereSpec),
    /// A ground plane (planar occluder).
    Ground(GroundSpec),
}

impl PrimitiveSpec {
    /// Which shape this is.
    pub fn kind(&self) -> Primitive {
        match self {
            PrimitiveSpec::Teapot(_) => Primitive::Teapot,
            PrimitiveSpec::Sphere(_) => Primitive::Sphere,
            PrimitiveSpec::Ground(_) => Primitive::Ground,
        }
    }

    /// The shape of `kind` from the file's `size` and `resolution` keys (a key the
    /// shape has no use for is dropped).
    fn from_keys(kind: Primitive, keys: &ObjectKeys) -> Self {
        let (size, resolution) = (keys.size, keys.resolution);
        match kind {
            Primitive::Teapot => PrimitiveSpec::Teapot(TeapotSpec {
                segments: resolution,
            }),
            Primitive::Sphere => PrimitiveSpec::Sphere(SphereSpec {
                diameter: size,
                subdivisions: resolution,
            }),
            Primitive::Ground => PrimitiveSpec::Ground(GroundSpec {
                size,
                resolution,
                occludes: keys.occludes,
            }),
        }
    }

    /// The file's `size`, `resolution` and `occludes` keys of this shape.
    fn keys(&self) -> (Option<f32>, Option<u32>, Option<GroundOcclusion>) {
        match *self {
            PrimitiveSpec::Teapot(t) => (None, t.segments, None),
            PrimitiveSpec::Sphere(s) => (s.diameter, s.subdivisions, None),
            PrimitiveSpec::Ground(g) => (g.size, g.resolution, g.occludes),
        }
    }
}

/// Where a ground's per-vertex albedo comes from (the `albedo_from` key of a ground): a
/// mesh's per-vertex albedo seen from above, placed at `translation` (a glTF scene's
/// floor-like part that became the ground, docs/DESIGN.md "glTF scenes").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AlbedoSource {
    /// The mesh file, relative to the scene.
    pub mesh: PathBuf,
    /// Of a glTF file, the node.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// Where the mesh lies.
    #[serde(default)]
    pub translation: [f32; 3],
}

/// One object, checked: exactly one of `mesh` and `primitive` is given.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(into = "ObjectKeys")]
pub struct ObjectSpec {
    /// Name shown in the viewer and in messages.
    pub name: Option<String>,
    /// A mesh file, relative to the scene.
    pub mesh: Option<PathBuf>,
    /// A built-in shape.
    pub primitive: Option<PrimitiveSpec>,
    /// Uniform scale to this largest extent, base on y = 0 (meshes, teapot, sphere).
    pub fit: Option<f32>,
    /// Weld tolerance (fraction of the bbox diagonal).
    pub weld: Option<f32>,
    /// Normals of a mesh file.
    pub normals: Option<NormalMode>,
    /// Of a glTF mesh file, the node whose mesh this object is (its rotation and scale
    /// applied; its translation is the object's `translation`).
    pub node: Option<usize>,
    /// Whether the file's per-vertex albedo (glTF base-colour texture and vertex
    /// colours) multiplies the material's base colour (default true).
    pub file_albedo: bool,
    /// Of a ground, where its per-vertex albedo comes from.
    pub albedo_from: Option<AlbedoSource>,
    /// Translation.
    pub translation: [f32; 3],
    /// Rotation about the object frame's origin, applied before the translation.
    pub rotation: Option<RotationSpec>,
    /// Material.
    pub material: Brdf,
}

impl ObjectSpec {
    /// Whether this is a ground plane.
    pub fn is_ground(&self) -> bool {
        matches!(self.primitive, Some(PrimitiveSpec::Ground(_)))
    }

    /// The stable name of the object's source: the mesh file's stem, or the
    /// primitive's [`Primitive::name`].
    pub fn source_name(&self) -> Option<String> {
        match (&self.mesh, &self.primitive) {
            (Some(m), _) => m.file_stem().map(|s| s.to_string_lossy().into_owned()),
            (_, Some(p)) => Some(p.kind().name().to_string()),
            _ => None,
        }
    }
}

/// One object's keys as written in the scene file.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectKeys {
    /// Name shown in the viewer and in messages.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// A mesh file, relative to the scene.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh: Option<PathBuf>,
    /// A built-in shape.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub primitive: Option<Primitive>,
    /// Uniform scale to this largest extent, base on y = 0 (meshes, teapot, sphere).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fit: Option<f32>,
    /// Weld tolerance (fraction of the bbox diagonal).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weld: Option<f32>,
    /// Normals: angle, area or file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normals: Option<String>,
    /// Ground size, or sphere diameter.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub size: Option<f32>,
    /// Ground grid vertices per side, teapot segments per patch, sphere subdivisions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resolution: Option<u32>,
    /// What a ground occludes as: `patch` (its square, default) or `plane` (the whole
    /// plane).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub occludes: Option<GroundOcclusion>,
    /// Of a glTF mesh file, the index of the node whose mesh this object is.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// Whether the file's per-vertex albedo multiplies the base colour (default true).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file_albedo: Option<bool>,
    /// Of a ground: where its per-vertex albedo comes from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub albedo_from: Option<AlbedoSource>,
    /// Translation.
    #[serde(default)]
    pub translation: [f32; 3],
    /// Rotation (degrees about +Y, `{ axis, degrees }` or `{ euler }`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<RotationSpec>,
    /// Material.
    #[serde(default)]
    pub material: Brdf,
}

/// What is wrong with an object's keys, and under which key (below the object's).
#[derive(Debug)]
pub struct ObjectFault {
    /// The key below the object's (`material`, `mesh`), or `None` for the object.
    pub key: Option<&'static str>,
    /// What is wrong.
    pub message: String,
}

impl ObjectFault {
    fn of_object(message: &str) -> Self {
        Self {
            key: None,
            message: message.to_string(),
        }
    }
}

/// The scene-file word of a normal mode (the words `NormalMode::from_str` reads).
fn normal_mode_word(mode: NormalMode) -> &'static str {
    match mode {
        NormalMode::Angle => "angle",
        NormalMode::Area => "area",
        NormalMode::File => "file",
    }
}

impl ObjectKeys {
    /// Checks the keys and makes the object; `resolve` makes a scene path of a
    /// written one, or says why it may not be read (to check that a mesh file exists
    /// and may be read).
    pub fn check(
        self,
        resolve: impl Fn(&Path) -> Result<PathBuf, String>,
    ) -> Result<ObjectSpec, ObjectFault> {
        let kind = match (&self.mesh, self.primitive) {
            (Some(_), Some(_)) => {
                return Err(ObjectFault::of_object(
                    "give either mesh or primitive, not both",
                ));
            }
            (None, None) => {
                return Err(ObjectFault::of_object(
                    "an object needs a mesh or a primitive",
                ));
            }
            (_, kind) => kind,
        };
        self.check_numbers(kind)?;
        if self.occludes.is_some() && kind != Some(Primitive::Ground) {
            return Err(ObjectFault {
                key: Some("occludes"),
                message: "only a ground has an occlusion extent".into(),
            });
        }
        let normals = self
            .normals
            .as_deref()
            .map(str::parse::<NormalMode>)
            .transpose()
            .map_err(|message| ObjectFault { key: None, message })?;
        self.material.validate().map_err(|e| ObjectFault {
            key: Some("material"),
            message: e.to_string(),
        })?;
        self.check_gltf_keys(kind, &resolve)?;
        if let Some(r) = &self.rotation {
            r.validate().map_err(|message| ObjectFault {
                key: Some("rotation"),
                message,
            })?;
            if kind == Some(Primitive::Ground) && !r.is_upright() {
                return Err(ObjectFault {
                    key: Some("rotation"),
                    message: "a ground turns about +Y only".into(),
                });
            }
        }
        if let Some(m) = &self.mesh {
            let p = resolve(m).map_err(|message| ObjectFault {
                key: Some("mesh"),
                message,
            })?;
            if !p.exists() {
                return Err(ObjectFault {
                    key: Some("mesh"),
                    message: format!("mesh file {} does not exist", p.display()),
                });
            }
        }
        Ok(ObjectSpec {
            primitive: kind.map(|k| PrimitiveSpec::from_keys(k, &self)),
            name: self.name,
            mesh: self.mesh,
            fit: self.fit,
            weld: self.weld,
            normals,
            node: self.node,
            file_albedo: self.file_albedo.unwrap_or(true),
            albedo_from: self.albedo_from,
            translation: self.translation,
            rotation: self.rotation,
            material: self.material,
        })
    }

    /// `node` only with a glTF mesh, `albedo_from` only on a ground and naming a
    /// readable file.
    fn check_gltf_keys(
        &self,
        kind: Option<Primitive>,
        resolve: &impl Fn(&Path) -> Result<PathBuf, String>,
    ) -> Result<(), ObjectFault> {
        if self.node.is_some()
            && !self
                .mesh
                .as_deref()
                .and_then(viscut_mesh::MeshFormat::of_path)
                .is_some_and(|f| f == viscut_mesh::MeshFormat::Gltf)
        {
            return Err(ObjectFault {
                key: Some("node"),
                message: "a node is a glTF file's (mesh = \"….gltf\" or \"….glb\")".into(),
            });
        }
        if let Some(a) = &self.albedo_from {
            if kind != Some(Primitive::Ground) {
                return Err(ObjectFault {
                    key: Some("albedo_from"),
                    message: "only a ground takes its albedo from another mesh".into(),
                });
            }
            let p = resolve(&a.mesh).map_err(|message| ObjectFault {
                key: Some("albedo_from"),
                message,
            })?;
            if !p.exists() || a.translation.iter().any(|c| !c.is_finite()) {
                return Err(ObjectFault {
                    key: Some("albedo_from"),
                    message: format!(
                        "mesh file {} does not exist, or the translation is not finite",
                        p.display()
                    ),
                });
            }
        }
        Ok(())
    }

    /// `fit` and `size` positive, the translation finite and within the traced range,
    /// the weld tolerance a fraction, and `resolution` within its shape's limit
    /// ([`Primitive::resolution_range`]), checked before anything is allocated.
    fn check_numbers(&self, kind: Option<Primitive>) -> Result<(), ObjectFault> {
        let key = |k: &'static str, message: String| ObjectFault {
            key: Some(k),
            message,
        };
        if let Some(r) = self.resolution {
            let Some(kind) = kind else {
                return Err(key(
                    "resolution",
                    "only a primitive has a resolution".into(),
                ));
            };
            let (lo, hi) = kind.resolution_range();
            if !(lo..=hi).contains(&r) {
                return Err(key(
                    "resolution",
                    format!(
                        "a {}'s resolution ({}) must be within {lo}..={hi}, got {r}",
                        kind.name(),
                        kind.resolution_meaning()
                    ),
                ));
            }
        }
        if let Some(w) = self.weld
            && !(0.0..1.0).contains(&w)
        {
            return Err(key(
                "weld",
                format!(
                    "the weld tolerance is a fraction of the bounding-box diagonal within 0..1, got {w}"
                ),
            ));
        }
        if self.translation.iter().any(|c| c.abs() > 1e8) {
            return Err(key(
                "translation",
                format!(
                    "translation must be within ±1e8, got {:?}",
                    self.translation
                ),
            ));
        }
        if let Some(f) = self.fit
            && !(f > 0.0 && f.is_finite())
        {
            return Err(ObjectFault::of_object("fit must be a positive size"));
        }
        if let Some(s) = self.size
            && !(s > 0.0 && s.is_finite())
        {
            return Err(ObjectFault::of_object("size must be positive"));
        }
        if self.translation.iter().any(|c| !c.is_finite()) {
            return Err(ObjectFault::of_object("translation must be finite"));
        }
        Ok(())
    }
}

impl From<ObjectSpec> for ObjectKeys {
    fn from(o: ObjectSpec) -> Self {
        let (size, resolution, occludes) = o.primitive.map(|p| p.keys()).unwrap_or_default();
        Self {
            name: o.name,
            mesh: o.mesh,
            primitive: o.primitive.map(|p| p.kind()),
            fit: o.fit,
            weld: o.weld,
            normals: o.normals.map(|n| normal_mode_word(n).to_string()),
            size,
            resolution,
            occludes,
            node: o.node,
            file_albedo: (!o.file_albedo).then_some(false),
            albedo_from: o.albedo_from,
            translation: o.translation,
            rotation: o.rotation,
            material: o.material,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primitive_names_are_the_data_file_names_of_old() {
        // Data files of primitives are named after these: they must never change.
        assert_eq!(Primitive::Teapot.name(), "teapot");
        assert_eq!(Primitive::Sphere.name(), "sphere");
        assert_eq!(Primitive::Ground.name(), "ground");
    }

    #[test]
    fn size_and_resolution_land_in_each_kind_and_write_back_as_keys() {
        let keys = ObjectKeys {
            primitive: Some(Primitive::Sphere),
            size: Some(0.5),
            resolution: Some(2),
            normals: Some("area".into()),
            ..ObjectKeys::default()
        };
        let o = keys.clone().check(|p| Ok(p.to_path_buf())).unwrap();
        assert_eq!(
            o.primitive,
            Some(PrimitiveSpec::Sphere(SphereSpec {
                diameter: Some(0.5),
                subdivisions: Some(2),
            }))
        );
        assert_eq!(o.normals, Some(NormalMode::Area));
        assert_eq!(ObjectKeys::from(o), keys);
    }

    #[test]
    fn occludes_is_a_ground_key_and_writes_back() {
        let keys = ObjectKeys {
            primitive: Some(Primitive::Ground),
            occludes: Some(GroundOcclusion::Plane),
            ..ObjectKeys::default()
        };
        let o = keys.clone().check(|p| Ok(p.to_path_buf())).unwrap();
        assert!(matches!(
            o.primitive,
            Some(PrimitiveSpec::Ground(GroundSpec {
                occludes: Some(GroundOcclusion::Plane),
                ..
            }))
        ));
        assert_eq!(ObjectKeys::from(o), keys);
        let sphere = ObjectKeys {
            primitive: Some(Primitive::Sphere),
            ..keys
        };
        let e = sphere.check(|p| Ok(p.to_path_buf())).unwrap_err();
        assert_eq!(e.key, Some("occludes"));
        let parsed: ObjectKeys =
            toml::from_str("primitive = \"ground\"\noccludes = \"plane\"").unwrap();
        assert_eq!(parsed.occludes, Some(GroundOcclusion::Plane));
        assert!(
            toml::from_str::<ObjectKeys>("primitive = \"ground\"\noccludes = \"disc\"").is_err()
        );
    }
}
