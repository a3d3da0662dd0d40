//! A glTF file as a scene: its mesh nodes, materials and camera, for making one rigid
//! object per node (the scene crate does that); each node's geometry is then read
//! with [`crate::LoadOptions::gltf_node`].
//!
//! What viscut does not draw is named, one warning line per feature, never dropped
//! silently: extensions other than `KHR_materials_unlit`, normal, occlusion, emissive
//! and metallic-roughness textures, alpha modes other than opaque, skins, morph
//! targets, animations, orthographic cameras, primitives that are not triangles.

use std::path::Path;

use glam::{Mat3, Vec3};

use crate::gltf_io::{Checked, instances, open, read_instances};
use crate::{MeshError, MeshErrorKind};

/// A glTF file's scene.
#[derive(Clone, Debug)]
pub struct GltfScene {
    /// The nodes of the default scene that hold a mesh, in the file's order.
    pub nodes: Vec<GltfNode>,
    /// The file's materials, by index.
    pub materials: Vec<GltfMaterial>,
    /// The first perspective camera of the scene, if any.
    pub camera: Option<GltfCamera>,
    /// What the file has that viscut does not draw, one line each.
    pub warnings: Vec<String>,
}

/// A node holding a mesh.
#[derive(Clone, Debug)]
pub struct GltfNode {
    /// The node's index.
    pub index: usize,
    /// Its name: the node's, else its mesh's name and the node's index, else
    /// `node<index>`; made unique within the scene by appending `#<index>`.
    pub name: String,
    /// Its mesh's index (nodes with the same mesh and the same rotation and scale
    /// have the same geometry, and share their precomputed data).
    pub mesh: usize,
    /// The translation of its world transform.
    pub translation: Vec3,
    /// The rotation and scale of its world transform.
    pub linear: Mat3,
    /// The material viscut gives it.
    pub material: NodeMaterial,
    /// World-space bounds (min, max) of its vertices.
    pub bounds: (Vec3, Vec3),
    /// Whether its mesh has a per-vertex albedo of its own: a base-colour texture or
    /// vertex colours.
    pub has_albedo: bool,
}

/// Which material a node's object takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NodeMaterial {
    /// All its triangle primitives use this material (`None`: the default material).
    Single(Option<usize>),
    /// They use several: the metallic and roughness of the one with the most
    /// triangles, with a white base colour; each primitive's base colour goes into its
    /// vertices' albedo.
    Mixed {
        /// The material of the primitive with the most triangles.
        largest: Option<usize>,
    },
}

/// A metallic-roughness material's factors.
#[derive(Clone, Debug, PartialEq)]
pub struct GltfMaterial {
    /// Its name.
    pub name: Option<String>,
    /// `baseColorFactor` (RGB; alpha is not used).
    pub base_color: [f32; 3],
    /// `metallicFactor`.
    pub metallic: f32,
    /// `roughnessFactor`.
    pub roughness: f32,
    /// Whether it is `KHR_materials_unlit`.
    pub unlit: bool,
}

impl GltfMaterial {
    /// The specification's default material (metallic 1, roughness 1, white).
    pub const DEFAULT: Self = Self {
        name: None,
        base_color: [1.0; 3],
        metallic: 1.0,
        roughness: 1.0,
        unlit: false,
    };
}

/// A perspective camera placed by its node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GltfCamera {
    /// Eye position.
    pub position: Vec3,
    /// Viewing direction (the node's −Z).
    pub forward: Vec3,
    /// Up (the node's +Y).
    pub up: Vec3,
    /// Vertical field of view, degrees.
    pub yfov_degrees: f32,
}

/// Reads a glTF file's scene description (not yet its geometry).
pub fn read_scene(path: &Path) -> Result<GltfScene, MeshError> {
    let err = |kind| MeshError {
        path: path.to_path_buf(),
        kind,
    };
    let bytes = std::fs::read(path).map_err(|e| err(MeshErrorKind::Io(e)))?;
    let base = path.parent().map(|p| {
        if p.as_os_str().is_empty() {
            Path::new(".")
        } else {
            p
        }
    });
    decode_scene(&bytes, base).map_err(err)
}

