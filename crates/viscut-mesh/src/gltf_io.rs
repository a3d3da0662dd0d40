//! glTF 2.0 (`.gltf` with its buffers, or `.glb`) through the gltf crate: every
//! triangle primitive of every mesh instanced in the default scene (or every mesh when
//! there is no scene), with its node's world transform applied.
//!
//! The gltf crate parses the JSON and the GLB container; everything it would trust is
//! checked first ([`crate::gltf_check`]: references, buffers, accessors), and here:
//! the node hierarchy is a forest, as the specification requires: no node has two
//! parents and no scene root has one, so a walk visits each node once (no cycle, no
//! exponential instancing) and is iterative (no stack overflow on deep chains).

use std::path::Path;

use glam::{Mat3, Mat4, Vec3};
use gltf::mesh::Semantic;

use crate::gltf_check::{Role, buffer_data, check_accessor, check_references};
use crate::{MeshErrorKind, MeshLimits, Raw};

fn parse_err(m: String) -> MeshErrorKind {
    MeshErrorKind::Parse(m)
}

/// A parsed glTF whose references, node forest and buffers are checked.
pub(crate) struct Checked {
    /// The document.
    pub document: gltf::Document,
    /// Every buffer's bytes.
    pub buffers: Vec<Vec<u8>>,
}

/// Parses and checks a glTF or GLB file's bytes; `base` is its folder (external
/// buffers are refused without one).
pub(crate) fn open(bytes: &[u8], base: Option<&Path>) -> Result<Checked, MeshErrorKind> {
    let gltf::Gltf { document, blob } =
        gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| parse_err(e.to_string()))?;
    let root = document.into_json();
    check_references(&root)?;
    let document = gltf::Document::from_json(root).map_err(|e| parse_err(e.to_string()))?;
    let buffers = buffer_data(&document, blob, base)?;
    Ok(Checked { document, buffers })
}

/// Reads a glTF or GLB file's bytes: every mesh instance with its world transform, or
/// only node `node`'s mesh with the rotation and scale of its world transform (its
/// translation is the object's). `base` is its folder (external buffers and images
/// are refused without one).
pub(crate) fn read(
    bytes: &[u8],
    base: Option<&Path>,
    limits: &MeshLimits,
    node: Option<usize>,
) -> Result<Raw, MeshErrorKind> {
    let c = open(bytes, base)?;
    let mut instances = instances(&c.document)?;
    if let Some(n) = node {
        let Some(one) = instances.iter().find(|i| i.node == Some(n)) else {
            return Err(parse_err(format!(
                "node {n} is not a node with a mesh in the scene"
            )));
        };
        instances = vec![one.without_translation()];
    }
    read_instances(&c, base, limits, &instances)
}

/// The geometry of `instances` (placed by their world transforms) of a checked file.
pub(crate) fn read_instances(
    c: &Checked,
    base: Option<&Path>,
    limits: &MeshLimits,
    instances: &[Instance<'_>],
) -> Result<Raw, MeshErrorKind> {
    let buffers = &c.buffers;
    let prims: Vec<_> = instances
        .iter()
        .flat_map(|i| i.mesh.primitives())
        .filter(|p| p.mode() == gltf::mesh::Mode::Triangles)
        .collect();
    let fold = !prims
        .iter()
        .all(|p| p.material().index() == prims.first().and_then(|q| q.material().index()));
    let mut out = Gathered {
        raw: Raw::default(),
        normals: Vec::new(),
        all_normals: true,
        albedo: crate::gltf_albedo::Albedo::new(base, fold),
    };
    let mut skipped = 0usize;
    for inst in instances {
        let m = inst.world;
        let nm = Mat3::from_mat4(m).inverse().transpose();
        for prim in inst.mesh.primitives() {
            if prim.mode() != gltf::mesh::Mode::Triangles {
                skipped += 1;
                continue;
            }
            primitive(&prim, buffers, limits, (m, nm), &mut out)?;
        }
    }
    let mut raw = out.raw;
    if skipped > 0 {
        raw.warnings.push(format!(
            "skipped {skipped} primitives that are not triangles (points, lines or strips)"
        ));
    }
    if out.all_normals && out.normals.len() == raw.positions.len() {
        raw.normals = Some(out.normals);
    }
    raw.albedo = out.albedo.finish(raw.positions.len());
    Ok(raw)
}

/// What the primitives read so far made: geometry, normals, and whether every
/// primitive had normals.
struct Gathered {
    raw: Raw,
    normals: Vec<[f32; 3]>,
    all_normals: bool,
    albedo: crate::gltf_albedo::Albedo,
}

/// One mesh instance: the node holding it (none when the file has no scene) and its
/// world transform.
#[derive(Clone)]
pub(crate) struct Instance<'a> {
    /// The node.
    pub node: Option<usize>,
    /// Its mesh.
    pub mesh: gltf::Mesh<'a>,
    /// Its world transform.
    pub world: Mat4,
}

impl Instance<'_> {
    /// The same instance with the rotation and scale of its world transform only: the
    /// geometry of its object, whose translation is the node's.
    pub(crate) fn without_translation(&self) -> Self {
        let mut one = self.clone();
        one.world.w_axis = glam::Vec4::W;
        one
    }
}

