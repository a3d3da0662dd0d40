//! glTF scenes written by Blender's own exporter (`tests/data/gltf`, made by
//! `make_blender_scene.py` there): nodes, materials, camera, and the per-vertex albedo
//! of a base-colour texture and of vertex colours, checked against an independent
//! reading of the same file (the gltf crate's own importer, which decodes the images
//! itself).

use std::path::PathBuf;

use glam::{Vec2, Vec3};
use viscut_mesh::gltf_scene::{NodeMaterial, read_scene};
use viscut_mesh::{LoadOptions, NormalMode, load};

fn blender_scene() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/gltf/blender_parts.glb")
}

#[test]
fn the_blender_scene_has_its_parts_materials_and_camera() {
    let s = read_scene(&blender_scene()).unwrap();
    let names: Vec<&str> = s.nodes.iter().map(|n| n.name.as_str()).collect();
    assert_eq!(
        names,
        ["Floor", "Pedestal", "Ball", "Vase", "Knob", "Knob.001"]
    );
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let ped = &s.nodes[1];
    // Turned 30° about +Y and scaled (0.8, 0.5, 0.8), at (0, 0.25, 0).
    assert!((ped.translation - Vec3::new(0.0, 0.25, 0.0)).length() < 1e-6);
    let x = ped.linear * Vec3::X;
    assert!(
        (x.length() - 0.8).abs() < 1e-5 && (x.z + 0.8 * 0.5).abs() < 1e-5,
        "{x}"
    );
    let NodeMaterial::Single(Some(m)) = ped.material else {
        panic!("{:?}", ped.material)
    };
    let metal = &s.materials[m];
    assert_eq!(metal.name.as_deref(), Some("BrushedMetal"));
    assert_eq!((metal.metallic, metal.roughness), (1.0, 0.35));
    assert!(s.nodes[2].has_albedo && s.nodes[3].has_albedo && !s.nodes[1].has_albedo);
    assert_eq!(s.nodes[4].mesh, s.nodes[5].mesh, "instances of one mesh");
    let c = s.camera.expect("a perspective camera");
    assert!((c.position - Vec3::new(3.2, 2.4, 3.6)).length() < 1e-5);
    // It looks at (0, 0.4, 0) (Blender's (0, 0, 0.4)).
    let to = (Vec3::new(0.0, 0.4, 0.0) - c.position).normalize();
    assert!(c.forward.dot(to) > 0.9999, "{}", c.forward);
}

