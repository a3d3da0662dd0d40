//! # viscut-mesh
//!
//! Triangle meshes as viscut needs them: positions, one smooth normal per vertex (the
//! SVC of a vertex is taken about its normal) and triangles.
//!
//! - [`load`] reads OBJ (tobj), PLY (binary and ASCII, ply-rs) and glTF 2.0 (`.gltf`
//!   and `.glb`, the gltf crate), with optional welding of duplicated vertices and smooth
//!   normals, and refuses bad meshes with a message naming the file and the problem
//!   ([`MeshError`]): non-finite coordinates, indices out of range, no triangles.
//!   Degenerate triangles are skipped and reported in [`Loaded::warnings`]; the checks
//!   and repairs, in order, are in the `prepare` module.
//! - [`primitives`] makes the built-in objects: the Newell teapot from its public patch
//!   data, an icosphere and a ground grid.
//!
//! # Normals (choice)
//!
//! [`NormalMode::Angle`] (default) weights each face normal by the corner angle at the
//! vertex (Thürmer and Wüthrich 1998), which does not depend on how a face is
//! triangulated; [`NormalMode::Area`] by the face area; [`NormalMode::File`] keeps the
//! normals stored in the file when it has them for every vertex.

mod gltf_io;
mod normals;
mod obj;
mod ply_io;
mod prepare;
pub mod primitives;
mod teapot_data;
mod weld;

use std::path::{Path, PathBuf};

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
    /// Too many vertices for 32-bit indices.
    #[error("the mesh has more than 2^32 vertices")]
    TooLarge,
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
}

/// A loaded mesh and what was fixed on the way.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The mesh.
    pub mesh: Mesh,
    /// Things skipped or repaired (degenerate triangles, unused vertices).
    pub warnings: Vec<String>,
}

/// Reads a mesh file (format from the extension) and prepares it.
pub fn load(path: &Path, options: &LoadOptions) -> Result<Loaded, MeshError> {
    let err = |kind| MeshError {
        path: path.to_path_buf(),
        kind,
    };
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .unwrap_or_default();
    let raw = match ext.as_str() {
        "obj" => obj::read(path),
        "ply" => ply_io::read(path),
        "gltf" | "glb" => gltf_io::read(path),
        _ => Err(MeshErrorKind::UnknownFormat),
    }
    .map_err(err)?;
    build(raw, options).map_err(err)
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
            triangles: triangles
                .iter()
                .map(|t| [t[0] as u64, t[1] as u64, t[2] as u64])
                .collect(),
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
