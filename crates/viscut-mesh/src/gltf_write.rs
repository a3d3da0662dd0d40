//! Writing a baked scene as glTF 2.0 binary (`.glb`): one node and mesh per object,
//! in world coordinates, with each vertex's colour in `COLOR_0` (linear RGB, FLOAT
//! VEC3, as the specification stores vertex colours) and one unlit material
//! (`KHR_materials_unlit`), so that any glTF viewer shows the colours as they are.
//!
//! The JSON is made with serde_json and the GLB container (a 12-byte header, a JSON
//! chunk padded with spaces and a binary chunk padded with zeros, both to 4 bytes) by
//! hand: it is three fields and two lengths, and the gltf crate writes JSON only.

use glam::Vec3;
use serde_json::{Value, json};

use crate::MeshErrorKind;

/// One object's baked geometry and colours.
#[derive(Clone, Copy, Debug)]
pub struct BakedPart<'a> {
    /// The node's name.
    pub name: &'a str,
    /// World-space positions.
    pub positions: &'a [Vec3],
    /// Unit normals, one per position.
    pub normals: &'a [Vec3],
    /// Linear RGB in [0, 1], one per position.
    pub colors: &'a [Vec3],
    /// Counter-clockwise triangles.
    pub triangles: &'a [[u32; 3]],
}

/// The camera the scene was rendered with.
#[derive(Clone, Copy, Debug)]
pub struct BakedCamera {
    /// Eye position.
    pub position: Vec3,
    /// Point looked at.
    pub target: Vec3,
    /// Up direction.
    pub up: Vec3,
    /// Vertical field of view, radians.
    pub yfov: f32,
    /// Width over height.
    pub aspect: f32,
}

impl BakedCamera {
    /// The camera's node: placed by the inverse of its view, as glTF cameras look
    /// down their node's −Z with +Y up.
    fn node(&self) -> Option<Value> {
        let view = glam::camera::rh::view::look_at_mat4(self.position, self.target, self.up);
        let (_, r, t) = view.inverse().to_scale_rotation_translation();
        let ok = r.is_finite() && t.is_finite() && self.yfov > 0.0 && self.yfov < 3.1;
        ok.then(|| json!({"name": "Camera", "camera": 0, "rotation": r.to_array(), "translation": t.to_array()}))
    }

    fn json(&self) -> Value {
        let d = (self.target - self.position).length().max(1e-6);
        json!({
            "type": "perspective",
            "perspective": {"yfov": self.yfov, "aspectRatio": self.aspect.max(1e-3), "znear": 1e-3 * d}
        })
    }
}

const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const FLOAT: u32 = 5126;
const UNSIGNED_INT: u32 = 5125;

/// The bytes of a GLB file holding `parts`, seen by `camera`.
pub fn encode_glb(
    parts: &[BakedPart<'_>],
    camera: Option<BakedCamera>,
) -> Result<Vec<u8>, MeshErrorKind> {
    let mut out = Chunks::default();
    for (i, p) in parts.iter().enumerate() {
        out.part(i, p)?;
    }
    let Chunks {
        bin,
        views,
        accessors,
        meshes,
        mut nodes,
    } = out;
    if parts.is_empty() {
        return Err(MeshErrorKind::Parse("nothing to write: no parts".into()));
    }
    let mut roots: Vec<usize> = (0..parts.len()).collect();
    let mut cameras = Vec::new();
    if let Some(c) = camera
        && let Some(node) = c.node()
    {
        nodes.push(node);
        roots.push(parts.len());
        cameras.push(c.json());
    }
    let mut doc = json!({
        "asset": {"version": "2.0", "generator": concat!("viscut ", env!("CARGO_PKG_VERSION"))},
        "extensionsUsed": ["KHR_materials_unlit"],
        "scene": 0,
        "scenes": [{"nodes": roots}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": [{
            "name": "baked",
            "pbrMetallicRoughness": {"baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0},
            "extensions": {"KHR_materials_unlit": {}}
        }],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": bin.len()}],
    });
    if !cameras.is_empty() {
        doc["cameras"] = json!(cameras);
    }
    Ok(glb_container(&doc, bin))
}

/// The JSON arrays and the binary chunk being made.
#[derive(Default)]
struct Chunks {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
    meshes: Vec<Value>,
    nodes: Vec<Value>,
}

/// A vertex attribute's values, with its bounds where the accessor must carry them.
type Attribute = (Vec<Vec3>, Option<(Vec3, Vec3)>);

impl Chunks {
    /// Adds part `i`: its attributes, indices, mesh and node.
    fn part(&mut self, i: usize, p: &BakedPart<'_>) -> Result<(), MeshErrorKind> {
        let n = p.positions.len();
        if p.normals.len() != n || p.colors.len() != n || n == 0 || p.triangles.is_empty() {
            return Err(MeshErrorKind::Parse(format!(
                "part {i} ({}) has {n} positions, {} normals, {} colours and {} triangles",
                p.name,
                p.normals.len(),
                p.colors.len(),
                p.triangles.len()
            )));
        }
        if let Some(t) = p
            .triangles
            .iter()
            .find(|t| t.iter().any(|&k| k as usize >= n))
        {
            return Err(MeshErrorKind::Parse(format!(
                "part {i} ({}) has the triangle {t:?} over {n} vertices",
                p.name
            )));
        }
        let (lo, hi) = p.positions.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), v| (lo.min(*v), hi.max(*v)),
        );
        let clamp = |c: &Vec3| c.clamp(Vec3::ZERO, Vec3::ONE);
        let normal = |v: &Vec3| v.try_normalize().unwrap_or(Vec3::Y);
        let attrs: [Attribute; 3] = [
            (p.positions.to_vec(), Some((lo, hi))),
            (p.normals.iter().map(normal).collect(), None),
            (p.colors.iter().map(clamp).collect(), None),
        ];
        let first = self.accessors.len();
        for (data, bounds) in attrs {
            let view = push_view(
                &mut self.bin,
                &mut self.views,
                vec3_bytes(&data),
                Some(12),
                ARRAY_BUFFER,
            );
            let mut a = json!({
                "bufferView": view, "componentType": FLOAT, "count": n, "type": "VEC3"
            });
            if let Some((lo, hi)) = bounds {
                a["min"] = json!(lo.to_array());
                a["max"] = json!(hi.to_array());
            }
            self.accessors.push(a);
        }
        let idx: Vec<u8> = p
            .triangles
            .iter()
            .flatten()
            .flat_map(|k| k.to_le_bytes())
            .collect();
        let view = push_view(
            &mut self.bin,
            &mut self.views,
            idx,
            None,
            ELEMENT_ARRAY_BUFFER,
        );
        self.accessors.push(json!({
            "bufferView": view, "componentType": UNSIGNED_INT,
            "count": p.triangles.len() * 3, "type": "SCALAR"
        }));
        self.meshes.push(json!({
            "name": p.name,
            "primitives": [{
                "attributes": {"POSITION": first, "NORMAL": first + 1, "COLOR_0": first + 2},
                "indices": first + 3, "material": 0, "mode": 4
            }]
        }));
        self.nodes.push(json!({"name": p.name, "mesh": i}));
        Ok(())
    }
}

