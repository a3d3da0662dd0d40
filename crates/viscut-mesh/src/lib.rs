//! # viscut-mesh
//!
//! Triangle meshes as viscut needs them: positions, one smooth normal per vertex (the
//! SVC of a vertex is taken about its normal) and triangles.
//!
//! - [`load`] reads OBJ (tobj), PLY (binary and ASCII, our own reader) and glTF 2.0
//!   (`.gltf` and `.glb`, the gltf crate behind our checks), with optional welding of
//!   duplicated vertices and smooth normals, and refuses bad meshes with a message
//!   naming the file and the problem ([`MeshError`]): non-finite or untraceably large
//!   coordinates, indices out of range or negative, no triangles, more than
//!   [`MeshLimits`] allows. Degenerate triangles are skipped and reported in
//!   [`Loaded::warnings`]; the checks and repairs, in order, are in the `prepare`
//!   module. [`decode`] does the same from bytes in memory (what the fuzz targets
//!   call).
//! - No count a file declares is trusted: allocations grow with the bytes actually
//!   read, so a small file never leads to a large allocation.
//! - [`primitives`] makes the built-in objects: the Newell teapot from its public patch
//!   data, an icosphere and a ground grid.
//!
//! # Normals (choice)
//!
//! [`NormalMode::Angle`] (default) weights each face normal by the corner angle at the
//! vertex (Thürmer and Wüthrich 1998), which does not depend on how a face is
//! triangulated; [`NormalMode::Area`] by the face area; [`NormalMode::File`] keeps the
//! normals stored in the file when it has them for every vertex.

pub mod distance;
mod gltf_albedo;
mod gltf_check;
mod gltf_io;
pub mod gltf_scene;
mod gltf_texture;
pub mod gltf_write;
mod normals;
mod obj;
mod ply_io;
mod prepare;
pub mod primitives;
mod teapot_data;
pub mod transfer;
mod weld;

use std::path::{Path, PathBuf};

pub use prepare::{MAX_COORDINATE, MIN_EXTENT};

use glam::Vec3;

pub use normals::NormalMode;
pub(crate) use prepare::{Raw, bounds, build};

/// A triangle mesh with one normal per vertex.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals.
    pub normals: Vec<Vec3>,
    /// Counter-clockwise triangles (outward normals).
    pub triangles: Vec<[u32; 3]>,
}

/// What is wrong with a mesh file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MeshErrorKind {
    /// The file could not be read.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// The file could not be parsed.
    #[error("cannot parse: {0}")]
    Parse(String),
    /// The file's extension names no format we read.
    #[error("unknown mesh format (expected .obj, .ply, .gltf or .glb)")]
    UnknownFormat,
    /// A coordinate is NaN or infinite.
    #[error("vertex {0} has a non-finite coordinate")]
    NonFinite(usize),
    /// A coordinate is too large to trace in single precision.
    #[error(
        "vertex {vertex} has the coordinate {value:.3e}, beyond ±{MAX_COORDINATE:e}, the range viscut traces in; rescale the mesh (`fit` in a scene, --fit on the command line)"
    )]
    CoordinateRange {
        /// The vertex.
        vertex: usize,
        /// The coordinate.
        value: f64,
    },
    /// The mesh is too small to trace in single precision.
    #[error(
        "the mesh is only {extent:.3e} across, below {MIN_EXTENT:e}; rescale it (`fit` in a scene, --fit on the command line)"
    )]
    TooSmall {
        /// The largest extent of its bounding box.
        extent: f64,
    },
    /// A face lists a negative vertex index.
    #[error("face {face} refers to vertex {index}; indices cannot be negative")]
    NegativeIndex {
        /// The face.
        face: u64,
        /// The index.
        index: i64,
    },
    /// A triangle refers to a vertex that does not exist.
    #[error("triangle {triangle} refers to vertex {index}, but there are only {count} vertices")]
    IndexOutOfRange {
        /// Triangle number.
        triangle: usize,
        /// The bad index.
        index: u64,
        /// Number of vertices.
        count: usize,
    },
    /// No (non-degenerate) triangles.
    #[error("the mesh has no triangles{0}")]
    NoTriangles(&'static str),
    /// More vertices or triangles than the limits allow.
    #[error("the mesh has {count} {what}, more than viscut's limit of {limit}")]
    TooLarge {
        /// "vertices" or "triangles".
        what: &'static str,
        /// How many the file holds or declares.
        count: u64,
        /// The limit.
        limit: u64,
    },
}

