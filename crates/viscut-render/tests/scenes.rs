//! Scene and map refusals, and reading every shared map.

use std::path::Path;

use viscut_render::envmap::load_envmap;
use viscut_render::scene::Scene;

fn parse(text: &str) -> Result<Scene, viscut_render::scene::SceneError> {
    Scene::parse(text, Path::new("test.toml"), Path::new("."))
}

const OK: &str = r#"
[[object]]
primitive = "sphere"
[[object]]
primitive = "ground"
"#;

#[test]
fn a_minimal_scene_parses() {
    let s = parse(OK).unwrap();
    assert_eq!(s.file.objects.len(), 2);
    assert_eq!(s.object_name(1), "ground");
    // And writes back as TOML that parses to the same scene.
    let again = parse(&s.to_toml()).unwrap();
    assert_eq!(again.file, s.file);
}

#[test]
fn refusals_name_file_line_and_key() {
    let cases: &[(&str, &str)] = &[
        (
            "[[object]]\nprimitive = \"sphere\"\ncolour = 3\n",
            "test.toml:3",
        ),
        ("[[object]]\nprimitive = \"cube\"\n", "test.toml:2"),
        (
            "[camera]\nfov = \"wide\"\n[[object]]\nprimitive = \"sphere\"\n",
            "test.toml:2",
        ),
        (
            "[[object]]\nprimitive = \"sphere\"\nmesh = \"x.ply\"\n",
            "object[0]",
        ),
        ("[[object]]\nname = \"a\"\n", "object[0] \"a\""),
        ("x = [\n", "test.toml:"),
        ("", "no objects"),
        (
            "[[object]]\nmesh = \"does-not-exist.ply\"\n",
            "object[0].mesh",
        ),
        (
            "[[object]]\nprimitive = \"sphere\"\nmaterial = { model = \"blinn-phong\", exponent = -3 }\n",
            "object[0].material",
        ),
        (
            "[[object]]\nprimitive = \"sphere\"\nmaterial = { model = \"lambert\", albedo = [2, 0, 0] }\n",
            "object[0].material",
        ),
        (
            "[[object]]\nprimitive = \"sphere\"\nmaterial = { model = \"velvet\" }\n",
            "test.toml:3",
        ),
        (
            "[image]\nwidth = 0\n[[object]]\nprimitive = \"sphere\"\n",
            "image",
        ),
        (
            "[camera]\nfov = 200\n[[object]]\nprimitive = \"sphere\"\n",
            "camera.fov",
        ),
        (
            "[environment]\nmap = \"nope.hdr\"\n[[object]]\nprimitive = \"sphere\"\n",
            "environment.map",
        ),
        (
            "[precompute]\nlog2_n = 40\n[[object]]\nprimitive = \"sphere\"\n",
            "precompute",
        ),
        (
            "[precompute]\nvcf_error = 0.1\n[[object]]\nprimitive = \"sphere\"\n",
            "precompute",
        ),
        (
            "[precompute]\nground_sectors = 2\n[[object]]\nprimitive = \"sphere\"\n",
            "sectors",
        ),
        (
            "[precompute]\nground_near = -1\n[[object]]\nprimitive = \"sphere\"\n",
            "near radius",
        ),
        (
            "[[object]]\nprimitive = \"sphere\"\nfit = -1\n",
            "object[0]",
        ),
        (
            "[[object]]\nprimitive = \"sphere\"\ntranslation = [0, 0]\n",
            "test.toml:3",
        ),
    ];
    for (text, want) in cases {
        let e = parse(text).expect_err(text).to_string();
        assert!(e.contains(want), "{text:?}: {e:?} does not say {want:?}");
        assert!(e.starts_with("test.toml"), "{e}");
    }
}

#[test]
fn bad_maps_are_refused_with_a_reason() {
    let d = tempfile::tempdir().unwrap();
    let write = |n: &str, b: &[u8]| {
        let p = d.path().join(n);
        std::fs::write(&p, b).unwrap();
        p
    };
    for (name, body, want) in [
        ("a.hdr", &b"P6 not radiance"[..], "signature"),
        (
            "b.hdr",
            &b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 8\n\x02\x02"[..],
            "decode",
        ),
        ("c.exr", &b"v/1\x01 this is no exr"[..], "OpenEXR"),
        ("d.png", &b"\x89PNG"[..], "format"),
    ] {
        let p = write(name, body);
        let e = load_envmap(&p).expect_err(name).to_string();
        assert!(
            e.contains(name) && e.to_lowercase().contains(&want.to_lowercase()),
            "{name}: {e}"
        );
    }
    assert!(load_envmap(&d.path().join("missing.hdr")).is_err());
}

#[test]
fn every_shared_map_reads_and_dwab_matches_its_hdr() {
    let Some(dir) = viscut_testkit::data_dir::shared_data() else {
        eprintln!("skipped: ../shared/data is absent");
        return;
    };
    let envs = dir.join("envmaps");
    let mut names: Vec<_> = std::fs::read_dir(&envs)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .collect();
    names.sort();
    for p in &names {
        let l = load_envmap(p).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            (l.map.width(), l.map.height()),
            (1024, 512),
            "{}",
            p.display()
        );
    }
    // The DWAB file is Blender's original of sunset.hdr: same picture up to lossy coding.
    let a = load_envmap(&envs.join("sunset-dwab.exr")).unwrap();
    let b = load_envmap(&envs.join("sunset.hdr")).unwrap();
    assert!(a.encoding.contains("dwab"), "{}", a.encoding);
    let (ia, ib) = (a.map.integral(), b.map.integral());
    for k in 0..3 {
        assert!(
            (ia[k] - ib[k]).abs() / ib[k] < 0.03,
            "channel {k}: {} vs {}",
            ia[k],
            ib[k]
        );
    }
    // PIZ EXR and RGBE of sunrise agree to RGBE's precision.
    let c = load_envmap(&envs.join("sunrise-piz.exr")).unwrap();
    let d = load_envmap(&envs.join("sunrise.hdr")).unwrap();
    let (ic, id) = (c.map.integral(), d.map.integral());
    for k in 0..3 {
        assert!(
            (ic[k] - id[k]).abs() / id[k] < 0.01,
            "channel {k}: {} vs {}",
            ic[k],
            id[k]
        );
    }
    // The sun is there, unclamped.
    let peak = d.map.texels().iter().map(|t| t[0]).fold(0.0f32, f32::max);
    assert!(peak > 1e4, "{peak}");
}
