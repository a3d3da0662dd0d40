//! A glTF file as a scene: every node of its default scene that holds a mesh becomes
//! one rigid object (`mesh` = the file, `node` = its index, `translation` = the node's
//! world translation, its rotation and scale applied to the geometry), with the node's
//! material mapped onto viscut's BRDFs; the file's perspective camera is the scene's,
//! else the objects are framed.
//!
//! # Materials
//!
//! glTF's metallic-roughness model is [`Brdf::MetallicRoughness`] (the specification's
//! appendix B) with the factors as they are; roughness below
//! [`viscut_core::brdf::MIN_ROUGHNESS`] is raised to it (with a warning). A
//! `KHR_materials_unlit` material is [`Brdf::Unlit`]. The base-colour texture and
//! `COLOR_0` are sampled at the vertices into a per-vertex albedo that multiplies the
//! base colour ([`viscut_mesh::gltf_scene`]); what is not drawn (normal maps, emission,
//! transmission, …) is named in one warning line each. A node whose primitives use
//! several materials takes the metallic and roughness of its largest primitive, and
//! each primitive's base colour goes into its vertices' albedo.
//!
//! # The ground (rule)
//!
//! A part is *floor-like* when it is flat (its height is at most 1% of its larger
//! horizontal extent), lies at the bottom (its top is at most 1% of the scene's size
//! above the lowest point of every other part), and covers the middle of the others
//! (their bounding box's centre, seen from above, lies inside its own). The largest
//! floor-like part becomes the scene's ground: a viscut `ground` of its larger
//! horizontal extent, 129 vertices a side, at its top, centred on it, with its material
//! and, when it has a texture or vertex colours, their albedo seen from above
//! (`albedo_from`, [`viscut_mesh::transfer`]). Without one, a ground three times the
//! scene's larger horizontal extent is put under the scene's bounding box, unless the
//! caller asks for none (`--no-ground`) or every material is unlit (a baked scene,
//! `viscut render --bake`: nothing in it is lit, so it is tone-mapped by clamping, to
//! show its colours as they are, and precomputed at the lightest settings, N = 2^10
//! and 2 × 6 × 2 × 2 field points, since no shadow is drawn).

use std::path::{Path, PathBuf};

use glam::Vec3;
use viscut_core::brdf::{Brdf, Lambert, MIN_ROUGHNESS, MetallicRoughness, Unlit};
use viscut_mesh::NormalMode;
use viscut_mesh::gltf_scene::{GltfMaterial, GltfNode, GltfScene, NodeMaterial, read_scene};
use viscut_render::image_io::Tonemap;

use crate::folders::Folders;
use crate::object::{AlbedoSource, GroundSpec, ObjectSpec, PrimitiveSpec};
use crate::scene::{Scene, SceneError};
use crate::spec::{CameraSpec, SceneFile};

/// Grid vertices per side of a ground made for a glTF scene.
pub const GLTF_GROUND_RESOLUTION: u32 = 129;

/// Whether a ground is added to a glTF scene.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum GroundChoice {
    /// The scene's floor-like part, else one under its bounding box (default).
    #[default]
    Auto,
    /// No ground (a floor-like part stays an ordinary object).
    None,
}

/// The scene of a glTF file, with what was not carried over, one warning each.
pub fn scene_from_gltf(
    path: &Path,
    ground: GroundChoice,
    folders: &Folders,
) -> Result<(Scene, Vec<String>), SceneError> {
    let fail = |m: String| SceneError {
        file: path.to_path_buf(),
        line: None,
        key: None,
        message: m,
    };
    let g = read_scene(path).map_err(|e| fail(e.kind.to_string()))?;
    let mut warnings = g.warnings.clone();
    let file_name = PathBuf::from(path.file_name().ok_or_else(|| fail("not a file".into()))?);
    let floor = match ground {
        GroundChoice::Auto => floor_like(&g.nodes),
        GroundChoice::None => None,
    };
    let mut objects = Vec::new();
    for (k, n) in g.nodes.iter().enumerate() {
        let (material, albedo_note) = node_material(&g, n, &mut warnings);
        if Some(k) == floor {
            let mut g = ground_object(&n.name, n.bounds, material);
            g.albedo_from = albedo_note.then(|| AlbedoSource {
                mesh: file_name.clone(),
                node: Some(n.index),
                translation: n.translation.to_array(),
            });
            objects.push(g);
            continue;
        }
        objects.push(ObjectSpec {
            name: Some(n.name.clone()),
            mesh: Some(file_name.clone()),
            primitive: None,
            fit: None,
            weld: None,
            // Exporters write the normals they mean (hard edges split, seams shared).
            normals: Some(NormalMode::File),
            node: Some(n.index),
            file_albedo: true,
            albedo_from: None,
            translation: n.translation.to_array(),
            rotation: None,
            material,
        });
    }
    // An all-unlit scene (a baked one) holds display colours: nothing in it is lit, so
    // it gets no ground of viscut's making, and its colours are shown by clamping.
    let unlit = objects.iter().all(|o| matches!(o.material, Brdf::Unlit(_)));
    if ground == GroundChoice::Auto && floor.is_none() && !unlit {
        let (lo, hi) = scene_bounds(&g.nodes);
        let size = 3.0 * (hi.x - lo.x).max(hi.z - lo.z).max(1e-3);
        let bounds = (
            Vec3::new(
                (lo.x + hi.x) / 2.0 - size / 2.0,
                lo.y,
                (lo.z + hi.z) / 2.0 - size / 2.0,
            ),
            Vec3::new(
                (lo.x + hi.x) / 2.0 + size / 2.0,
                lo.y,
                (lo.z + hi.z) / 2.0 + size / 2.0,
            ),
        );
        let grey = Brdf::Lambert(Lambert { albedo: [0.5; 3] });
        objects.push(ground_object("ground", bounds, grey));
    }
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut file = SceneFile {
        objects,
        ..SceneFile::default()
    };
    if let Some(c) = &g.camera {
        file.camera = camera(c, &g.nodes);
    }
    if unlit {
        file.image.tonemap = Tonemap::Clamp;
        // Unlit colours need no shadows: the data every object must have is made at
        // the lightest settings (a second or two), not the defaults (minutes).
        let p = &mut file.precompute;
        (p.log2_n, p.spheres, p.grid) = (Some(10), Some(2), Some(2));
        p.ground_field = Some(false);
    }
    let scene = Scene::from_file(path, &base, file, folders)?;
    Ok((scene, warnings))
}