/// Every mesh instance of the default scene (or of the first, or every mesh when there
/// is no scene) with its world transform, after checking that the nodes form a forest.
pub(crate) fn instances(doc: &gltf::Document) -> Result<Vec<Instance<'_>>, MeshErrorKind> {
    let nodes: Vec<gltf::Node<'_>> = doc.nodes().collect();
    let mut parent = vec![None::<usize>; nodes.len()];
    for n in &nodes {
        for c in n.children() {
            if let Some(p) = parent[c.index()] {
                return Err(parse_err(format!(
                    "node {} is a child of nodes {p} and {}; glTF node hierarchies are trees",
                    c.index(),
                    n.index()
                )));
            }
            parent[c.index()] = Some(n.index());
        }
    }
    let Some(scene) = doc.default_scene().or_else(|| doc.scenes().next()) else {
        return Ok(doc
            .meshes()
            .map(|mesh| Instance {
                node: None,
                mesh,
                world: Mat4::IDENTITY,
            })
            .collect());
    };
    let mut out = Vec::new();
    let mut stack = Vec::new();
    for root in scene.nodes() {
        if let Some(p) = parent[root.index()] {
            return Err(parse_err(format!(
                "node {} is a root of scene {} and a child of node {p}",
                root.index(),
                scene.index()
            )));
        }
        stack.push((root, Mat4::IDENTITY));
    }
    // Each node has at most one parent and roots have none, so every node is pushed at
    // most once per root it descends from, and roots are distinct trees.
    let mut seen = vec![false; nodes.len()];
    // Depth first, children in their order: instances come out in the file's order.
    stack.reverse();
    while let Some((n, parent_m)) = stack.pop() {
        if std::mem::replace(&mut seen[n.index()], true) {
            return Err(parse_err(format!(
                "node {} is listed twice in the scene",
                n.index()
            )));
        }
        let m = parent_m * Mat4::from_cols_array_2d(&n.transform().matrix());
        if !m.is_finite() {
            return Err(parse_err(format!(
                "node {} has a world transform that is not finite",
                n.index()
            )));
        }
        if let Some(mesh) = n.mesh() {
            out.push(Instance {
                node: Some(n.index()),
                mesh,
                world: m,
            });
        }
        let children: Vec<_> = n.children().map(|c| (c, m)).collect();
        stack.extend(children.into_iter().rev());
    }
    Ok(out)
}

/// Adds one triangle primitive placed by `(m, nm)`, its node's world transform and
/// the normals' transform.
fn primitive(
    prim: &gltf::Primitive<'_>,
    buffers: &[Vec<u8>],
    limits: &MeshLimits,
    (m, nm): (Mat4, Mat3),
    out: &mut Gathered,
) -> Result<(), MeshErrorKind> {
    let Some(pos) = prim.get(&Semantic::Positions) else {
        return Ok(());
    };
    let raw = &mut out.raw;
    check_accessor(&pos, Role::Position, buffers, limits)?;
    limits.check_vertices(raw.positions.len() as u64 + pos.count() as u64)?;
    let normal = prim.get(&Semantic::Normals);
    if let Some(n) = &normal {
        check_accessor(n, Role::Normal, buffers, limits)?;
    }
    let indices = prim.indices();
    if let Some(i) = &indices {
        check_accessor(i, Role::Indices, buffers, limits)?;
    }
    let reader = prim.reader(|b| buffers.get(b.index()).map(|d| &d[..]));
    let unreadable = |what: &str| parse_err(format!("cannot read the {what} of a primitive"));
    let first = raw.positions.len() as u64;
    for p in reader
        .read_positions()
        .ok_or_else(|| unreadable("positions"))?
    {
        let w = m.transform_point3(Vec3::from(p));
        raw.positions.push([w.x as f64, w.y as f64, w.z as f64]);
    }
    let count = raw.positions.len() as u64 - first;
    match (&normal, reader.read_normals()) {
        (Some(n), Some(ns)) if n.count() as u64 == count => {
            out.normals
                .extend(ns.map(|n| (nm * Vec3::from(n)).normalize_or_zero().to_array()));
        }
        _ => out.all_normals = false,
    }
    let idx: Vec<u64> = match (&indices, reader.read_indices()) {
        (Some(_), Some(i)) => i.into_u32().map(u64::from).collect(),
        (Some(_), None) => return Err(unreadable("indices")),
        (None, _) => (0..count).collect(),
    };
    if !idx.len().is_multiple_of(3) {
        return Err(parse_err(format!(
            "a primitive has {} indices, not a multiple of 3",
            idx.len()
        )));
    }
    limits.check_triangles(raw.triangles.len() as u64 + idx.len() as u64 / 3)?;
    out.albedo.primitive(prim, &reader, buffers, limits)?;
    for t in idx.chunks_exact(3) {
        // Indices are local to the primitive: an index past its own vertices is out of
        // range even where the mesh as a whole has that many.
        if let Some(&index) = t.iter().find(|&&i| i >= count) {
            return Err(MeshErrorKind::IndexOutOfRange {
                triangle: raw.triangles.len(),
                index,
                count: count as usize,
            });
        }
        raw.triangles
            .push([first + t[0], first + t[1], first + t[2]]);
    }
    Ok(())
}