/// The sRGB decoding curve, written out again.
fn linear(c: u8) -> f64 {
    let c = f64::from(c) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

#[test]
fn the_texture_is_sampled_at_the_vertices_as_an_independent_reader_samples_it() {
    let path = blender_scene();
    let (doc, buffers, images) = gltf::import(&path).unwrap();
    let ball = doc.nodes().find(|n| n.name() == Some("Ball")).unwrap();
    let prim = ball.mesh().unwrap().primitives().next().unwrap();
    let reader = prim.reader(|b| Some(&buffers[b.index()]));
    let uvs: Vec<Vec2> = reader
        .read_tex_coords(0)
        .unwrap()
        .into_f32()
        .map(Vec2::from)
        .collect();
    let img = &images[0];
    let (w, h) = (img.width as i64, img.height as i64);
    let stride = img.pixels.len() / (w * h) as usize;
    let texel = |x: i64, y: i64| -> [f64; 3] {
        let (x, y) = (x.rem_euclid(w), y.rem_euclid(h));
        let i = (y * w + x) as usize * stride;
        [0, 1, 2].map(|c| linear(img.pixels[i + c]))
    };
    let opts = LoadOptions {
        normals: NormalMode::File,
        gltf_node: Some(ball.index()),
        ..LoadOptions::default()
    };
    let l = load(&path, &opts).unwrap();
    let albedo = l.albedo.expect("a textured part has an albedo");
    assert_eq!(albedo.len(), uvs.len(), "no vertex dropped");
    let mut worst = 0.0f64;
    for (a, uv) in albedo.iter().zip(&uvs) {
        // Bilinear with repeat, texel centres at half integers.
        let fx = f64::from(uv.x) * w as f64 - 0.5;
        let fy = f64::from(uv.y) * h as f64 - 0.5;
        let (x0, y0) = (fx.floor(), fy.floor());
        let (tx, ty) = (fx - x0, fy - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        for c in 0..3 {
            let want = (1.0 - tx) * (1.0 - ty) * texel(x0, y0)[c]
                + tx * (1.0 - ty) * texel(x0 + 1, y0)[c]
                + (1.0 - tx) * ty * texel(x0, y0 + 1)[c]
                + tx * ty * texel(x0 + 1, y0 + 1)[c];
            worst = worst.max((f64::from(a[c]) - want).abs());
        }
    }
    assert!(worst < 1e-5, "largest difference {worst}");
    // The checker's two colours are both there.
    assert!(albedo.iter().any(|a| a.x > 0.7) && albedo.iter().any(|a| a.z > 0.55));
}

#[test]
fn vertex_colours_are_the_albedo_and_a_node_keeps_rotation_and_scale_only() {
    let path = blender_scene();
    let s = read_scene(&path).unwrap();
    let vase = s.nodes.iter().find(|n| n.name == "Vase").unwrap();
    let opts = LoadOptions {
        normals: NormalMode::File,
        gltf_node: Some(vase.index),
        ..LoadOptions::default()
    };
    let l = load(&path, &opts).unwrap();
    let a = l.albedo.expect("COLOR_0");
    // Red at the bottom, blue at the top: (1 − t, 0.2, t), t from 0 to 1 up the vase.
    let (lo, hi) = l.mesh.bounds();
    assert!((hi.y - lo.y - 0.8).abs() < 1e-5, "scaled by 0.8: {lo} {hi}");
    assert!((lo.y + hi.y).abs() < 1e-5, "without its translation");
    for (p, c) in l.mesh.positions.iter().zip(&a) {
        let t = (p.y - lo.y) / (hi.y - lo.y);
        assert!(
            (c.x - (1.0 - t)).abs() < 1e-2 && (c.z - t).abs() < 1e-2,
            "{p} {c}"
        );
    }
}

/// The Blender scene with its JSON edited by `f`, as GLB bytes.
fn edited(f: impl FnOnce(&mut serde_json::Value)) -> Vec<u8> {
    let glb = std::fs::read(blender_scene()).unwrap();
    let len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    let mut json: serde_json::Value = serde_json::from_slice(&glb[20..20 + len]).unwrap();
    f(&mut json);
    viscut_mesh::gltf_write::glb_container(&json, glb[20 + len + 8..].to_vec())
}

#[test]
fn what_is_not_drawn_is_named_one_line_each() {
    use serde_json::json;
    let glb = edited(|j| {
        j["extensionsUsed"] = json!(["KHR_materials_transmission", "KHR_materials_unlit"]);
        j["materials"][0]["normalTexture"] = json!({"index": 0});
        j["materials"][1]["emissiveFactor"] = json!([1.0, 0.5, 0.0]);
        j["materials"][2]["alphaMode"] = json!("BLEND");
        j["materials"][4]["occlusionTexture"] = json!({"index": 0});
        j["materials"][1]["pbrMetallicRoughness"]["metallicRoughnessTexture"] = json!({"index": 0});
        j["cameras"][0] = json!({"type": "orthographic", "orthographic": {"xmag": 1.0, "ymag": 1.0, "znear": 0.1, "zfar": 10.0}});
    });
    let s = viscut_mesh::gltf_scene::decode_scene(&glb, None).unwrap();
    let w = s.warnings.join("\n");
    for words in [
        "extension KHR_materials_transmission",
        "normal maps",
        "(first: \"FloorGrey\")",
        "emissive",
        "alphaMode",
        "occlusion textures",
        "metallic-roughness textures",
        "orthographic",
    ] {
        assert!(w.contains(words), "{w:?} lacks {words:?}");
    }
    assert!(
        !w.contains("KHR_materials_unlit"),
        "unlit is supported: {w}"
    );
    assert_eq!(s.warnings.len(), 7, "{w}");
    assert!(s.camera.is_none(), "an orthographic camera is not used");
}

#[test]
fn a_node_without_triangles_is_left_out_with_a_warning() {
    use serde_json::json;
    let glb = edited(|j| {
        j["meshes"][4]["primitives"][0]["mode"] = json!(1);
    });
    let s = viscut_mesh::gltf_scene::decode_scene(&glb, None).unwrap();
    let names: Vec<&str> = s.nodes.iter().map(|n| n.name.as_str()).collect();
    assert_eq!(names, ["Floor", "Pedestal", "Ball", "Vase"]);
    let w = s.warnings.join("\n");
    assert!(
        w.contains("node 4 (KnobMesh) has no triangles") && w.contains("node 5"),
        "{w}"
    );
    assert!(w.contains("1 primitives are not triangles"), "{w}");
}