/// How large a mesh may be: checked against what a file declares before it is read,
/// so that a small file that claims a huge mesh is refused rather than allocated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshLimits {
    /// Most vertices (after glTF instancing); at most 2^32 (32-bit indices).
    pub max_vertices: u64,
    /// Most triangles.
    pub max_triangles: u64,
}

impl MeshLimits {
    /// 2^25 vertices and 2^26 triangles: about 2.4 GiB while loading, and far more than
    /// a precomputation can take in a day on a workstation.
    pub const DEFAULT: Self = Self {
        max_vertices: 1 << 25,
        max_triangles: 1 << 26,
    };

    pub(crate) fn check_vertices(&self, count: u64) -> Result<(), MeshErrorKind> {
        let limit = self.max_vertices.min(u32::MAX as u64);
        if count > limit {
            return Err(MeshErrorKind::TooLarge {
                what: "vertices",
                count,
                limit,
            });
        }
        Ok(())
    }

    pub(crate) fn check_triangles(&self, count: u64) -> Result<(), MeshErrorKind> {
        if count > self.max_triangles {
            return Err(MeshErrorKind::TooLarge {
                what: "triangles",
                count,
                limit: self.max_triangles,
            });
        }
        Ok(())
    }
}

impl Default for MeshLimits {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The mesh formats viscut reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    /// Wavefront OBJ.
    Obj,
    /// Stanford PLY (ASCII or binary).
    Ply,
    /// glTF 2.0, JSON (`.gltf`) or binary (`.glb`).
    Gltf,
}

impl MeshFormat {
    /// The format a file's extension names.
    pub fn of_path(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Some(match ext.as_str() {
            "obj" => MeshFormat::Obj,
            "ply" => MeshFormat::Ply,
            "gltf" | "glb" => MeshFormat::Gltf,
            _ => return None,
        })
    }
}

/// A mesh error with the file it happened in.
#[derive(Debug, thiserror::Error)]
#[error("{}: {kind}", path.display())]
pub struct MeshError {
    /// The file.
    pub path: PathBuf,
    /// What is wrong.
    pub kind: MeshErrorKind,
}

/// How duplicated vertices are welded.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Weld {
    /// Keep every vertex.
    #[default]
    Off,
    /// Merge vertices closer than this fraction of the bounding-box diagonal.
    Tolerance(f32),
}

/// Options of [`load`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LoadOptions {
    /// Welding of duplicated vertices.
    pub weld: Weld,
    /// How normals are made.
    pub normals: NormalMode,
    /// Scale uniformly so that the largest extent is this size, base on y = 0, centred
    /// in x and z ([`Mesh::fit`]), in double precision before any check, so that meshes
    /// far larger or smaller than single precision traces are brought into range.
    pub fit: Option<f64>,
    /// Size limits.
    pub limits: MeshLimits,
    /// Of a glTF file, read only this node's mesh, with the rotation and scale of its
    /// world transform and without its translation ([`gltf_scene`]); `None` reads every
    /// mesh instance of the scene, placed by its world transform.
    pub gltf_node: Option<usize>,
}

/// A loaded mesh and what was fixed on the way.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The mesh.
    pub mesh: Mesh,
    /// A linear RGB albedo per vertex, when the file has one (glTF: the base-colour
    /// texture sampled at the vertex times `COLOR_0`): it multiplies the base colour of
    /// the object's material.
    pub albedo: Option<Vec<Vec3>>,
    /// Things skipped or repaired (degenerate triangles, unused vertices).
    pub warnings: Vec<String>,
}

/// Reads a mesh file (format from the extension) and prepares it.
pub fn load(path: &Path, options: &LoadOptions) -> Result<Loaded, MeshError> {
    let err = |kind| MeshError {
        path: path.to_path_buf(),
        kind,
    };
    let format = MeshFormat::of_path(path).ok_or_else(|| err(MeshErrorKind::UnknownFormat))?;
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file()) {
        return Err(err(MeshErrorKind::Io(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file",
        ))));
    }
    let bytes = std::fs::read(path).map_err(|e| err(MeshErrorKind::Io(e)))?;
    let base = path.parent().map(|p| {
        if p.as_os_str().is_empty() {
            Path::new(".")
        } else {
            p
        }
    });
    decode(&bytes, format, base, options).map_err(err)
}

