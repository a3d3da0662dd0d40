//! Writes the fuzz targets' hand-made seeds into `fuzz/seeds/<target>/` (committed)
//! and the inputs of the crash classes of issue 14 into `fuzz/regressions/<target>/`:
//! small valid files of every kind viscut reads, made by this project (with its own
//! writers where it has them), and edge cases. Seeds called `bad-…` must be refused.
//!
//! `cargo run -p viscut-fuzz --example make_seeds -- fuzz`

use std::path::{Path, PathBuf};

use base64::Engine;
use glam::Vec3;

fn put(root: &Path, kind: &str, target: &str, name: &str, bytes: &[u8]) {
    let dir = root.join(kind).join(target);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(name), bytes).unwrap();
}

const TETRA: [[f32; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
];
const TETRA_FACES: [[u32; 3]; 4] = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];

fn obj(root: &Path) {
    let mut t = String::from("# tetrahedron\n");
    for p in TETRA {
        t += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    for f in TETRA_FACES {
        t += &format!("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1);
    }
    put(root, "seeds", "obj", "tetra.obj", t.as_bytes());
    let quad = "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nvn 0 1 0\nvt 0 0\nf 1//1 4//1 3//1 2//1\n";
    put(root, "seeds", "obj", "quad-normals.obj", quad.as_bytes());
    let rel = "o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\no b\nv 0 0 1\nv 1 0 1\nv 0 1 1\nf -1 -2 -3\nmtllib none.mtl\nusemtl x\n";
    put(
        root,
        "seeds",
        "obj",
        "relative-two-objects.obj",
        rel.as_bytes(),
    );
    put(
        root,
        "seeds",
        "obj",
        "bad-nan.obj",
        b"v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    );
    put(
        root,
        "seeds",
        "obj",
        "bad-index.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n",
    );
    put(
        root,
        "seeds",
        "obj",
        "bad-huge.obj",
        b"v 0 0 0\nv 1.8e19 0 0\nv 0 1 0\nf 1 2 3\n",
    );
}

fn ply_header(format: &str, normals: bool, faces: usize) -> String {
    let mut h = format!("ply\nformat {format} 1.0\ncomment made by viscut\nelement vertex 4\n");
    h += "property float x\nproperty float y\nproperty float z\n";
    if normals {
        h += "property float nx\nproperty float ny\nproperty float nz\n";
    }
    h += &format!("element face {faces}\nproperty list uchar int vertex_indices\nend_header\n");
    h
}

fn ply(root: &Path) {
    let mut a = ply_header("ascii", false, 4);
    for p in TETRA {
        a += &format!("{} {} {}\n", p[0], p[1], p[2]);
    }
    for f in TETRA_FACES {
        a += &format!("3 {} {} {}\n", f[0], f[1], f[2]);
    }
    put(root, "seeds", "ply", "tetra-ascii.ply", a.as_bytes());
    for (format, le) in [("binary_little_endian", true), ("binary_big_endian", false)] {
        let mut b = ply_header(format, true, 4).into_bytes();
        let f32b = |v: f32| if le { v.to_le_bytes() } else { v.to_be_bytes() };
        for p in TETRA {
            for c in p
                .iter()
                .chain(Vec3::from(p).normalize_or(Vec3::Y).to_array().iter())
            {
                b.extend_from_slice(&f32b(*c));
            }
        }
        for f in TETRA_FACES {
            b.push(3);
            for i in f {
                b.extend_from_slice(&if le {
                    (i as i32).to_le_bytes()
                } else {
                    (i as i32).to_be_bytes()
                });
            }
        }
        put(root, "seeds", "ply", &format!("tetra-{format}.ply"), &b);
    }
    let mut neg = ply_header("ascii", false, 1);
    for p in TETRA {
        neg += &format!("{} {} {}\n", p[0], p[1], p[2]);
    }
    neg += "3 0 -1 2\n";
    put(
        root,
        "seeds",
        "ply",
        "bad-negative-index.ply",
        neg.as_bytes(),
    );
    // Issue 14: numbers above u64::MAX in the header panicked inside ply-rs.
    let huge = "ply\nformat ascii 1.0\nelement vertex 99999999999999999999999\nproperty float x\nend_header\n";
    put(
        root,
        "regressions",
        "ply",
        "issue14-count-above-u64.ply",
        huge.as_bytes(),
    );
    let version = "ply\nformat ascii 99999999999999999999999.0\nelement vertex 1\nproperty float x\nend_header\n0\n";
    put(
        root,
        "regressions",
        "ply",
        "issue14-version-above-u64.ply",
        version.as_bytes(),
    );
    let mut two = ply_header("ascii", false, 2);
    for p in TETRA {
        two += &format!("{} {} {}\n", p[0], p[1], p[2]);
    }
    two += "2 0 1\n3 0 1 2\n";
    put(root, "seeds", "ply", "two-index-face.ply", two.as_bytes());
}

/// The tetrahedron's glTF buffer: positions (f32 VEC3), then indices (u16).
fn tetra_buffer() -> Vec<u8> {
    let mut buf = Vec::new();
    for p in TETRA {
        for c in p {
            buf.extend_from_slice(&c.to_le_bytes());
        }
    }
    for f in TETRA_FACES {
        for i in f {
            buf.extend_from_slice(&(i as u16).to_le_bytes());
        }
    }
    buf
}

/// A glTF document of the tetrahedron with its buffer as a data URI, or as a GLB.
fn gltf_json(nodes: &str, scenes: &str, uri: Option<&str>, accessor: usize) -> String {
    let buf = tetra_buffer();
    let uri = match uri {
        Some(u) => u.to_string(),
        None => format!(
            "data:application/octet-stream;base64,{}",
            base64::engine::general_purpose::STANDARD.encode(&buf)
        ),
    };
    format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{scenes}],"nodes":[{nodes}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":{accessor}}},"indices":1}}]}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,1]}},
{{"bufferView":1,"componentType":5123,"count":12,"type":"SCALAR"}}],
"bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":48}},{{"buffer":0,"byteOffset":48,"byteLength":24}}],
"buffers":[{{"byteLength":{},"uri":"{uri}"}}]}}"#,
        buf.len()
    )
}

