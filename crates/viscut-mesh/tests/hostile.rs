//! Issue 14: damaged and hostile mesh files. Each case is refused with a message that
//! names the file and the problem, or read correctly; none panics, aborts or allocates
//! what the file only declares.

use std::path::{Path, PathBuf};

use viscut_mesh::{LoadOptions, MeshFormat, load};

/// Writes `bytes` as `name` in a fresh folder and loads it.
fn load_bytes(
    name: &str,
    bytes: &[u8],
    options: &LoadOptions,
) -> (Result<viscut_mesh::Loaded, String>, PathBuf) {
    let dir = tempfile::tempdir().unwrap().keep();
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    (load(&path, options).map_err(|e| e.to_string()), path)
}

/// Asserts a refusal naming the file and containing every one of `words`.
fn refused(name: &str, bytes: &[u8], options: &LoadOptions, words: &[&str]) {
    let (r, path) = load_bytes(name, bytes, options);
    let e = match r {
        Err(e) => e,
        Ok(_) => panic!("{name} was accepted"),
    };
    assert!(e.contains(&path.display().to_string()), "{e}");
    for w in words {
        assert!(e.contains(w), "{name}: {e:?} lacks {w:?}");
    }
}

const TETRA_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

fn scaled_obj(s: f64) -> String {
    let mut t = String::new();
    for p in [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ] {
        t += &format!("v {:e} {:e} {:e}\n", p[0] * s, p[1] * s, p[2] * s);
    }
    t + "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
}

#[test]
fn coordinates_beyond_single_precision_are_refused_with_the_remedy() {
    let plain = LoadOptions::default();
    refused(
        "far.obj",
        scaled_obj(1.8e19).as_bytes(),
        &plain,
        &["vertex 1", "1.800e19", "--fit"],
    );
    refused(
        "far10.obj",
        scaled_obj(1e10).as_bytes(),
        &plain,
        &["1.000e10", "beyond"],
    );
    refused(
        "tiny.obj",
        scaled_obj(1e-12).as_bytes(),
        &plain,
        &["1.000e-12 across", "--fit"],
    );
}

#[test]
fn fitting_in_double_precision_keeps_every_triangle() {
    let fit = LoadOptions {
        fit: Some(1.0),
        ..LoadOptions::default()
    };
    for s in [1e20, 1e-12, 1.0] {
        let (r, _) = load_bytes("m.obj", scaled_obj(s).as_bytes(), &fit);
        let l = r.unwrap_or_else(|e| panic!("scale {s}: {e}"));
        assert_eq!(l.mesh.triangles.len(), 4, "scale {s}");
        assert!(l.warnings.is_empty(), "scale {s}: {:?}", l.warnings);
        let (lo, hi) = l.mesh.bounds();
        assert!(((hi - lo).max_element() - 1.0).abs() < 1e-6, "scale {s}");
        assert_eq!(lo.y, 0.0);
    }
}

#[test]
fn ply_headers_and_indices_that_used_to_panic_or_mislead() {
    let o = LoadOptions::default();
    let big = "ply\nformat ascii 1.0\nelement vertex 99999999999999999999999\nproperty float x\nend_header\n";
    refused(
        "count.ply",
        big.as_bytes(),
        &o,
        &["header line 3", "below 2^64"],
    );
    let version = "ply\nformat ascii 99999999999999999999.0\nelement vertex 1\nend_header\n";
    refused(
        "version.ply",
        version.as_bytes(),
        &o,
        &["header line 2", "unsupported PLY version"],
    );
    let head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
    refused(
        "neg.ply",
        format!("{head}3 0 -1 2\n3 0 1 2\n").as_bytes(),
        &o,
        &["face 0", "vertex -1", "negative"],
    );
    let crlf = head
        .replace("ply\n", "ply\ncomment end_header is a word here\n")
        .replace('\n', "\r\n");
    let (r, _) = load_bytes(
        "crlf.ply",
        format!("{crlf}3 0 1 2\r\n3 0 2 1\r\n").as_bytes(),
        &o,
    );
    assert_eq!(
        r.unwrap().mesh.triangles.len(),
        2,
        "CRLF lines, a comment naming end_header"
    );
    let (r, _) = load_bytes(
        "short.ply",
        format!("{head}2 0 1\n3 0 1 2\n").as_bytes(),
        &o,
    );
    let l = r.unwrap();
    assert_eq!(l.mesh.triangles.len(), 1);
    assert_eq!(l.warnings, ["skipped 1 faces with fewer than 3 vertices"]);
    // A binary file whose counts promise more than it holds: refused, not allocated.
    let lie = "ply\nformat binary_little_endian 1.0\nelement vertex 4000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n\0\0\0\0";
    refused(
        "lie.ply",
        lie.as_bytes(),
        &o,
        &["vertex 0", "the file ends"],
    );
    let many = "ply\nformat binary_little_endian 1.0\nelement vertex 40000000000\nproperty float x\nend_header\n";
    refused(
        "many.ply",
        many.as_bytes(),
        &o,
        &["40000000000 vertices", "limit"],
    );
}

