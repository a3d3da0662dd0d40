//! Readers against the shared models and against broken files.

use std::path::{Path, PathBuf};

use viscut_mesh::{LoadOptions, MeshErrorKind, NormalMode, Weld, load};

fn shared(name: &str) -> Option<PathBuf> {
    viscut_testkit::data_dir::shared_file(&format!("models/{name}"))
}

#[test]
fn reads_the_shared_models() {
    let Some(bunny) = shared("bunny_cgal_37k.ply") else {
        return;
    };
    let b = load(&bunny, &LoadOptions::default()).unwrap();
    assert_eq!(b.mesh.positions.len(), 37_706);
    assert_eq!(b.mesh.triangles.len(), 75_408);
    let small = load(
        &shared("bunny_npm_1839v.ply").unwrap(),
        &LoadOptions::default(),
    )
    .unwrap();
    assert_eq!(small.mesh.positions.len(), 1_839);
    // The Utah teapot's seams carry duplicates: welding removes them.
    let t = shared("teapot_utah_npm_3644v.obj").unwrap();
    let raw = load(&t, &LoadOptions::default()).unwrap();
    assert_eq!(raw.mesh.positions.len(), 3_644);
    let welded = load(
        &t,
        &LoadOptions {
            weld: Weld::Tolerance(1e-6),
            normals: NormalMode::Angle,
            ..LoadOptions::default()
        },
    )
    .unwrap();
    // 3,644 − 1,036 seam duplicates… each seam vertex appears twice.
    assert!(
        welded.mesh.positions.len() < 3_644 && welded.mesh.positions.len() > 2_500,
        "{}",
        welded.mesh.positions.len()
    );
    eprintln!(
        "welded teapot: {} vertices, {} triangles",
        welded.mesh.positions.len(),
        welded.mesh.triangles.len()
    );
    assert!(welded.warnings.iter().any(|w| w.contains("welded")));
    let coarse = load(
        &shared("teapot_npm_792v.obj").unwrap(),
        &LoadOptions::default(),
    )
    .unwrap();
    assert!(coarse.mesh.triangles.len() >= 900);
    for m in [&b.mesh, &welded.mesh] {
        assert!(m.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-4));
    }
}

fn write(dir: &Path, name: &str, body: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, body).unwrap();
    p
}

fn kind(path: &Path) -> MeshErrorKind {
    let e = load(path, &LoadOptions::default()).expect_err("must be refused");
    assert!(
        e.to_string()
            .contains(path.file_name().unwrap().to_str().unwrap()),
        "{e}"
    );
    e.kind
}

#[test]
fn refuses_bad_meshes_with_the_file_named() {
    let d = tempfile::tempdir().unwrap();
    let p = write(
        d.path(),
        "nan.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n",
    );
    assert!(matches!(
        kind(&p),
        MeshErrorKind::NonFinite(2) | MeshErrorKind::Parse(_)
    ));
    let p = write(d.path(), "inf.ply", b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 inf 0\n3 0 1 2\n");
    assert!(matches!(
        kind(&p),
        MeshErrorKind::NonFinite(2) | MeshErrorKind::Parse(_)
    ));
    let p = write(d.path(), "range.ply", b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
    assert!(matches!(
        kind(&p),
        MeshErrorKind::IndexOutOfRange { index: 7, .. }
    ));
    let p = write(d.path(), "none.obj", b"v 0 0 0\nv 1 0 0\n");
    assert!(matches!(kind(&p), MeshErrorKind::NoTriangles(_)));
    let p = write(
        d.path(),
        "flat.obj",
        b"v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n",
    );
    assert!(matches!(kind(&p), MeshErrorKind::NoTriangles(_)));
    let p = write(d.path(), "garbage.ply", b"ply\nthis is not a header\n");
    assert!(matches!(kind(&p), MeshErrorKind::Parse(_)));
    let p = write(d.path(), "x.stl", b"solid x\n");
    assert!(matches!(kind(&p), MeshErrorKind::UnknownFormat));
    let p = d.path().join("missing.obj");
    assert!(matches!(kind(&p), MeshErrorKind::Io(_)));
    let p = write(d.path(), "bad.gltf", b"{ not json");
    assert!(matches!(kind(&p), MeshErrorKind::Parse(_)));
}

#[test]
fn skips_degenerate_triangles_with_a_warning() {
    let d = tempfile::tempdir().unwrap();
    let p = write(
        d.path(),
        "deg.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\n",
    );
    let l = load(&p, &LoadOptions::default()).unwrap();
    assert_eq!(l.mesh.triangles.len(), 1);
    assert!(
        l.warnings.iter().any(|w| w.contains("degenerate")),
        "{:?}",
        l.warnings
    );
    assert!(
        l.warnings.iter().any(|w| w.contains("unused")),
        "{:?}",
        l.warnings
    );
}

#[test]
fn reads_gltf_and_glb() {
    // A single triangle as .gltf with an embedded base64 buffer, and as .glb.
    let d = tempfile::tempdir().unwrap();
    let mut bin = Vec::new();
    for v in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        for c in v {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    for i in [0u16, 1, 2] {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    bin.extend_from_slice(&[0, 0]);
    let json = |uri: &str| {
        format!(
            r#"{{"asset":{{"version":"2.0"}},"scenes":[{{"nodes":[0]}}],"scene":0,"nodes":[{{"mesh":0,"translation":[0,2,0]}}],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],
        "buffers":[{{"byteLength":44{uri}}}],
        "bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":36}},{{"buffer":0,"byteOffset":36,"byteLength":6}}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}},
                     {{"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}}]}}"#
        )
    };
    const B64: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let b64: String = bin
        .chunks(3)
        .flat_map(|c| {
            let n = (c[0] as u32) << 16
                | (*c.get(1).unwrap_or(&0) as u32) << 8
                | *c.get(2).unwrap_or(&0) as u32;
            let k = c.len() + 1;
            (0..4).map(move |i| {
                if i < k {
                    B64[(n >> (18 - 6 * i) & 63) as usize] as char
                } else {
                    '='
                }
            })
        })
        .collect();
    let p = write(
        d.path(),
        "tri.gltf",
        json(&format!(
            r#","uri":"data:application/octet-stream;base64,{b64}""#
        ))
        .as_bytes(),
    );
    let m = load(&p, &LoadOptions::default()).unwrap().mesh;
    assert_eq!(m.triangles.len(), 1);
    assert!(
        (m.positions[0].y - 2.0).abs() < 1e-6,
        "node transform applied"
    );
    // GLB container.
    let mut js = json("").into_bytes();
    while js.len() % 4 != 0 {
        js.push(b' ');
    }
    let mut glb = Vec::new();
    glb.extend_from_slice(b"glTF");
    glb.extend_from_slice(&2u32.to_le_bytes());
    glb.extend_from_slice(&((12 + 8 + js.len() + 8 + bin.len()) as u32).to_le_bytes());
    glb.extend_from_slice(&(js.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"JSON");
    glb.extend_from_slice(&js);
    glb.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"BIN\0");
    glb.extend_from_slice(&bin);
    let p = write(d.path(), "tri.glb", &glb);
    let m = load(&p, &LoadOptions::default()).unwrap().mesh;
    assert_eq!(m.triangles.len(), 1);
}