/// [`read_scene`] from bytes in memory; `base` is the folder external buffers are
/// looked up in.
pub fn decode_scene(bytes: &[u8], base: Option<&Path>) -> Result<GltfScene, MeshErrorKind> {
    let checked = open(bytes, base)?;
    let all = instances(&checked.document)?;
    let mut warnings = unsupported(&checked.document);
    // Every mesh's geometry, vertex colours and textures are read and prepared once
    // here (with the rotation and scale of its first node), so that a broken part is
    // refused when the scene is opened, not when it is first drawn; a mesh without a
    // triangle is left out with a warning. Together the parts stay within one mesh's
    // limit, as a single-mesh read of the file would.
    let limits = crate::MeshLimits::DEFAULT;
    let mut meshes: std::collections::HashMap<usize, Option<u64>> = Default::default();
    let mut total = 0u64;
    let mut nodes = Vec::new();
    for inst in &all {
        let Some(index) = inst.node else { continue };
        let vertices = match meshes.get(&inst.mesh.index()) {
            Some(v) => *v,
            None => {
                let v = mesh_vertices(&checked, base, &limits, inst)?;
                meshes.insert(inst.mesh.index(), v);
                v
            }
        };
        let Some(vertices) = vertices else {
            warnings.push(format!(
                "node {index} ({}) has no triangles and is left out",
                inst.mesh.name().unwrap_or("unnamed mesh")
            ));
            continue;
        };
        total += vertices;
        limits.check_vertices(total)?;
        nodes.push(node(
            &checked.document,
            index,
            &inst.mesh,
            inst.world,
            &checked.buffers,
        )?);
    }
    let document = &checked.document;
    let mut camera = None;
    if let Some(scene) = document
        .default_scene()
        .or_else(|| document.scenes().next())
    {
        camera = first_camera(&scene, &mut warnings);
    }
    if nodes.is_empty() {
        return Err(MeshErrorKind::Parse(
            "the scene has no node with a mesh".into(),
        ));
    }
    unique_names(&mut nodes);
    let materials = document.materials().map(material).collect();
    Ok(GltfScene {
        nodes,
        materials,
        camera,
        warnings,
    })
}

/// The vertex count of a mesh instance, read and prepared as an object's would be
/// (its rotation and scale, not its translation), or `None` when it has no triangle.
fn mesh_vertices(
    c: &Checked,
    base: Option<&Path>,
    limits: &crate::MeshLimits,
    inst: &crate::gltf_io::Instance<'_>,
) -> Result<Option<u64>, MeshErrorKind> {
    let raw = read_instances(c, base, limits, &[inst.without_translation()])?;
    if raw.triangles.is_empty() {
        return Ok(None);
    }
    let options = crate::LoadOptions {
        normals: crate::NormalMode::File,
        ..crate::LoadOptions::default()
    };
    match crate::build(raw, &options) {
        Ok(l) => Ok(Some(l.mesh.positions.len() as u64)),
        Err(MeshErrorKind::NoTriangles(_)) => Ok(None),
        Err(e) => Err(e),
    }
}

