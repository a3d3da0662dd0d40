//! Scene refusals: every error names the file, the line and the key.

use std::path::Path;

use viscut_scene::folders::Folders;
use viscut_scene::scene::{Scene, SceneError};

fn parse(text: &str) -> Result<Scene, SceneError> {
    Scene::parse(
        text,
        Path::new("test.toml"),
        Path::new("."),
        &Folders::none(),
    )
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
