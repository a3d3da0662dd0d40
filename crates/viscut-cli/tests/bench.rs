//! `viscut bench --small`: both of the paper's scenes, end to end, at N = 2^10 with
//! fields of 4 × 6 × 4 × 4 — a test of the bench command itself. The three methods
//! (the baseline [2]+[6], the paper's literal counter merge, ours) must give the same
//! colours and the same images within rounding, and the report must hold every figure
//! of Table 1.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The shared data folder, with the two models the bench scenes read; `None` (the test
/// is skipped) when it is absent.
fn shared_data() -> Option<PathBuf> {
    let Some(data) = viscut_testkit::data_dir::shared_data() else {
        eprintln!("skipped: ../shared/data is absent (set VISCUT_DATA); the bench scenes need it");
        return None;
    };
    for model in [
        "models/teapot_utah_npm_3644v.obj",
        "models/bunny_cgal_37k.ply",
    ] {
        assert!(
            data.join(model).exists(),
            "{} is missing from the shared data",
            model
        );
    }
    Some(data)
}

/// The repository's scenes copied into `dir`/scenes, reading the data found.
fn write_scenes(dir: &Path, data: &Path) -> PathBuf {
    // The repository's scenes read ../../shared/data; point them at the data found
    // (VISCUT_DATA may put it elsewhere).
    let scenes = dir.join("scenes");
    std::fs::create_dir(&scenes).unwrap();
    for name in ["teapot.toml", "bunny.toml"] {
        let text = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../scenes")
                .join(name),
        )
        .unwrap();
        let data = std::path::absolute(data).unwrap();
        let text = text.replace("../../shared/data", &data.display().to_string());
        std::fs::write(scenes.join(name), text).unwrap();
    }
    scenes
}

/// `viscut bench --small` on both scenes, one run, its report in `json`.
fn run_small_bench(scenes: &Path, out: &Path, json: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_viscut"))
        .args([
            "bench", "--small", "--runs", "1", "--scene", "all", "--quiet",
        ])
        .args(["--backend", "bvh", "--scenes-dir"])
        .arg(scenes)
        // The copied scenes read the shared data by its absolute path.
        .arg("--allow")
        .arg(viscut_testkit::data_dir::shared_data().unwrap())
        .arg("--out")
        .arg(out)
        .arg("--json")
        .arg(json)
        .output()
        .unwrap()
}

/// One method's figures: positive timings and data, and the baseline's error.
fn check_method(name: &str, m: &serde_json::Value, base: &serde_json::Value) {
    for key in [
        "data_bytes",
        "brdf_edit",
        "view_change",
        "light_change",
        "object_move",
        "merge",
    ] {
        let v = m[key].as_f64().unwrap();
        assert!(
            v > 0.0 && v.is_finite(),
            "{name} {}: {key} = {v}",
            m["method"]
        );
    }
    // Same data, same discretisation: the same error against the reference.
    let (e, eb) = (
        m["error"]["rel_rms"].as_f64().unwrap(),
        base["error"]["rel_rms"].as_f64().unwrap(),
    );
    assert!((e - eb).abs() <= 1e-4 * eb.max(1e-6), "{name}: {e} vs {eb}");
    // Fields of 4 spheres are far too coarse for accurate shadows (the teapots'
    // error is about 40% here, 3.4% at paper resolution): only sanity is checked.
    assert!(
        e > 0.0 && e < 1.0,
        "{name}: error {e} against the reference"
    );
}

/// One scene of the report: N, the methods' agreement, every method's figures.
fn check_scene(s: &serde_json::Value) {
    let name = s["scene"].as_str().unwrap_or("?");
    assert_eq!(s["directions"], 1024, "{name}");
    let diff = s["max_method_difference"].as_f64().unwrap();
    assert!(diff < 1e-4, "{name}: methods differ by {diff:e} × RMS");
    let img = s["max_image_difference"].as_u64().unwrap();
    assert!(img <= 1, "{name}: images differ by {img} levels");
    let methods = s["methods"].as_array().unwrap();
    assert_eq!(methods.len(), 3, "{name}");
    let base = &methods[0];
    for m in methods {
        check_method(name, m, base);
    }
    // Height coding is smaller than the baseline's index coding.
    assert!(
        methods[2]["data_bytes"].as_u64().unwrap() < base["data_bytes"].as_u64().unwrap(),
        "{name}"
    );
}

#[test]
fn the_small_bench_runs_and_the_methods_agree() {
    let Some(data) = shared_data() else {
        return;
    };
    let d = tempfile::tempdir().unwrap();
    let json = d.path().join("report.json");
    let scenes = write_scenes(d.path(), &data);
    let out = run_small_bench(&scenes, d.path(), &json);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "bench failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The Markdown table is laid out like the paper's, with the paper's figures in it.
    assert!(stdout.contains("| teapot"), "{stdout}");
    assert!(stdout.contains("| bunny"), "{stdout}");
    let r: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(r["quick"], true);
    let scenes = r["scenes"].as_array().unwrap();
    assert_eq!(scenes.len(), 2);
    for s in scenes {
        check_scene(s);
    }
}
