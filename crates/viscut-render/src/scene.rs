//! Scene files (TOML): objects, environment, camera, image and precomputation
//! parameters. Paths are relative to the scene file. Errors name the file, the line and
//! the key.
//!
//! ```toml
//! [camera]
//! position = [2.6, 1.6, 3.2]   # default: framed from the objects
//! target = [0.0, 0.4, 0.0]
//! fov = 40                     # vertical, degrees
//!
//! [image]
//! width = 960
//! height = 540
//! exposure = 0.0               # EV stops
//! tonemap = "aces"             # aces | reinhard | clamp
//! samples = 2                  # supersampling per axis
//!
//! [environment]
//! map = "sunrise.hdr"          # .hdr or .exr, equirectangular; or the built-in sky:
//! # sky = { sun_elevation = 35, sun_azimuth = 60 }
//! rotation = 0.0               # degrees about +Y
//! intensity = 1.0
//! background = true
//!
//! [precompute]                 # any of the precompute options, and:
//! log2_n = 15
//! cache = "viscut-cache"       # where data files go (default: beside the scene)
//!
//! [[object]]
//! name = "bunny"
//! mesh = "bunny.ply"           # or primitive = "teapot" | "sphere" | "ground"
//! fit = 1.0                    # scale to this largest extent, base on y = 0
//! weld = 1e-6                  # weld vertices closer than this × bbox diagonal
//! translation = [0.0, 0.0, 0.0]
//! material = { model = "blinn-phong", exponent = 15 }
//! ```
//!
//! A `ground` is a planar object: a `size` × `size` grid of `resolution`² vertices in the
//! plane y = 0 (moved by its translation) that shadows the objects above it exactly
//! ([`viscut_core::occluder`]) and receives their shadows through their fields.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use viscut_core::brdf::Brdf;
use viscut_core::light::SkyParams;

use crate::options::PrecomputeOverrides;

/// A scene error with where it is.
#[derive(Debug, thiserror::Error)]
#[error("{}{}{}: {message}", file.display(), line.map(|l| format!(":{l}")).unwrap_or_default(), key.as_ref().map(|k| format!(" ({k})")).unwrap_or_default())]
pub struct SceneError {
    /// The scene file.
    pub file: PathBuf,
    /// The line, when known.
    pub line: Option<usize>,
    /// The key, when known.
    pub key: Option<String>,
    /// What is wrong.
    pub message: String,
}

/// The camera.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CameraSpec {
    /// Eye position; `None` frames the objects.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position: Option<[f32; 3]>,
    /// Point looked at; `None` looks at the objects' centre.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<[f32; 3]>,
    /// Up direction.
    pub up: [f32; 3],
    /// Vertical field of view, degrees.
    pub fov: f32,
}

impl Default for CameraSpec {
    fn default() -> Self {
        Self {
            position: None,
            target: None,
            up: [0.0, 1.0, 0.0],
            fov: 40.0,
        }
    }
}

/// Tone mapping of PNG output (choice).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Tonemap {
    /// Narkowicz's fit of the ACES filmic curve: highlights roll off, as film does.
    #[default]
    Aces,
    /// x / (1 + x).
    Reinhard,
    /// Clamp to [0, 1].
    Clamp,
}

impl std::str::FromStr for Tonemap {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "aces" => Ok(Tonemap::Aces),
            "reinhard" => Ok(Tonemap::Reinhard),
            "clamp" => Ok(Tonemap::Clamp),
            _ => Err(format!(
                "unknown tone mapping {s:?} (expected aces, reinhard or clamp)"
            )),
        }
    }
}

/// The output image.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImageSpec {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Exposure in EV stops (×2^exposure before tone mapping).
    pub exposure: f32,
    /// Tone mapping for PNG.
    pub tonemap: Tonemap,
    /// Supersampling per axis (anti-aliasing).
    pub samples: u32,
}

impl Default for ImageSpec {
    fn default() -> Self {
        Self {
            width: 960,
            height: 540,
            exposure: 0.0,
            tonemap: Tonemap::Aces,
            samples: 2,
        }
    }
}

/// The environment lighting.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EnvSpec {
    /// An environment map file (.hdr or .exr), relative to the scene.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub map: Option<PathBuf>,
    /// The built-in sky, used when there is no map.
    pub sky: SkyParams,
    /// Rotation about +Y, degrees.
    pub rotation: f32,
    /// Radiance scale.
    pub intensity: f32,
    /// Draw the environment behind the objects.
    pub background: bool,
}

impl Default for EnvSpec {
    fn default() -> Self {
        Self {
            map: None,
            sky: SkyParams::default(),
            rotation: 0.0,
            intensity: 1.0,
            background: true,
        }
    }
}

/// Built-in shapes.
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

/// One object.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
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
    /// Translation.
    #[serde(default)]
    pub translation: [f32; 3],
    /// Material.
    #[serde(default)]
    pub material: Brdf,
}

/// A scene file as written.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SceneFile {
    /// Camera.
    pub camera: CameraSpec,
    /// Image.
    pub image: ImageSpec,
    /// Environment.
    pub environment: EnvSpec,
    /// Precomputation.
    pub precompute: PrecomputeOverrides,
    /// Objects.
    #[serde(rename = "object")]
    pub objects: Vec<ObjectSpec>,
}

/// A loaded scene: the file's contents with paths resolved against its folder.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The scene file (or a name for an embedded scene).
    pub path: PathBuf,
    /// Folder relative paths are resolved against.
    pub base: PathBuf,
    /// The contents.
    pub file: SceneFile,
}

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())]
        .bytes()
        .filter(|b| *b == b'\n')
        .count()
        + 1
}

