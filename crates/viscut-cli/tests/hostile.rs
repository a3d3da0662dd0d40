//! Issue 14 at the command line: bad values and files get a message naming the file
//! and the problem and a non-zero exit; outputs go only where they may.

use std::path::Path;
use std::process::{Command, Output, Stdio};

fn viscut(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_viscut"))
        .args(args)
        .output()
        .unwrap()
}

/// Asserts failure with every word in standard error, and no panic.
fn fails(args: &[&str], words: &[&str]) {
    let o = viscut(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{args:?} succeeded");
    assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    for w in words {
        assert!(err.contains(w), "{args:?}: {err:?} lacks {w:?}");
    }
}

fn vcol(path: &Path, objects: &[(&str, &[[f32; 3]])]) {
    let mut b = b"VCVCOL01".to_vec();
    b.extend_from_slice(&(objects.len() as u32).to_le_bytes());
    for (name, c) in objects {
        b.extend_from_slice(&(name.len() as u32).to_le_bytes());
        b.extend_from_slice(name.as_bytes());
        b.extend_from_slice(&(c.len() as u64).to_le_bytes());
        for v in *c {
            for x in v {
                b.extend_from_slice(&x.to_le_bytes());
            }
        }
    }
    std::fs::write(path, b).unwrap();
}

#[test]
fn compare_refuses_meaningless_references() {
    let d = tempfile::tempdir().unwrap();
    let p = |n: &str| d.path().join(n).display().to_string();
    vcol(
        Path::new(&p("a.vcol")),
        &[("x", &[[1.0, 1.0, 1.0], [0.5, 0.5, 0.5]])],
    );
    vcol(
        Path::new(&p("nan.vcol")),
        &[("x", &[[1.0, f32::NAN, 1.0], [0.5, 0.5, 0.5]])],
    );
    vcol(Path::new(&p("zero.vcol")), &[("x", &[[0.0; 3], [0.0; 3]])]);
    vcol(
        Path::new(&p("renamed.vcol")),
        &[("y", &[[1.0; 3], [0.5; 3]])],
    );
    vcol(Path::new(&p("short.vcol")), &[("x", &[[1.0; 3]])]);
    fails(
        &["compare", &p("a.vcol"), &p("nan.vcol")],
        &["nan.vcol", "non-finite", "reference"],
    );
    fails(
        &["compare", &p("a.vcol"), &p("zero.vcol")],
        &["zero.vcol", "zero everywhere", "mean absolute error"],
    );
    fails(
        &["compare", &p("a.vcol"), &p("renamed.vcol")],
        &["renamed.vcol", "names"],
    );
    fails(
        &["compare", &p("a.vcol"), &p("short.vcol")],
        &["short.vcol", "vertex counts"],
    );
    let mut trailing = std::fs::read(p("a.vcol")).unwrap();
    trailing.push(7);
    std::fs::write(p("t.vcol"), trailing).unwrap();
    fails(
        &["compare", &p("t.vcol"), &p("a.vcol")],
        &["t.vcol", "1 bytes after the last object"],
    );
    let ok = viscut(&["compare", &p("a.vcol"), &p("a.vcol")]);
    assert!(ok.status.success());
    assert!(String::from_utf8_lossy(&ok.stdout).contains("relative RMS error 0.0000%"));
}

#[test]
fn compare_against_a_scene_with_other_objects_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let scene = d.path().join("s.toml");
    std::fs::write(
        &scene,
        "[precompute]\nlog2_n = 6\nspheres = 2\ngrid = 2\n[[object]]\nname = \"ball\"\nprimitive = \"sphere\"\nresolution = 0\n",
    )
    .unwrap();
    let a = d.path().join("a.vcol");
    vcol(&a, &[("ball", &[[1.0; 3]; 3])]);
    let heat = d.path().join("h.png");
    let (a, s, h) = (
        a.display().to_string(),
        scene.display().to_string(),
        heat.display().to_string(),
    );
    fails(
        &["compare", &a, &a, "--heatmap", &h, "--scene", &s],
        &["a.vcol", "holds the objects ball (3)", "ball (12)"],
    );
    assert!(!heat.exists(), "no half-made heat map");
}

