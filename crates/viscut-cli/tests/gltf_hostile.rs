//! Issue 16, item 6: malformed, truncated or absurd glTF scenes. Each is a clear error
//! naming the file and the problem, a non-zero exit, no panic, and no output file.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::{Value, json};

fn blender() -> Vec<u8> {
    std::fs::read(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/gltf/blender_parts.glb"),
    )
    .unwrap()
}

/// The JSON and binary chunks of a GLB.
fn split(glb: &[u8]) -> (Value, Vec<u8>) {
    let len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    let json = serde_json::from_slice(&glb[20..20 + len]).unwrap();
    let bin = glb[20 + len + 8..].to_vec();
    (json, bin)
}

/// A GLB of `json` and `bin`.
fn join(json: &Value, bin: &[u8]) -> Vec<u8> {
    viscut_mesh::gltf_write::glb_container(json, bin.to_vec())
}

/// The Blender scene with its JSON edited by `f`.
fn edited(f: impl FnOnce(&mut Value)) -> Vec<u8> {
    let (mut j, bin) = split(&blender());
    f(&mut j);
    join(&j, &bin)
}

/// `viscut render FILE` and `viscut import FILE` both fail naming the file and every
/// word, without a panic and without writing their outputs.
fn refused(dir: &Path, name: &str, bytes: &[u8], words: &[&str]) {
    let file = dir.join(name);
    std::fs::write(&file, bytes).unwrap();
    let out = dir.join("out.png");
    let toml = dir.join("out.toml");
    for args in [
        vec![
            "render",
            file.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--log2-n",
            "10",
            "--spheres",
            "4",
            "--grid",
            "4",
            "--ground-field",
            "false",
            "-q",
        ],
        vec![
            "import",
            file.to_str().unwrap(),
            "-o",
            toml.to_str().unwrap(),
        ],
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_viscut"))
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{name} {}: {err}", args[0]);
        assert!(!err.contains("panicked"), "{name}: {err}");
        assert!(err.contains(name), "{name}: {err:?} does not name the file");
        for w in words {
            assert!(err.contains(w), "{name} {}: {err:?} lacks {w:?}", args[0]);
        }
        assert!(
            !out.exists() && !toml.exists(),
            "{name}: an output was written"
        );
    }
}

#[test]
fn broken_glb_containers_are_refused() {
    let d = tempfile::tempdir().unwrap();
    let good = blender();
    refused(d.path(), "truncated.glb", &good[..good.len() / 2], &[]);
    refused(d.path(), "header.glb", &good[..10], &[]);
    let mut magic = good.clone();
    magic[0] = b'X';
    refused(d.path(), "magic.glb", &magic, &[]);
    let mut long = good.clone();
    long[12..16].copy_from_slice(&0xFFFF_FFF0u32.to_le_bytes());
    refused(d.path(), "chunk.glb", &long, &[]);
    refused(d.path(), "empty.glb", b"", &[]);
    let mut json = good.clone();
    json[20] = b'!';
    refused(d.path(), "json.glb", &json, &[]);
}

#[test]
fn missing_buffers_and_images_are_named() {
    let d = tempfile::tempdir().unwrap();
    let missing_buffer = edited(|j| {
        j["buffers"][0]["uri"] = json!("missing.bin");
    });
    refused(d.path(), "buffer.glb", &missing_buffer, &["missing.bin"]);
    let (mut j, bin) = split(&blender());
    j["images"][0] = json!({"uri": "missing.png"});
    refused(d.path(), "image.glb", &join(&j, &bin), &["missing.png"]);
    let garbage = edited(|j| {
        // The image's view now points at vertex data, which is no picture.
        j["images"][0]["bufferView"] = json!(0);
    });
    refused(
        d.path(),
        "notapicture.glb",
        &garbage,
        &["texture 0", "image 0"],
    );
    let outside = edited(|j| {
        j["images"][0] = json!({"uri": "../../etc/passwd"});
    });
    refused(
        d.path(),
        "outside.glb",
        &outside,
        &["leaves the glTF's folder"],
    );
}

#[test]
fn out_of_range_references_and_absurd_counts_are_refused() {
    let d = tempfile::tempdir().unwrap();
    let accessor = edited(|j| {
        j["meshes"][1]["primitives"][0]["attributes"]["POSITION"] = json!(999);
    });
    refused(d.path(), "accessor.glb", &accessor, &["accessor 999"]);
    let count = edited(|j| {
        let a = j["meshes"][1]["primitives"][0]["attributes"]["POSITION"]
            .as_u64()
            .unwrap();
        j["accessors"][a as usize]["count"] = json!(4_000_000_000u64);
    });
    refused(d.path(), "count.glb", &count, &["limit"]);
    let overrun = edited(|j| {
        let a = j["meshes"][1]["primitives"][0]["attributes"]["POSITION"]
            .as_u64()
            .unwrap();
        j["accessors"][a as usize]["count"] = json!(100_000);
    });
    refused(d.path(), "overrun.glb", &overrun, &["overrun"]);
    let view = edited(|j| {
        let a = j["meshes"][1]["primitives"][0]["indices"].as_u64().unwrap();
        j["accessors"][a as usize]["bufferView"] = json!(999);
    });
    refused(d.path(), "view.glb", &view, &[]);
    let texcoord = edited(|j| {
        j["materials"][2]["pbrMetallicRoughness"]["baseColorTexture"]["texCoord"] = json!(5);
    });
    refused(d.path(), "texcoord.glb", &texcoord, &["TEXCOORD_5"]);
    let texture = edited(|j| {
        j["materials"][2]["pbrMetallicRoughness"]["baseColorTexture"]["index"] = json!(77);
    });
    refused(d.path(), "texture.glb", &texture, &[]);
}

#[test]
fn scenes_without_meshes_or_with_bad_hierarchies_are_refused() {
    let d = tempfile::tempdir().unwrap();
    let no_mesh = edited(|j| {
        for n in j["nodes"].as_array_mut().unwrap() {
            n.as_object_mut().unwrap().remove("mesh");
        }
    });
    refused(d.path(), "nomesh.glb", &no_mesh, &["no node with a mesh"]);
    let cycle = edited(|j| {
        j["nodes"][1]["children"] = json!([1]);
    });
    refused(d.path(), "cycle.glb", &cycle, &["node 1"]);
    let two_parents = edited(|j| {
        j["nodes"][0]["children"] = json!([2]);
        j["nodes"][1]["children"] = json!([2]);
    });
    refused(d.path(), "parents.glb", &two_parents, &["node 2"]);
    let nan = edited(|j| {
        j["nodes"][1]["scale"] = json!([1e30, 1e30, 1e30]);
        j["nodes"][0]["children"] = json!([1]);
        j["nodes"][1]["children"] = json!([]);
        j["nodes"][0]["scale"] = json!([1e30, 1e30, 1e30]);
    });
    refused(d.path(), "huge.glb", &nan, &[]);
}