impl Scene {
    /// Reads and checks a scene file.
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|e| SceneError {
            file: path.to_path_buf(),
            line: None,
            key: None,
            message: format!("cannot read: {e}"),
        })?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::parse(&text, path, &base)
    }

    /// Parses scene text; `path` names it in errors, `base` resolves its paths.
    pub fn parse(text: &str, path: &Path, base: &Path) -> Result<Self, SceneError> {
        let err = |line: Option<usize>, key: Option<String>, message: String| SceneError {
            file: path.to_path_buf(),
            line,
            key,
            message,
        };
        let file: SceneFile = toml::from_str(text).map_err(|e| {
            let line = e.span().map(|s| line_of(text, s.start));
            err(line, None, e.message().to_string())
        })?;
        // Locate each [[object]] table for messages about it.
        let object_lines: Vec<usize> = text
            .lines()
            .enumerate()
            .filter(|(_, l)| l.trim_start().starts_with("[[object]]"))
            .map(|(i, _)| i + 1)
            .collect();
        let scene = Self {
            path: path.to_path_buf(),
            base: base.to_path_buf(),
            file,
        };
        for (i, o) in scene.file.objects.iter().enumerate() {
            let key = Some(format!(
                "object[{i}]{}",
                o.name
                    .as_ref()
                    .map(|n| format!(" \"{n}\""))
                    .unwrap_or_default()
            ));
            let line = object_lines.get(i).copied();
            let bad = |m: &str| Err(err(line, key.clone(), m.to_string()));
            match (&o.mesh, &o.primitive) {
                (Some(_), Some(_)) => return bad("give either mesh or primitive, not both"),
                (None, None) => return bad("an object needs a mesh or a primitive"),
                _ => {}
            }
            if let Some(f) = o.fit
                && !(f > 0.0 && f.is_finite())
            {
                return bad("fit must be a positive size");
            }
            if let Some(s) = o.size
                && !(s > 0.0 && s.is_finite())
            {
                return bad("size must be positive");
            }
            if o.translation.iter().any(|c| !c.is_finite()) {
                return bad("translation must be finite");
            }
            if let Some(n) = &o.normals {
                n.parse::<viscut_mesh::NormalMode>()
                    .map_err(|m| err(line, key.clone(), m))?;
            }
            o.material.validate().map_err(|e| {
                err(
                    line,
                    key.clone().map(|k| format!("{k}.material")),
                    e.to_string(),
                )
            })?;
            if let Some(m) = &o.mesh {
                let p = scene.resolve(m);
                if !p.exists() {
                    return Err(err(
                        line,
                        key.clone().map(|k| format!("{k}.mesh")),
                        format!("mesh file {} does not exist", p.display()),
                    ));
                }
            }
        }
        if scene.file.objects.is_empty() {
            return Err(err(
                None,
                Some("object".into()),
                "the scene has no objects".into(),
            ));
        }
        let im = &scene.file.image;
        if !(1..=16384).contains(&im.width)
            || !(1..=16384).contains(&im.height)
            || !(1..=8).contains(&im.samples)
        {
            return Err(err(
                None,
                Some("image".into()),
                "image sizes must be within 1..=16384 and samples within 1..=8".into(),
            ));
        }
        let env = &scene.file.environment;
        if !(env.intensity >= 0.0 && env.intensity.is_finite() && env.rotation.is_finite()) {
            return Err(err(
                None,
                Some("environment".into()),
                "intensity must be ≥ 0 and rotation finite".into(),
            ));
        }
        if let Some(m) = &env.map {
            let p = scene.resolve(m);
            if !p.exists() {
                return Err(err(
                    None,
                    Some("environment.map".into()),
                    format!("map file {} does not exist", p.display()),
                ));
            }
        }
        let c = &scene.file.camera;
        if !(c.fov > 1.0 && c.fov < 179.0) {
            return Err(err(
                None,
                Some("camera.fov".into()),
                format!("field of view must be within (1°, 179°), got {}", c.fov),
            ));
        }
        scene
            .precompute_params()
            .validate()
            .map_err(|e| err(None, Some("precompute".into()), e.to_string()))?;
        Ok(scene)
    }

    /// A path from the scene file, resolved against its folder.
    pub fn resolve(&self, p: &Path) -> PathBuf {
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.base.join(p)
        }
    }

    /// The precomputation parameters: defaults with the scene's overrides.
    pub fn precompute_params(&self) -> viscut_precompute::PrecomputeParams {
        let mut p = viscut_precompute::PrecomputeParams::default();
        self.file.precompute.apply(&mut p);
        p
    }

    /// Where data files go.
    pub fn cache_dir(&self) -> PathBuf {
        match &self.file.precompute.cache {
            Some(c) => self.resolve(c),
            None => {
                let stem = self
                    .path
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "scene".into());
                self.base.join(format!("{stem}.viscut-cache"))
            }
        }
    }

    /// The scene as TOML, with paths as written (for saving an edited scene).
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(&self.file).expect("scenes serialise")
    }

    /// Display name of object i.
    pub fn object_name(&self, i: usize) -> String {
        let o = &self.file.objects[i];
        o.name
            .clone()
            .unwrap_or_else(|| match (&o.mesh, &o.primitive) {
                (Some(m), _) => m
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| format!("object {i}")),
                (_, Some(p)) => format!("{p:?}").to_lowercase(),
                _ => format!("object {i}"),
            })
    }
}