/// A one-mesh glTF with its buffer in a data URI; `edit` rewrites the JSON.
fn gltf(edit: impl Fn(String) -> String) -> Vec<u8> {
    use base64::Engine;
    let mut buf = Vec::new();
    for p in [[0f32, 0., 0.], [1., 0., 0.], [0., 1., 0.], [0., 0., 1.]] {
        for c in p {
            buf.extend_from_slice(&c.to_le_bytes());
        }
    }
    for i in [0u16, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3] {
        buf.extend_from_slice(&i.to_le_bytes());
    }
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(&buf)
    );
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,1]}},
{{"bufferView":1,"componentType":5123,"count":12,"type":"SCALAR"}}],
"bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":48}},{{"buffer":0,"byteOffset":48,"byteLength":24}}],
"buffers":[{{"byteLength":72,"uri":"{uri}"}}]}}"#
    );
    edit(json).into_bytes()
}

#[test]
fn gltf_node_graphs_that_overflowed_the_stack() {
    let o = LoadOptions::default();
    let own = gltf(|j| {
        j.replace(
            r#""nodes":[{"mesh":0}]"#,
            r#""nodes":[{"mesh":0,"children":[0]}]"#,
        )
    });
    refused("own.gltf", &own, &o, &["node 0", "root"]);
    let mutual = gltf(|j| {
        j.replace(
            r#""nodes":[{"mesh":0}]"#,
            r#""nodes":[{"mesh":0,"children":[1]},{"children":[0]}]"#,
        )
    });
    refused("mutual.gltf", &mutual, &o, &["node 0", "child"]);
    let n = 100_000;
    let chain: Vec<String> = (0..n)
        .map(|i| {
            if i + 1 < n {
                format!(r#"{{"children":[{}]}}"#, i + 1)
            } else {
                r#"{"mesh":0}"#.into()
            }
        })
        .collect();
    let deep = gltf(|j| {
        j.replace(
            r#""nodes":[{"mesh":0}]"#,
            &format!(r#""nodes":[{}]"#, chain.join(",")),
        )
    });
    let (r, _) = load_bytes("deep.gltf", &deep, &o);
    assert_eq!(r.unwrap().mesh.triangles.len(), 4, "a deep chain is read");
}

#[test]
fn gltf_accessors_and_buffers_that_were_trusted() {
    let o = LoadOptions::default();
    let missing = gltf(|j| j.replace(r#""POSITION":0"#, r#""POSITION":7"#));
    refused(
        "missing.gltf",
        &missing,
        &o,
        &["names accessor 7", "there are 2"],
    );
    let uri = |u: &'static str| {
        gltf(move |j| {
            let a = j.find("\"uri\":\"").unwrap() + 7;
            let b = a + j[a..].find('"').unwrap();
            format!("{}{u}{}", &j[..a], &j[b..])
        })
    };
    refused(
        "abs.gltf",
        &uri("/etc/passwd"),
        &o,
        &["buffer 0", "/etc/passwd", "absolute"],
    );
    refused(
        "up.gltf",
        &uri("../secret.bin"),
        &o,
        &["buffer 0", "../secret.bin", "leaves"],
    );
    refused(
        "file.gltf",
        &uri("file:///etc/passwd"),
        &o,
        &["buffer 0", "only data: URIs"],
    );
    refused("pct.gltf", &uri("%FF.bin"), &o, &["percent"]);
    let beyond = gltf(|j| j.replace(r#""count":4,"#, r#""count":400,"#));
    refused(
        "beyond.gltf",
        &beyond,
        &o,
        &["accessor 0 (POSITION)", "400 elements", "overrun"],
    );
    let stride = gltf(|j| {
        j.replace(
            r#""byteOffset":0,"byteLength":48}"#,
            r#""byteOffset":0,"byteLength":48,"byteStride":252}"#,
        )
    });
    refused(
        "stride.gltf",
        &stride,
        &o,
        &["accessor 0", "stride 252", "overrun"],
    );
    let view = gltf(|j| {
        j.replace(
            r#""byteOffset":48,"byteLength":24"#,
            r#""byteOffset":48,"byteLength":2400"#,
        )
    });
    refused("view.gltf", &view, &o, &["view 1", "outside its buffer"]);
    let sparse = gltf(|j| {
        j.replace(
            r#""type":"VEC3","#,
            r#""type":"VEC3","sparse":{"count":1000000000,"indices":{"bufferView":1,"componentType":5123},"values":{"bufferView":0}},"#,
        )
    });
    refused("sparse.gltf", &sparse, &o, &["accessor 0", "sparse"]);
    let byte = gltf(|j| j.replace(r#""componentType":5126"#, r#""componentType":5121"#));
    refused("byte.gltf", &byte, &o, &["POSITION must be FLOAT VEC3"]);
    let vec2 = gltf(|j| j.replace(r#""type":"VEC3""#, r#""type":"VEC2""#));
    refused("vec2.gltf", &vec2, &o, &["POSITION must be FLOAT VEC3"]);
    let (r, _) = load_bytes("ok.gltf", &gltf(|j| j), &o);
    assert_eq!(r.unwrap().mesh.triangles.len(), 4);
}

#[test]
fn a_buffer_file_inside_the_folder_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let json = String::from_utf8(gltf(|j| j)).unwrap();
    let a = json.find("data:").unwrap();
    let b = a + json[a..].find('"').unwrap();
    use base64::Engine;
    let data = base64::engine::general_purpose::STANDARD
        .decode(json[a..b].split_once(";base64,").unwrap().1)
        .unwrap();
    std::fs::create_dir(dir.path().join("bin")).unwrap();
    std::fs::write(dir.path().join("bin/tetra data.bin"), data).unwrap();
    let p = dir.path().join("t.gltf");
    std::fs::write(
        &p,
        format!("{}bin/tetra%20data.bin{}", &json[..a], &json[b..]),
    )
    .unwrap();
    let l = load(&p, &LoadOptions::default()).unwrap();
    assert_eq!(l.mesh.triangles.len(), 4);
    // The same document given as bytes has no folder to read from.
    let bytes = std::fs::read(&p).unwrap();
    let e =
        viscut_mesh::decode(&bytes, MeshFormat::Gltf, None, &LoadOptions::default()).unwrap_err();
    assert!(e.to_string().contains("given as bytes"), "{e}");
}

#[test]
fn a_folder_or_an_unknown_extension_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().join("m.obj");
    std::fs::create_dir(&d).unwrap();
    let e = load(&d, &LoadOptions::default()).unwrap_err().to_string();
    assert!(
        e.contains("m.obj") && e.contains("not a regular file"),
        "{e}"
    );
    let e = load(Path::new("x.stl"), &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("x.stl") && e.contains("unknown mesh format"),
        "{e}"
    );
    let (r, _) = load_bytes("t.obj", TETRA_OBJ.as_bytes(), &LoadOptions::default());
    assert_eq!(r.unwrap().mesh.triangles.len(), 4);
}
