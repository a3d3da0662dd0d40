//! PLY (ASCII and binary, either endianness) through ply-rs: the `vertex` element's
//! x, y, z (and nx, ny, nz when present) and the `face` element's index list
//! (`vertex_indices` or `vertex_index`), polygons split into fans.

use std::path::Path;

use ply_rs::parser::Parser;
use ply_rs::ply::{DefaultElement, Property};

use crate::{MeshErrorKind, Raw};

fn scalar(p: Option<&Property>) -> Option<f64> {
    Some(match p? {
        Property::Char(v) => *v as f64,
        Property::UChar(v) => *v as f64,
        Property::Short(v) => *v as f64,
        Property::UShort(v) => *v as f64,
        Property::Int(v) => *v as f64,
        Property::UInt(v) => *v as f64,
        Property::Float(v) => *v as f64,
        Property::Double(v) => *v,
        _ => return None,
    })
}

fn list(p: &Property) -> Option<Vec<i64>> {
    Some(match p {
        Property::ListChar(v) => v.iter().map(|x| *x as i64).collect(),
        Property::ListUChar(v) => v.iter().map(|x| *x as i64).collect(),
        Property::ListShort(v) => v.iter().map(|x| *x as i64).collect(),
        Property::ListUShort(v) => v.iter().map(|x| *x as i64).collect(),
        Property::ListInt(v) => v.iter().map(|x| *x as i64).collect(),
        Property::ListUInt(v) => v.iter().map(|x| *x as i64).collect(),
        _ => return None,
    })
}

pub(crate) fn read(path: &Path) -> Result<Raw, MeshErrorKind> {
    let f = std::fs::File::open(path)?;
    let mut r = std::io::BufReader::new(f);
    let ply = Parser::<DefaultElement>::new()
        .read_ply(&mut r)
        .map_err(|e| MeshErrorKind::Parse(e.to_string()))?;
    let verts = ply
        .payload
        .get("vertex")
        .ok_or_else(|| MeshErrorKind::Parse("no vertex element".into()))?;
    let mut raw = Raw::default();
    let mut normals = Vec::with_capacity(verts.len());
    for (i, v) in verts.iter().enumerate() {
        let c = |k: &str| {
            scalar(v.get(k))
                .ok_or_else(|| MeshErrorKind::Parse(format!("vertex {i} has no scalar {k}")))
        };
        raw.positions.push([c("x")?, c("y")?, c("z")?]);
        if let (Some(x), Some(y), Some(z)) = (
            scalar(v.get("nx")),
            scalar(v.get("ny")),
            scalar(v.get("nz")),
        ) {
            normals.push([x as f32, y as f32, z as f32]);
        }
    }
    if normals.len() == raw.positions.len() {
        raw.normals = Some(normals);
    }
    let faces = ply.payload.get("face").map(|f| f.as_slice()).unwrap_or(&[]);
    for (fi, f) in faces.iter().enumerate() {
        let idx = f
            .get("vertex_indices")
            .or_else(|| f.get("vertex_index"))
            .and_then(list)
            .ok_or_else(|| MeshErrorKind::Parse(format!("face {fi} has no vertex_indices list")))?;
        if let Some(neg) = idx.iter().find(|i| **i < 0) {
            return Err(MeshErrorKind::IndexOutOfRange {
                triangle: fi,
                index: *neg as u64,
                count: raw.positions.len(),
            });
        }
        for k in 1..idx.len().saturating_sub(1) {
            raw.triangles
                .push([idx[0] as u64, idx[k] as u64, idx[k + 1] as u64]);
        }
    }
    Ok(raw)
}