/// One mesh node's description.
fn node(
    doc: &gltf::Document,
    index: usize,
    mesh: &gltf::Mesh<'_>,
    world: glam::Mat4,
    buffers: &[Vec<u8>],
) -> Result<GltfNode, MeshErrorKind> {
    let n = doc.nodes().nth(index).expect("instances name real nodes");
    let name = match (n.name(), mesh.name()) {
        (Some(s), _) if !s.trim().is_empty() => s.to_string(),
        (_, Some(m)) if !m.trim().is_empty() => format!("{m}.{index}"),
        _ => format!("node{index}"),
    };
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    let mut counts: Vec<(Option<usize>, usize)> = Vec::new();
    let mut has_albedo = false;
    for p in mesh.primitives() {
        if p.mode() != gltf::mesh::Mode::Triangles {
            continue;
        }
        if let Some(pos) = p.get(&gltf::mesh::Semantic::Positions) {
            crate::gltf_check::check_accessor(
                &pos,
                crate::gltf_check::Role::Position,
                buffers,
                &crate::MeshLimits::DEFAULT,
            )?;
            let r = p.reader(|b| buffers.get(b.index()).map(|d| &d[..]));
            for q in r.read_positions().into_iter().flatten() {
                let w = world.transform_point3(Vec3::from(q));
                lo = lo.min(w);
                hi = hi.max(w);
            }
        }
        let tris = p.indices().map_or_else(
            || {
                p.get(&gltf::mesh::Semantic::Positions)
                    .map_or(0, |a| a.count())
            },
            |i| i.count(),
        ) / 3;
        counts.push((p.material().index(), tris));
        has_albedo |= p.get(&gltf::mesh::Semantic::Colors(0)).is_some()
            || p.material()
                .pbr_metallic_roughness()
                .base_color_texture()
                .is_some();
    }
    let largest = counts.iter().max_by_key(|c| c.1).and_then(|c| c.0);
    let material = if counts
        .iter()
        .all(|c| c.0 == counts.first().and_then(|d| d.0))
    {
        NodeMaterial::Single(counts.first().and_then(|c| c.0))
    } else {
        NodeMaterial::Mixed { largest }
    };
    Ok(GltfNode {
        index,
        name,
        mesh: mesh.index(),
        translation: world.w_axis.truncate(),
        linear: Mat3::from_mat4(world),
        material,
        bounds: (lo, hi),
        has_albedo,
    })
}

/// Appends `#<index>` to names that repeat (and `#` again while that is taken).
fn unique_names(nodes: &mut [GltfNode]) {
    let mut count = std::collections::HashMap::<String, usize>::new();
    for n in nodes.iter() {
        *count.entry(n.name.clone()).or_default() += 1;
    }
    let mut taken: std::collections::HashSet<String> = nodes
        .iter()
        .filter(|n| count[&n.name] == 1)
        .map(|n| n.name.clone())
        .collect();
    for n in nodes.iter_mut() {
        if count[&n.name] > 1 {
            let mut name = format!("{}#{}", n.name, n.index);
            while taken.contains(&name) {
                name.push('#');
            }
            taken.insert(name.clone());
            n.name = name;
        }
    }
}

/// A material's factors.
fn material(m: gltf::Material<'_>) -> GltfMaterial {
    let pbr = m.pbr_metallic_roughness();
    let c = pbr.base_color_factor();
    let unit = |x: f32| {
        if x.is_finite() {
            x.clamp(0.0, 1.0)
        } else {
            1.0
        }
    };
    GltfMaterial {
        name: m.name().map(str::to_string),
        base_color: [unit(c[0]), unit(c[1]), unit(c[2])],
        metallic: unit(pbr.metallic_factor()),
        roughness: unit(pbr.roughness_factor()),
        unlit: m.unlit(),
    }
}

