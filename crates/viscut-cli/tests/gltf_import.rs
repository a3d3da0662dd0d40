//! `viscut import` and the glTF options at the command line (issue 16): a glTF scene
//! becomes a TOML scene that refers to it, renders as the glTF does, and bakes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_viscut"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

fn ok(dir: &Path, args: &[&str]) {
    let o = run(dir, args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

const QUICK: [&str; 13] = [
    "--log2-n",
    "10",
    "--spheres",
    "4",
    "--grid",
    "4",
    "--ground-rings",
    "8",
    "--ground-sectors",
    "16",
    "--width",
    "160",
    "-q",
];

/// A folder holding the Blender test scene as `parts.glb`.
fn folder() -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    std::fs::copy(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/gltf/blender_parts.glb"),
        d.path().join("parts.glb"),
    )
    .unwrap();
    d
}

#[test]
fn an_imported_scene_renders_as_the_gltf_does() {
    let d = folder();
    let dir = d.path();
    ok(dir, &["import", "parts.glb", "-o", "parts.toml"]);
    let text = std::fs::read_to_string(dir.join("parts.toml")).unwrap();
    assert!(
        text.contains("mesh = \"parts.glb\"") && text.contains("node = 2"),
        "{text}"
    );
    assert!(
        !text.contains("albedo_from"),
        "the Blender floor has no texture"
    );
    // From another folder, by absolute paths: the glTF is named absolutely.
    let elsewhere = tempfile::tempdir().unwrap();
    let (glb, toml) = (dir.join("parts.glb"), elsewhere.path().join("far.toml"));
    ok(
        dir,
        &[
            "import",
            glb.to_str().unwrap(),
            "-o",
            toml.to_str().unwrap(),
        ],
    );
    let far = std::fs::read_to_string(&toml).unwrap();
    assert!(far.contains(&glb.display().to_string()), "{far}");
    let mut a = vec![
        "render",
        "parts.glb",
        "-o",
        "glb.png",
        "--vertex-colors",
        "glb.vcol",
    ];
    a.extend(["--bake", "baked.glb"]);
    a.extend(QUICK);
    ok(dir, &a);
    let mut b = vec![
        "render",
        "parts.toml",
        "-o",
        "toml.png",
        "--vertex-colors",
        "toml.vcol",
    ];
    b.extend(QUICK);
    ok(dir, &b);
    assert_eq!(
        std::fs::read(dir.join("glb.vcol")).unwrap(),
        std::fs::read(dir.join("toml.vcol")).unwrap(),
        "the imported scene's colours are the glTF scene's"
    );
    assert!(std::fs::metadata(dir.join("baked.glb")).unwrap().len() > 10_000);
}

#[test]
fn the_gltf_options_are_checked() {
    let d = folder();
    let dir = d.path();
    ok(dir, &["import", "parts.glb", "-o", "parts.toml"]);
    for (args, word) in [
        (
            vec!["render", "parts.toml", "-o", "x.png", "--no-ground"],
            "--no-ground",
        ),
        (
            vec!["render", "parts.glb", "-o", "x.png", "--env", "none.hdr"],
            "none.hdr",
        ),
        (
            vec!["render", "parts.glb", "-o", "x.png", "--bake", "x.gltf"],
            "x.gltf",
        ),
        (vec!["import", "parts.toml", "-o", "y.toml"], "parts.toml"),
    ] {
        let o = run(dir, &args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains(word), "{args:?}: {err}");
    }
    assert!(!dir.join("x.png").exists() && !dir.join("y.toml").exists());
}
