//! Wavefront OBJ through tobj: every model of the file, triangulated. Material
//! libraries are not read (viscut's materials come from the scene).

use crate::{MeshErrorKind, MeshLimits, Raw};

pub(crate) fn read(bytes: &[u8], limits: &MeshLimits) -> Result<Raw, MeshErrorKind> {
    let opts = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let mut reader = std::io::BufReader::new(bytes);
    let (models, _) =
        tobj::load_obj_buf(&mut reader, &opts, |_| Err(tobj::LoadError::OpenFileFailed))
            .map_err(|e| MeshErrorKind::Parse(e.to_string()))?;
    let mut raw = Raw::default();
    let mut normals = Vec::new();
    let mut all_normals = true;
    for m in models {
        let mesh = m.mesh;
        let base = raw.positions.len() as u64;
        limits.check_vertices(base + mesh.positions.len() as u64 / 3)?;
        for p in mesh.positions.chunks_exact(3) {
            raw.positions.push([p[0] as f64, p[1] as f64, p[2] as f64]);
        }
        if mesh.normals.len() == mesh.positions.len() {
            normals.extend(mesh.normals.chunks_exact(3).map(|n| [n[0], n[1], n[2]]));
        } else {
            all_normals = false;
        }
        for t in mesh.indices.chunks_exact(3) {
            raw.triangles
                .push([base + t[0] as u64, base + t[1] as u64, base + t[2] as u64]);
        }
    }
    if all_normals {
        raw.normals = Some(normals);
    }
    Ok(raw)
}