fn glb(json: &str, bin: &[u8]) -> Vec<u8> {
    let mut j = json.as_bytes().to_vec();
    while !j.len().is_multiple_of(4) {
        j.push(b' ');
    }
    let mut b = bin.to_vec();
    while !b.len().is_multiple_of(4) {
        b.push(0);
    }
    let mut out = Vec::new();
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&((12 + 8 + j.len() + 8 + b.len()) as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&j);
    out.extend_from_slice(&(b.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&b);
    out
}

fn gltf(root: &Path) {
    let one = r#"{"mesh":0}"#;
    let scene = r#"{"nodes":[0]}"#;
    put(
        root,
        "seeds",
        "gltf",
        "tetra.gltf",
        gltf_json(one, scene, None, 0).as_bytes(),
    );
    let tree = r#"{"children":[1,2]},{"mesh":0,"translation":[2,0,0]},{"mesh":0,"scale":[2,2,2],"rotation":[0,0.7071,0,0.7071]}"#;
    put(
        root,
        "seeds",
        "gltf",
        "instanced-tree.gltf",
        gltf_json(tree, scene, None, 0).as_bytes(),
    );
    // The GLB: the same document with its buffer in the binary chunk.
    let data = gltf_json(one, scene, None, 0);
    let uri_start = data.find(",\"uri\"").unwrap();
    let json_glb = format!("{}}}]}}", &data[..uri_start]);
    let bin = tetra_buffer();
    put(root, "seeds", "gltf", "tetra.glb", &glb(&json_glb, &bin));
    gltf_hostile(root);
}

/// Issue 14's crash classes: a node that is its own child, two nodes each other's, a
/// chain of 100,000 nodes, a POSITION naming a missing accessor; and refusals: URIs
/// leaving the folder, accessors beyond their view or of the wrong type.
fn gltf_hostile(root: &Path) {
    let one = r#"{"mesh":0}"#;
    let scene = r#"{"nodes":[0]}"#;
    let own = r#"{"mesh":0,"children":[0]}"#;
    put(
        root,
        "regressions",
        "gltf",
        "issue14-own-child.gltf",
        gltf_json(own, scene, None, 0).as_bytes(),
    );
    let mutual = r#"{"mesh":0,"children":[1]},{"children":[0]}"#;
    put(
        root,
        "regressions",
        "gltf",
        "issue14-mutual-children.gltf",
        gltf_json(mutual, scene, None, 0).as_bytes(),
    );
    let n = 100_000;
    let chain: Vec<String> = (0..n)
        .map(|i| {
            if i + 1 < n {
                format!(r#"{{"children":[{}]}}"#, i + 1)
            } else {
                one.to_string()
            }
        })
        .collect();
    put(
        root,
        "regressions",
        "gltf",
        "issue14-deep-chain.gltf",
        gltf_json(&chain.join(","), scene, None, 0).as_bytes(),
    );
    put(
        root,
        "regressions",
        "gltf",
        "issue14-missing-accessor.gltf",
        gltf_json(one, scene, None, 7).as_bytes(),
    );
    put(
        root,
        "seeds",
        "gltf",
        "bad-absolute-uri.gltf",
        gltf_json(one, scene, Some("/etc/passwd"), 0).as_bytes(),
    );
    put(
        root,
        "seeds",
        "gltf",
        "bad-parent-uri.gltf",
        gltf_json(one, scene, Some("../x.bin"), 0).as_bytes(),
    );
    put(
        root,
        "seeds",
        "gltf",
        "bad-percent-uri.gltf",
        gltf_json(one, scene, Some("%FF%FE.bin"), 0).as_bytes(),
    );
    let over = gltf_json(one, scene, None, 0).replace(r#""count":4"#, r#""count":400"#);
    put(
        root,
        "seeds",
        "gltf",
        "bad-accessor-beyond-view.gltf",
        over.as_bytes(),
    );
    let vec2 = gltf_json(one, scene, None, 0).replace(r#""type":"VEC3""#, r#""type":"VEC2""#);
    put(
        root,
        "seeds",
        "gltf",
        "bad-position-vec2.gltf",
        vec2.as_bytes(),
    );
}

fn hdr(root: &Path) {
    use image::ImageEncoder;
    for (w, name) in [(16u32, "sky-16x8-flat.hdr"), (64, "sky-64x32-rle.hdr")] {
        let h = w / 2;
        let px: Vec<f32> = (0..w * h)
            .flat_map(|i| {
                let y = (i / w) as f32 / h as f32;
                [1.0 - y, 0.5, y * 4.0]
            })
            .collect();
        let mut out = Vec::new();
        image::codecs::hdr::HdrEncoder::new(&mut out)
            .write_image(bytemuck_f32(&px), w, h, image::ExtendedColorType::Rgb32F)
            .unwrap();
        put(root, "seeds", "hdr", name, &out);
    }
    // Issue 14: a header of 100000 × 100000 with a 5 KB body aborted on allocation.
    let mut big = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 200000\n".to_vec();
    big.extend(std::iter::repeat_n(0x80u8, 5000));
    put(root, "regressions", "hdr", "issue14-huge-header.hdr", &big);
}

fn bytemuck_f32(v: &[f32]) -> &[u8] {
    // SAFETY: f32 has no padding and any alignment is fine for u8.
    unsafe { std::slice::from_raw_parts(v.as_ptr().cast(), std::mem::size_of_val(v)) }
}

fn exr(root: &Path) {
    use exr::prelude::*;
    let (w, h) = (32usize, 16usize);
    for (c, name) in [
        (Compression::ZIP16, "zip"),
        (Compression::RLE, "rle"),
        (Compression::PIZ, "piz"),
        (Compression::Uncompressed, "none"),
        (Compression::PXR24, "pxr24"),
        (Compression::B44, "b44"),
    ] {
        let layer = Layer::new(
            (w, h),
            LayerAttributes::named("rgba"),
            Encoding {
                compression: c,
                ..Encoding::SMALL_LOSSLESS
            },
            SpecificChannels::rgb(|p: Vec2<usize>| {
                (p.x() as f32 / w as f32, 0.5f32, p.y() as f32 / h as f32)
            }),
        );
        let mut out = std::io::Cursor::new(Vec::new());
        Image::from_layer(layer)
            .write()
            .to_buffered(&mut out)
            .unwrap();
        let bytes = out.into_inner();
        put(
            root,
            "seeds",
            "exr",
            &format!("sky-32x16-{name}.exr"),
            &bytes,
        );
        if name == "zip" {
            // Issue 14: a data window of 200000 × 100000 aborted on allocation.
            let mut big = bytes.clone();
            let key = b"dataWindow\0box2i\0";
            let at = big.windows(key.len()).position(|x| x == key).unwrap() + key.len() + 4;
            big[at + 8..at + 12].copy_from_slice(&199_999i32.to_le_bytes());
            big[at + 12..at + 16].copy_from_slice(&99_999i32.to_le_bytes());
            put(
                root,
                "regressions",
                "exr",
                "issue14-huge-data-window.exr",
                &big,
            );
        }
    }
}

fn scene(root: &Path) {
    let scenes = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    for e in std::fs::read_dir(&scenes).unwrap().flatten() {
        let p = e.path();
        if p.extension().is_some_and(|x| x == "toml") {
            let text = std::fs::read_to_string(&p).unwrap();
            // Mesh files are looked up beside the scene; seeds use primitives only.
            if !text.contains("mesh =") {
                put(
                    root,
                    "seeds",
                    "scene",
                    &p.file_name().unwrap().to_string_lossy(),
                    text.as_bytes(),
                );
            }
        }
    }
    let minimal = "[[object]]\nprimitive = \"sphere\"\n";
    put(root, "seeds", "scene", "minimal.toml", minimal.as_bytes());
    let cases = [
        (
            "bad-ground-resolution.toml",
            "[[object]]\nprimitive = \"ground\"\nresolution = 70000\n",
        ),
        (
            "bad-sphere-resolution.toml",
            "[[object]]\nprimitive = \"sphere\"\nresolution = 20\n",
        ),
        (
            "bad-teapot-resolution.toml",
            "[[object]]\nprimitive = \"teapot\"\nresolution = 100000\n",
        ),
        (
            "bad-image-samples.toml",
            "[image]\nwidth = 4096\nheight = 4096\nsamples = 8\n[[object]]\nprimitive = \"sphere\"\n",
        ),
        (
            "bad-exposure.toml",
            "[image]\nexposure = nan\n[[object]]\nprimitive = \"sphere\"\n",
        ),
        (
            "bad-camera-target.toml",
            "[camera]\nposition = [1.0, 1.0, 1.0]\ntarget = [1.0, 1.0, 1.0]\n[[object]]\nprimitive = \"sphere\"\n",
        ),
        (
            "bad-camera-up.toml",
            "[camera]\nup = [0.0, 0.0, 0.0]\n[[object]]\nprimitive = \"sphere\"\n",
        ),
        (
            "bad-sun.toml",
            "[environment]\nsky = { sun_elevation = 200.0 }\n[[object]]\nprimitive = \"sphere\"\n",
        ),
    ];
    for (name, text) in cases {
        put(root, "seeds", "scene", name, text.as_bytes());
    }
}

fn vcut(root: &Path) {
    let mesh = viscut_mesh::primitives::icosphere(0.5, 1);
    let params = viscut_precompute::PrecomputeParams::small(6, 2, 2);
    let dir = tempfile_dir();
    let out = dir.join("sphere.vcut");
    let mut job = viscut_precompute::Precomputer::new(&mesh, &params);
    job.progress = false;
    job.run(&out).unwrap();
    put(
        root,
        "seeds",
        "vcut",
        "icosphere-n64.vcut",
        &std::fs::read(&out).unwrap(),
    );
    std::fs::remove_dir_all(dir).unwrap();
}

fn tempfile_dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("viscut-seeds-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn vcol(root: &Path) {
    let v = viscut_render::compare::VertexColors {
        objects: vec![
            ("teapot".into(), vec![Vec3::new(0.1, 0.2, 0.3), Vec3::ONE]),
            ("ground".into(), vec![Vec3::ZERO]),
        ],
    };
    let dir = tempfile_dir();
    let p = dir.join("two.vcol");
    v.write(&p).unwrap();
    let bytes = std::fs::read(&p).unwrap();
    put(root, "seeds", "vcol", "two-objects.vcol", &bytes);
    let mut trailing = bytes.clone();
    trailing.extend_from_slice(b"xyz");
    put(root, "seeds", "vcol", "bad-trailing.vcol", &trailing);
    std::fs::remove_dir_all(dir).unwrap();
}

fn main() {
    let root = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "fuzz".into()));
    obj(&root);
    ply(&root);
    gltf(&root);
    hdr(&root);
    exr(&root);
    scene(&root);
    vcut(&root);
    vcol(&root);
    println!(
        "seeds and regression inputs written under {}",
        root.display()
    );
}
