//! glTF 2.0 (`.gltf` with its buffers, or `.glb`) through the gltf crate: every
//! triangle primitive of every mesh instanced in the default scene (or every mesh when
//! there is no scene), with its node's world transform applied.

use std::path::Path;

use glam::{Mat3, Mat4, Vec3};

use crate::{MeshErrorKind, Raw};

pub(crate) fn read(path: &Path) -> Result<Raw, MeshErrorKind> {
    let gltf = gltf::Gltf::open(path).map_err(|e| match e {
        gltf::Error::Io(io) => MeshErrorKind::Io(io),
        other => MeshErrorKind::Parse(other.to_string()),
    })?;
    let base = path.parent().unwrap_or(Path::new("."));
    let buffers = gltf::import_buffers(&gltf.document, Some(base), gltf.blob.clone())
        .map_err(|e| MeshErrorKind::Parse(e.to_string()))?;
    let mut raw = Raw::default();
    let mut normals: Vec<[f32; 3]> = Vec::new();
    let mut all_normals = true;
    let mut add = |mesh: gltf::Mesh<'_>, m: Mat4, raw: &mut Raw| -> Result<(), MeshErrorKind> {
        let nm = Mat3::from_mat4(m).inverse().transpose();
        for prim in mesh.primitives() {
            if prim.mode() != gltf::mesh::Mode::Triangles {
                continue;
            }
            let reader = prim.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
            let Some(pos) = reader.read_positions() else {
                continue;
            };
            let first = raw.positions.len() as u64;
            for p in pos {
                let w = m.transform_point3(Vec3::from(p));
                raw.positions.push([w.x as f64, w.y as f64, w.z as f64]);
            }
            let count = raw.positions.len() as u64 - first;
            match reader.read_normals() {
                Some(ns) => {
                    normals.extend(ns.map(|n| (nm * Vec3::from(n)).normalize_or_zero().to_array()))
                }
                None => all_normals = false,
            }
            let idx: Vec<u64> = match reader.read_indices() {
                Some(i) => i.into_u32().map(|x| x as u64).collect(),
                None => (0..count).collect(),
            };
            if !idx.len().is_multiple_of(3) {
                return Err(MeshErrorKind::Parse(format!(
                    "mesh {:?} has {} indices, not a multiple of 3",
                    mesh.name().unwrap_or(""),
                    idx.len()
                )));
            }
            for t in idx.chunks_exact(3) {
                // Indices are local to the primitive; out-of-range ones stay out of range.
                raw.triangles.push(
                    [first + t[0], first + t[1], first + t[2]]
                        .map(|i| if i - first >= count { u64::MAX } else { i }),
                );
            }
        }
        Ok(())
    };
    fn walk<'a>(n: gltf::Node<'a>, parent: Mat4, out: &mut Vec<(gltf::Mesh<'a>, Mat4)>) {
        let m = parent * Mat4::from_cols_array_2d(&n.transform().matrix());
        if let Some(mesh) = n.mesh() {
            out.push((mesh, m));
        }
        for c in n.children() {
            walk(c, m, out);
        }
    }
    let mut instances = Vec::new();
    if let Some(scene) = gltf.default_scene().or_else(|| gltf.scenes().next()) {
        for n in scene.nodes() {
            walk(n, Mat4::IDENTITY, &mut instances);
        }
    } else {
        instances.extend(gltf.meshes().map(|m| (m, Mat4::IDENTITY)));
    }
    for (mesh, m) in instances {
        add(mesh, m, &mut raw)?;
    }
    if all_normals && normals.len() == raw.positions.len() {
        raw.normals = Some(normals);
    }
    Ok(raw)
}
