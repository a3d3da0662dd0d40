//! Scene files (TOML): objects, environment, camera, image and precomputation
//! parameters. Paths are relative to the scene file and must lead into its folder, or
//! into a folder the user allows ([`crate::folders`]). Errors name the file, the line
//! and the key.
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
//! rotation = 0.0               # degrees about +Y, right-handed (counter-clockwise seen
//!                              # from above), as Mitsuba 3's rotate([0, 1, 0], angle)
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
//! rotation = 30                # degrees about +Y (counter-clockwise seen from above);
//!                              # or { axis = [1, 0, 0], degrees = 90 }, or
//!                              # { euler = [x, y, z] }: about X, then Y, then Z
//! material = { model = "blinn-phong", exponent = 15 }
//!
//! [[object]]
//! primitive = "ground"
//! size = 4.0                   # edge of the square
//! resolution = 65              # grid vertices per side
//! occludes = "patch"           # or "plane": occludes as its whole plane
//! ```
//!
//! Reading a scene is two steps: TOML into the file's keys ([`SceneKeys`]), then the
//! checks, which make each object's typed fields ([`crate::object`]) and refuse what
//! is wrong with the file, the line and the key.

use std::path::{Path, PathBuf};

use viscut_precompute::PrecomputeParams;

use crate::folders::Folders;
use crate::object::{ObjectKeys, ObjectSpec};
use crate::spec::{SceneFile, SceneKeys};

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

impl SceneError {
    fn new(file: &Path, line: Option<usize>, key: Option<String>, message: String) -> Self {
        Self {
            file: file.to_path_buf(),
            line,
            key,
            message,
        }
    }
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

/// The line of each `[[object]]` table, for messages about it.
fn object_lines(text: &str) -> Vec<usize> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.trim_start().starts_with("[[object]]"))
        .map(|(i, _)| i + 1)
        .collect()
}

/// The largest exposure accepted, in stops either way: 2^±64 keeps every radiance
/// viscut can hold finite and nonzero.
pub const MAX_EXPOSURE: f32 = 64.0;

/// Refuses an exposure that is not finite or beyond ±[`MAX_EXPOSURE`] stops.
pub fn check_exposure(e: f32) -> Result<(), String> {
    if !(e.abs() <= MAX_EXPOSURE) {
        return Err(format!(
            "exposure must be within ±{MAX_EXPOSURE} stops, got {e}"
        ));
    }
    Ok(())
}

/// Reads the file's keys; a TOML error names its line.
fn read_keys(text: &str, path: &Path) -> Result<SceneKeys, SceneError> {
    toml::from_str(text).map_err(|e| {
        let line = e.span().map(|s| line_of(text, s.start));
        SceneError::new(path, line, None, e.message().to_string())
    })
}

/// Checks every object's keys and makes its typed fields; an error names the
/// object's line and key (`object[0] "name"`, and below it `.material` or `.mesh`).
fn check_objects(
    keys: Vec<ObjectKeys>,
    text: &str,
    path: &Path,
    base: &Path,
    folders: &Folders,
) -> Result<Vec<ObjectSpec>, SceneError> {
    let lines = object_lines(text);
    let mut objects = Vec::with_capacity(keys.len());
    for (i, o) in keys.into_iter().enumerate() {
        let key = format!(
            "object[{i}]{}",
            o.name
                .as_ref()
                .map(|n| format!(" \"{n}\""))
                .unwrap_or_default()
        );
        let object = o.check(|p| folders.resolve(base, p)).map_err(|f| {
            let key = match f.key {
                Some(below) => format!("{key}.{below}"),
                None => key,
            };
            SceneError::new(path, lines.get(i).copied(), Some(key), f.message)
        })?;
        objects.push(object);
    }
    Ok(objects)
}

