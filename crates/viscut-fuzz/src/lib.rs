//! # viscut-fuzz
//!
//! One function per parser, called by the fuzz targets in `fuzz/` (cargo fuzz,
//! libFuzzer) and by the regression replay in `tests/`, so that a crash found by the
//! fuzzer is replayed on stable Rust by `cargo test` exactly as it was found. Each
//! [`Target`] runs the code path the command line runs on a file of that kind, from
//! bytes in memory instead of a file:
//!
//! | target | code path |
//! |---|---|
//! | `obj`, `ply`, `gltf` | [`viscut_mesh::decode`] (reader, checks, repairs, normals; for glTF also the per-vertex albedo and its textures), and for glTF [`viscut_mesh::gltf_scene::decode_scene`] |
//! | `hdr`, `exr` | [`viscut_render::envmap::decode_envmap`] |
//! | `scene` | [`viscut_scene::scene::Scene::parse`], then saving and re-reading it |
//! | `vcut` | [`viscut_core::format::DataFile::from_bytes`], then every cut decoded |
//! | `vcol` | [`viscut_render::compare::VertexColors::from_bytes`] |
//!
//! A function returns whether the input was accepted; refusing is the expected answer
//! to most inputs. A panic, an abort or an allocation over libFuzzer's limit is the
//! finding.

use std::path::Path;

use viscut_mesh::{LoadOptions, MeshFormat, MeshLimits};
use viscut_render::envmap::EnvFormat;

/// The parsers that are fuzzed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// Wavefront OBJ meshes.
    Obj,
    /// PLY meshes.
    Ply,
    /// glTF and GLB meshes.
    Gltf,
    /// Radiance HDR maps.
    Hdr,
    /// OpenEXR maps.
    Exr,
    /// Scene files (TOML).
    Scene,
    /// Cut data files.
    Vcut,
    /// Vertex colour files.
    Vcol,
}

impl Target {
    /// Every target.
    pub const ALL: [Target; 8] = [
        Target::Obj,
        Target::Ply,
        Target::Gltf,
        Target::Hdr,
        Target::Exr,
        Target::Scene,
        Target::Vcut,
        Target::Vcol,
    ];

    /// The target's name: its fuzz target and its corpus folders are called so.
    pub fn name(self) -> &'static str {
        match self {
            Target::Obj => "obj",
            Target::Ply => "ply",
            Target::Gltf => "gltf",
            Target::Hdr => "hdr",
            Target::Exr => "exr",
            Target::Scene => "scene",
            Target::Vcut => "vcut",
            Target::Vcol => "vcol",
        }
    }

    /// Runs the target's code path on `data`; whether it was accepted.
    pub fn run(self, data: &[u8]) -> bool {
        match self {
            Target::Obj => mesh(data, MeshFormat::Obj),
            Target::Ply => mesh(data, MeshFormat::Ply),
            Target::Gltf => mesh(data, MeshFormat::Gltf),
            Target::Hdr => envmap(data, EnvFormat::Hdr),
            Target::Exr => envmap(data, EnvFormat::Exr),
            Target::Scene => scene(data),
            Target::Vcut => data_file(data),
            Target::Vcol => vertex_colors(data),
        }
    }
}

/// The mesh limits under fuzzing: a sixteenth of [`MeshLimits::DEFAULT`], so that the
/// largest mesh a glTF can declare without bytes behind it (an accessor with no view)
/// stays inside libFuzzer's 1 GiB memory limit; the code path is the same.
pub const FUZZ_MESH_LIMITS: MeshLimits = MeshLimits {
    max_vertices: MeshLimits::DEFAULT.max_vertices / 16,
    max_triangles: MeshLimits::DEFAULT.max_triangles / 16,
};

/// A mesh, read and prepared (welded and fitted, as scenes ask for it).
pub fn mesh(data: &[u8], format: MeshFormat) -> bool {
    let options = LoadOptions {
        weld: viscut_mesh::Weld::Tolerance(1e-6),
        fit: Some(1.0),
        limits: FUZZ_MESH_LIMITS,
        ..LoadOptions::default()
    };
    let mesh = viscut_mesh::decode(data, format, None, &options).is_ok();
    // A glTF file is also read as a scene: its nodes, materials, camera, and each
    // node's geometry, vertex colours and textures.
    let scene =
        format == MeshFormat::Gltf && viscut_mesh::gltf_scene::decode_scene(data, None).is_ok();
    mesh || scene
}

/// An environment map, decoded and checked.
pub fn envmap(data: &[u8], format: EnvFormat) -> bool {
    viscut_render::envmap::decode_envmap(data, format).is_ok()
}

/// A scene file: parsed and checked; an accepted one is saved as TOML and must read
/// back as the same scene.
pub fn scene(data: &[u8]) -> bool {
    let Ok(text) = std::str::from_utf8(data) else {
        return false;
    };
    let path = Path::new("fuzz.toml");
    let base = Path::new("/nonexistent-viscut-fuzz");
    let folders = viscut_scene::folders::Folders::none();
    let Ok(s) = viscut_scene::scene::Scene::parse(text, path, base, &folders) else {
        return false;
    };
    let saved = s.to_toml();
    let again = viscut_scene::scene::Scene::parse(&saved, path, base, &folders)
        .unwrap_or_else(|e| panic!("a saved scene does not read back: {e}\n{saved}"));
    assert!(
        again.file == s.file || format!("{:?}", again.file) == format!("{:?}", s.file),
        "a saved scene reads back different:\n{saved}"
    );
    true
}

/// A data file: opened from memory with every check, then each of its cuts decoded.
pub fn data_file(data: &[u8]) -> bool {
    let Ok(f) =
        viscut_core::format::DataFile::from_bytes(Path::new("fuzz.vcut"), data.to_vec(), None)
    else {
        return false;
    };
    let big_h = f.params().directions.log2_n;
    let mut sets = vec![f.svc_streams()];
    sets.extend(f.vcf_streams());
    sets.extend(f.ground_streams());
    for s in sets {
        for i in 0..s.len() {
            s.cut(i)
                .to_cut(big_h)
                .expect("a checked data file's cuts decode");
        }
    }
    true
}

/// A vertex colour file.
pub fn vertex_colors(data: &[u8]) -> bool {
    viscut_render::compare::VertexColors::from_bytes(Path::new("fuzz.vcol"), data).is_ok()
}