/// Reads a mesh from bytes in memory and prepares it: what [`load`] does once it has
/// read the file. `base` is the folder a glTF's external buffers are looked up in
/// (without one they are refused).
pub fn decode(
    bytes: &[u8],
    format: MeshFormat,
    base: Option<&Path>,
    options: &LoadOptions,
) -> Result<Loaded, MeshErrorKind> {
    let raw = match format {
        MeshFormat::Obj => obj::read(bytes, &options.limits),
        MeshFormat::Ply => ply_io::read(bytes, &options.limits),
        MeshFormat::Gltf => gltf_io::read(bytes, base, &options.limits, options.gltf_node),
    }?;
    build(raw, options)
}

impl Mesh {
    /// A mesh from positions and triangles: checked, with angle-weighted normals.
    pub fn from_triangles(
        positions: Vec<Vec3>,
        triangles: Vec<[u32; 3]>,
    ) -> Result<Self, MeshErrorKind> {
        let raw = Raw {
            positions: positions
                .iter()
                .map(|p| [p.x as f64, p.y as f64, p.z as f64])
                .collect(),
            normals: None,
            albedo: None,
            triangles: triangles
                .iter()
                .map(|t| [t[0] as u64, t[1] as u64, t[2] as u64])
                .collect(),
            warnings: Vec::new(),
        };
        Ok(build(raw, &LoadOptions::default())?.mesh)
    }

    /// Axis-aligned bounds (min, max).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        bounds(&self.positions)
    }

    /// The area-weighted centroid of the surface and the largest distance from it to a
    /// vertex: the sphere VCFs are centred on (METHOD.md: centred at the object's
    /// centroid, r the bounding-sphere radius).
    pub fn bounding_sphere(&self) -> (Vec3, f32) {
        let mut c = glam::DVec3::ZERO;
        let mut area = 0.0f64;
        for t in &self.triangles {
            let (a, b, d) = (
                self.positions[t[0] as usize],
                self.positions[t[1] as usize],
                self.positions[t[2] as usize],
            );
            let w = (b - a).cross(d - a).length() as f64;
            c += (a + b + d).as_dvec3() * (w / 3.0);
            area += w;
        }
        let c = if area > 0.0 {
            (c / area).as_vec3()
        } else {
            Vec3::ZERO
        };
        let r = self
            .positions
            .iter()
            .map(|p| (*p - c).length())
            .fold(0.0, f32::max);
        (c, r)
    }

    /// Scales the mesh uniformly so that its largest extent is `size`, centres it over
    /// the origin in x and z, and puts its lowest point on y = 0.
    pub fn fit(&mut self, size: f32) {
        let (lo, hi) = self.bounds();
        let ext = (hi - lo).max_element();
        let s = if ext > 0.0 { size / ext } else { 1.0 };
        let shift = Vec3::new(-(lo.x + hi.x) * 0.5, -lo.y, -(lo.z + hi.z) * 0.5);
        for p in &mut self.positions {
            *p = (*p + shift) * s;
        }
    }

    /// Feeds the geometry (positions, normals, triangles) to a hasher, for stale-data
    /// detection.
    pub fn hash_into(&self, h: &mut blake3::Hasher) {
        h.update(b"viscut-mesh-v1");
        h.update(&(self.positions.len() as u64).to_le_bytes());
        for p in &self.positions {
            for c in p.to_array() {
                h.update(&c.to_le_bytes());
            }
        }
        for n in &self.normals {
            for c in n.to_array() {
                h.update(&c.to_le_bytes());
            }
        }
        h.update(&(self.triangles.len() as u64).to_le_bytes());
        for t in &self.triangles {
            for i in t {
                h.update(&i.to_le_bytes());
            }
        }
    }

    /// Total surface area.
    pub fn area(&self) -> f32 {
        self.triangles
            .iter()
            .map(|t| {
                let (a, b, c) = (
                    self.positions[t[0] as usize],
                    self.positions[t[1] as usize],
                    self.positions[t[2] as usize],
                );
                0.5 * (b - a).cross(c - a).length()
            })
            .sum()
    }
}