/// The first perspective camera in the scene's nodes.
fn first_camera(scene: &gltf::Scene<'_>, warnings: &mut Vec<String>) -> Option<GltfCamera> {
    let mut stack: Vec<(gltf::Node<'_>, glam::Mat4)> =
        scene.nodes().map(|n| (n, glam::Mat4::IDENTITY)).collect();
    stack.reverse();
    let mut orthographic = 0;
    let mut budget = 1usize << 20;
    while let Some((n, parent)) = stack.pop() {
        budget = budget.checked_sub(1)?;
        let m = parent * glam::Mat4::from_cols_array_2d(&n.transform().matrix());
        if let Some(c) = n.camera() {
            match c.projection() {
                gltf::camera::Projection::Perspective(p) => {
                    let yfov = p.yfov().to_degrees();
                    let forward = m.transform_vector3(Vec3::NEG_Z).normalize_or_zero();
                    let up = m.transform_vector3(Vec3::Y).normalize_or_zero();
                    let position = m.w_axis.truncate();
                    if forward != Vec3::ZERO
                        && up != Vec3::ZERO
                        && position.is_finite()
                        && (1.0..179.0).contains(&yfov)
                    {
                        return Some(GltfCamera {
                            position,
                            forward,
                            up,
                            yfov_degrees: yfov,
                        });
                    }
                    warnings.push(format!(
                        "camera {} of node {} cannot be used (a degenerate transform or field of view); using a framing camera",
                        c.index(),
                        n.index()
                    ));
                }
                gltf::camera::Projection::Orthographic(_) => orthographic += 1,
            }
        }
        let children: Vec<_> = n.children().map(|c| (c, m)).collect();
        stack.extend(children.into_iter().rev());
    }
    if orthographic > 0 {
        warnings.push(format!(
            "{orthographic} orthographic cameras: viscut draws perspective only; using a framing camera"
        ));
    }
    None
}

/// A test of a material, and what to say of the materials it finds.
type MaterialCheck<'a> = (&'a dyn Fn(&gltf::Material<'_>) -> bool, &'a str);

/// One warning line per feature of the file that viscut does not draw.
fn unsupported(doc: &gltf::Document) -> Vec<String> {
    let mut w = Vec::new();
    for e in doc.extensions_used() {
        if e != "KHR_materials_unlit" {
            w.push(format!("extension {e} is not supported and is ignored"));
        }
    }
    material_warnings(doc, &mut w);
    let skins = doc.skins().count();
    if skins > 0 {
        w.push(format!(
            "{skins} skins: meshes are drawn in their bind pose"
        ));
    }
    let morphs = doc
        .meshes()
        .filter(|m| m.primitives().any(|p| p.morph_targets().next().is_some()))
        .count();
    if morphs > 0 {
        w.push(format!(
            "{morphs} meshes have morph targets: drawn without them"
        ));
    }
    let anims = doc.animations().count();
    if anims > 0 {
        w.push(format!("{anims} animations: the scene is drawn at rest"));
    }
    let scenes = doc.scenes().count();
    if scenes > 1 {
        w.push(format!(
            "{scenes} scenes: only the default (or first) one is read"
        ));
    }
    let lines = doc
        .meshes()
        .flat_map(|m| m.primitives())
        .filter(|p| p.mode() != gltf::mesh::Mode::Triangles)
        .count();
    if lines > 0 {
        w.push(format!(
            "{lines} primitives are not triangles (points, lines or strips) and are skipped"
        ));
    }
    w
}

/// One warning line per material feature viscut does not draw, naming the first
/// material that has it.
fn material_warnings(doc: &gltf::Document, w: &mut Vec<String>) {
    let count = |f: &dyn Fn(&gltf::Material<'_>) -> bool| {
        let hits: Vec<_> = doc.materials().filter(|m| f(m)).collect();
        hits.first().map(|m| {
            let name = m.name().map_or_else(
                || format!("material {}", m.index().unwrap_or(0)),
                |n| format!("\"{n}\""),
            );
            (hits.len(), name)
        })
    };
    let checks: [MaterialCheck<'_>; 5] = [
        (
            &|m| m.normal_texture().is_some(),
            "have normal maps; viscut shades with the mesh's vertex normals",
        ),
        (
            &|m| m.occlusion_texture().is_some(),
            "have occlusion textures; viscut computes the occlusion itself",
        ),
        (
            &|m| m.emissive_texture().is_some() || m.emissive_factor() != [0.0; 3],
            "are emissive; emission is not drawn",
        ),
        (
            &|m| {
                m.pbr_metallic_roughness()
                    .metallic_roughness_texture()
                    .is_some()
            },
            "have metallic-roughness textures; their factors are used",
        ),
        (
            &|m| m.alpha_mode() != gltf::material::AlphaMode::Opaque,
            "are transparent or masked (alphaMode); they are drawn opaque",
        ),
    ];
    for (f, what) in checks {
        if let Some((n, first)) = count(f) {
            w.push(format!("{n} materials {what} (first: {first})"));
        }
    }
}