/// Appends `data` to the binary chunk (4-byte aligned) as a new buffer view.
fn push_view(
    bin: &mut Vec<u8>,
    views: &mut Vec<Value>,
    data: Vec<u8>,
    stride: Option<usize>,
    target: u32,
) -> usize {
    let offset = bin.len();
    let mut v =
        json!({"buffer": 0, "byteOffset": offset, "byteLength": data.len(), "target": target});
    if let Some(s) = stride {
        v["byteStride"] = json!(s);
    }
    bin.extend(data);
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    views.push(v);
    views.len() - 1
}

/// Little-endian f32 triples.
fn vec3_bytes(v: &[Vec3]) -> Vec<u8> {
    v.iter()
        .flat_map(|p| p.to_array())
        .flat_map(f32::to_le_bytes)
        .collect()
}

/// The GLB container around a JSON document and a binary chunk (each padded to 4
/// bytes, as the specification requires).
pub fn glb_container(doc: &Value, mut bin: Vec<u8>) -> Vec<u8> {
    let mut json = serde_json::to_vec(doc).expect("a JSON value serialises");
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    out.extend((json.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(json);
    out.extend((bin.len() as u32).to_le_bytes());
    out.extend(b"BIN\0");
    out.extend(bin);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{LoadOptions, MeshFormat, decode};

    #[test]
    fn a_baked_part_reads_back_with_its_colours() {
        let positions = [Vec3::ZERO, Vec3::X, Vec3::Z, Vec3::new(1.0, 0.0, 1.0)];
        let normals = [Vec3::Y; 4];
        let colors = [
            Vec3::new(0.1, 0.2, 0.3),
            Vec3::new(0.4, 0.5, 0.6),
            Vec3::new(0.7, 0.8, 0.9),
            Vec3::new(2.0, -1.0, 0.5),
        ];
        let triangles = [[0, 2, 1], [1, 2, 3]];
        let part = BakedPart {
            name: "quad",
            positions: &positions,
            normals: &normals,
            colors: &colors,
            triangles: &triangles,
        };
        let cam = BakedCamera {
            position: Vec3::new(3.0, 2.0, 1.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            yfov: 0.7,
            aspect: 1.5,
        };
        let glb = encode_glb(&[part], Some(cam)).unwrap();
        assert_eq!(glb.len() % 4, 0);
        let l = decode(&glb, MeshFormat::Gltf, None, &LoadOptions::default()).unwrap();
        assert_eq!(l.mesh.positions, positions);
        let a = l.albedo.expect("COLOR_0 is read back");
        assert_eq!(a[0], colors[0]);
        assert_eq!(a[3], Vec3::new(1.0, 0.0, 0.5), "clamped to [0, 1]");
        let scene = crate::gltf_scene::decode_scene(&glb, None).unwrap();
        assert!(scene.materials[0].unlit);
        assert_eq!(scene.nodes[0].name, "quad");
        assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
        let c = scene.camera.expect("the camera is written");
        assert!((c.position - cam.position).length() < 1e-5);
        assert!(c.forward.dot(-cam.position.normalize()) > 0.99999);
        assert!((c.yfov_degrees - 0.7f32.to_degrees()).abs() < 1e-4);
        assert!(encode_glb(&[], None).is_err());
    }
}