impl Scene {
    /// Reads and checks a scene file; its paths must lead into its folder or one of
    /// `folders`.
    pub fn load(path: &Path, folders: &Folders) -> Result<Self, SceneError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| SceneError::new(path, None, None, format!("cannot read: {e}")))?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::parse(&text, path, &base, folders)
    }

    /// Parses scene text; `path` names it in errors, `base` resolves its paths, which
    /// must lead into `base` or one of `folders`.
    pub fn parse(
        text: &str,
        path: &Path,
        base: &Path,
        folders: &Folders,
    ) -> Result<Self, SceneError> {
        let keys = read_keys(text, path)?;
        let objects = check_objects(keys.objects, text, path, base, folders)?;
        let scene = Self {
            path: path.to_path_buf(),
            base: base.to_path_buf(),
            file: SceneFile {
                camera: keys.camera,
                image: keys.image,
                environment: keys.environment,
                precompute: keys.precompute,
                objects,
            },
        };
        scene.check_tables(folders)?;
        Ok(scene)
    }

    /// A scene made in memory (for example from a glTF file, [`crate::gltf_import`]):
    /// `path` names it in errors and its data folder, `base` resolves its paths. Its
    /// tables are checked as a file's are.
    pub fn from_file(
        path: &Path,
        base: &Path,
        file: SceneFile,
        folders: &Folders,
    ) -> Result<Self, SceneError> {
        let scene = Self {
            path: path.to_path_buf(),
            base: base.to_path_buf(),
            file,
        };
        scene.check_tables(folders)?;
        Ok(scene)
    }

    /// Checks the tables other than the objects' (each error names its table).
    fn check_tables(&self, folders: &Folders) -> Result<(), SceneError> {
        let err = |key: &str, message: String| {
            SceneError::new(&self.path, None, Some(key.into()), message)
        };
        if self.file.objects.is_empty() {
            return Err(err("object", "the scene has no objects".into()));
        }
        let im = &self.file.image;
        im.size().check().map_err(|m| err("image", m))?;
        check_exposure(im.exposure).map_err(|m| err("image.exposure", m))?;
        let env = &self.file.environment;
        if !(env.intensity >= 0.0 && env.intensity <= 1e9) {
            return Err(err(
                "environment.intensity",
                format!("intensity must be within 0..=1e9, got {}", env.intensity),
            ));
        }
        if !env.rotation.is_finite() {
            return Err(err(
                "environment.rotation",
                format!("rotation must be finite, got {}", env.rotation),
            ));
        }
        if env.map.is_none() {
            env.sky
                .validate()
                .map_err(|e| err("environment.sky", e.to_string()))?;
        }
        if let Some(m) = &env.map {
            let p = folders
                .resolve(&self.base, m)
                .map_err(|m| err("environment.map", m))?;
            if !p.exists() {
                return Err(err(
                    "environment.map",
                    format!("map file {} does not exist", p.display()),
                ));
            }
        }
        let c = &self.file.camera;
        if !(c.fov > 1.0 && c.fov < 179.0) {
            return Err(err(
                "camera.fov",
                format!("field of view must be within (1°, 179°), got {}", c.fov),
            ));
        }
        c.check().map_err(|(key, m)| err(key, m))?;
        if let Some(c) = &self.file.precompute.data_dir {
            folders
                .resolve(&self.base, c)
                .map_err(|m| err("precompute.cache", m))?;
        }
        self.precompute_params()
            .validate()
            .map_err(|e| err("precompute", e.to_string()))
    }

    /// A path from the scene file, resolved against its folder (an absolute one as it
    /// is; checked at reading by [`Folders::resolve`]).
    pub fn resolve(&self, p: &Path) -> PathBuf {
        self.base.join(p)
    }

    /// The precomputation parameters: defaults with the scene's overrides.
    pub fn precompute_params(&self) -> PrecomputeParams {
        self.file.precompute.params()
    }

    /// The data folder: where data files go (the scene's `cache` key).
    pub fn data_dir(&self) -> PathBuf {
        match &self.file.precompute.data_dir {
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
            .or_else(|| o.source_name())
            .unwrap_or_else(|| format!("object {i}"))
    }
}