/// The viscut material of a node, and whether the node has a per-vertex albedo of its
/// own (a texture or vertex colours) that a ground would not carry.
fn node_material(g: &GltfScene, n: &GltfNode, warnings: &mut Vec<String>) -> (Brdf, bool) {
    let get = |i: Option<usize>| {
        i.and_then(|i| g.materials.get(i))
            .unwrap_or(&GltfMaterial::DEFAULT)
    };
    let (m, white) = match n.material {
        NodeMaterial::Single(i) => (get(i), false),
        NodeMaterial::Mixed { largest } => {
            warnings.push(format!(
                "\"{}\" has primitives of several materials: their base colours go into its vertex albedo, and {} gives its metallic and roughness",
                n.name,
                get(largest).name.as_deref().unwrap_or("its largest primitive's material")
            ));
            (get(largest), true)
        }
    };
    let base = if white { [1.0; 3] } else { m.base_color };
    let brdf = if m.unlit {
        Brdf::Unlit(Unlit { color: base })
    } else {
        if m.roughness < MIN_ROUGHNESS {
            warnings.push(format!(
                "\"{}\": roughness {} is raised to {MIN_ROUGHNESS} (a perfect mirror has no lobe to sample)",
                n.name, m.roughness
            ));
        }
        Brdf::MetallicRoughness(MetallicRoughness {
            base_color: base,
            metallic: m.metallic,
            roughness: m.roughness.max(MIN_ROUGHNESS),
        })
    };
    (brdf, n.has_albedo)
}

/// A ground covering `bounds` seen from above, at their top.
fn ground_object(name: &str, (lo, hi): (Vec3, Vec3), material: Brdf) -> ObjectSpec {
    let size = (hi.x - lo.x).max(hi.z - lo.z).max(1e-3);
    ObjectSpec {
        name: Some(name.to_string()),
        mesh: None,
        primitive: Some(PrimitiveSpec::Ground(GroundSpec {
            size: Some(size),
            resolution: Some(GLTF_GROUND_RESOLUTION),
            occludes: None,
        })),
        fit: None,
        weld: None,
        normals: None,
        node: None,
        file_albedo: true,
        albedo_from: None,
        translation: [(lo.x + hi.x) / 2.0, hi.y, (lo.z + hi.z) / 2.0],
        rotation: None,
        material,
    }
}

/// Bounds of every node.
fn scene_bounds(nodes: &[GltfNode]) -> (Vec3, Vec3) {
    nodes.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), n| (lo.min(n.bounds.0), hi.max(n.bounds.1)),
    )
}

/// The index of the largest floor-like node (the rule in the module docs).
pub fn floor_like(nodes: &[GltfNode]) -> Option<usize> {
    if nodes.len() < 2 {
        return None;
    }
    let (slo, shi) = scene_bounds(nodes);
    let scene_size = (shi - slo).max_element();
    let area = |n: &GltfNode| (n.bounds.1.x - n.bounds.0.x) * (n.bounds.1.z - n.bounds.0.z);
    // Bounds of the nodes before k and after k, so that "every other node" costs O(1).
    let empty = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    let grow = |(lo, hi): (Vec3, Vec3), n: &GltfNode| (lo.min(n.bounds.0), hi.max(n.bounds.1));
    let mut before = vec![empty; nodes.len() + 1];
    for (k, n) in nodes.iter().enumerate() {
        before[k + 1] = grow(before[k], n);
    }
    let mut after = vec![empty; nodes.len() + 1];
    for (k, n) in nodes.iter().enumerate().rev() {
        after[k] = grow(after[k + 1], n);
    }
    (0..nodes.len())
        .filter(|&k| {
            let (lo, hi) = nodes[k].bounds;
            let ext = hi - lo;
            let (olo, ohi) = (
                before[k].0.min(after[k + 1].0),
                before[k].1.max(after[k + 1].1),
            );
            let centre = (olo + ohi) / 2.0;
            ext.y <= 0.01 * ext.x.max(ext.z)
                && hi.y <= olo.y + 0.01 * scene_size
                && (lo.x..=hi.x).contains(&centre.x)
                && (lo.z..=hi.z).contains(&centre.z)
        })
        .max_by(|&a, &b| area(&nodes[a]).total_cmp(&area(&nodes[b])))
}

/// The scene camera of a glTF camera: looking along its forward direction at the
/// depth of the scene's centre.
fn camera(c: &viscut_mesh::gltf_scene::GltfCamera, nodes: &[GltfNode]) -> CameraSpec {
    let (lo, hi) = scene_bounds(nodes);
    let depth = ((lo + hi) / 2.0 - c.position).dot(c.forward).max(1e-3);
    CameraSpec {
        position: Some(c.position.to_array()),
        target: Some((c.position + c.forward * depth).to_array()),
        up: c.up.to_array(),
        fov: c.yfov_degrees,
    }
}