#[test]
fn outputs_go_only_to_regular_files_in_existing_folders() {
    let d = tempfile::tempdir().unwrap();
    let mesh = d.path().join("t.obj");
    std::fs::write(
        &mesh,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
    )
    .unwrap();
    let m = mesh.display().to_string();
    let deep = d.path().join("no/such/folder/t.vcut").display().to_string();
    fails(
        &["precompute", &m, "-o", &deep, "--log2-n", "6", "-q"],
        &["no/such/folder", "does not exist", "--parents"],
    );
    assert!(!d.path().join("no").exists());
    fails(
        &["precompute", &m, "-o", "/dev/null", "--log2-n", "6", "-q"],
        &["/dev/null", "not a regular file"],
    );
    let folder = d.path().join("f.vcut");
    std::fs::create_dir(&folder).unwrap();
    fails(
        &["precompute", &m, "-o", &folder.display().to_string(), "-q"],
        &["f.vcut", "not a regular file"],
    );
    let scene = d.path().join("s.toml");
    std::fs::write(&scene, "[[object]]\nprimitive = \"sphere\"\n").unwrap();
    fails(
        &["precompute", &scene.display().to_string(), "-o", "x.vcut"],
        &["s.toml", "is a scene", "viscut render"],
    );
    fails(
        &["inspect", &folder.display().to_string()],
        &["f.vcut", "not a regular file"],
    );
    fails(
        &[
            "precompute",
            &d.path().display().to_string(),
            "-o",
            "x.vcut",
        ],
        &["unknown mesh format"],
    );
    // A second output that cannot be written is refused before any work: the first
    // is not left written.
    let (img, bad) = (d.path().join("r.exr"), deep.replace("t.vcut", "m.png"));
    let (scene, img) = (scene.display().to_string(), img.display().to_string());
    for args in [
        vec![
            "reference",
            &scene,
            "--per-pixel",
            "-o",
            &img,
            "--mask",
            &bad,
        ],
        vec!["render", &scene, "-o", &img, "--vertex-colors", &bad],
    ] {
        fails(&args, &["no/such/folder", "does not exist"]);
        assert!(!d.path().join("r.exr").exists(), "{args:?}");
    }
}

#[test]
fn command_line_values_are_checked_like_scene_values() {
    let d = tempfile::tempdir().unwrap();
    let scene = d.path().join("s.toml");
    std::fs::write(&scene, "[[object]]\nprimitive = \"sphere\"\n").unwrap();
    let s = scene.display().to_string();
    let out = d.path().join("o.png").display().to_string();
    fails(
        &["render", &s, "-o", &out, "--rotate", "nan"],
        &["--rotate", "finite"],
    );
    fails(
        &["render", &s, "-o", &out, "--exposure", "inf"],
        &["--exposure", "±64"],
    );
    fails(
        &[
            "render", &s, "-o", &out, "--width", "16384", "--height", "16384",
        ],
        &["samples", "limit"],
    );
    fails(
        &["render", &s, "-o", &out, "--move", "sphere=nan,0,0"],
        &["--move", "finite"],
    );
    // A negative number after a flag is a value, not an option; the run then fails
    // for the scene's own reason (no data is precomputed here: the exposure is checked
    // first), never with "unexpected argument".
    let o = viscut(&["render", &s, "-o", &out, "--exposure", "-1000"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("±64") && !err.contains("unexpected argument"),
        "{err}"
    );
}

#[test]
fn a_closed_pipe_ends_the_program_quietly() {
    let d = tempfile::tempdir().unwrap();
    let a = d.path().join("a.vcol");
    let many: Vec<[f32; 3]> = vec![[1.0; 3]; 4];
    let names: Vec<String> = (0..5000).map(|i| format!("object{i}")).collect();
    let objects: Vec<(&str, &[[f32; 3]])> = names.iter().map(|n| (n.as_str(), &many[..])).collect();
    vcol(&a, &objects);
    let a = a.display().to_string();
    let mut child = Command::new(env!("CARGO_BIN_EXE_viscut"))
        .args(["compare", &a, &a])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
}

/// Issue 14, item 6: a scene file's mesh outside its folder is refused, naming the
/// key, the path and the flag; `--allow` (or VISCUT_ALLOW) lets it be read.
#[test]
fn a_scene_reads_outside_its_folder_only_when_allowed() {
    let d = tempfile::tempdir().unwrap();
    let (scenes, models) = (d.path().join("scenes"), d.path().join("models"));
    std::fs::create_dir_all(&scenes).unwrap();
    std::fs::create_dir_all(&models).unwrap();
    std::fs::write(
        models.join("tri.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n",
    )
    .unwrap();
    let scene = scenes.join("s.toml");
    std::fs::write(
        &scene,
        "[precompute]\nlog2_n = 6\nspheres = 2\ngrid = 2\n[image]\nwidth = 8\nheight = 8\n[[object]]\nmesh = \"../models/tri.obj\"\n",
    )
    .unwrap();
    let s = scene.display().to_string();
    let out = d.path().join("o.png").display().to_string();
    fails(
        &["render", &s, "-o", &out, "--quiet"],
        &[
            "s.toml",
            "object[0].mesh",
            "../models/tri.obj",
            "leads outside",
            "--allow",
        ],
    );
    assert!(!Path::new(&out).exists());
    let m = models.display().to_string();
    let o = viscut(&["render", &s, "-o", &out, "--quiet", "--allow", &m]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = Command::new(env!("CARGO_BIN_EXE_viscut"))
        .args(["render", &s, "-o", &out, "--quiet"])
        .env("VISCUT_ALLOW", &m)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    fails(
        &["render", &s, "-o", &out, "--allow", "/nonexistent-folder"],
        &["cannot allow", "/nonexistent-folder"],
    );
}
