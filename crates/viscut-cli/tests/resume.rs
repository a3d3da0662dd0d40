//! A precomputation killed at any point and started again finishes with a file
//! byte-identical to an uninterrupted run.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn viscut() -> Command {
    Command::new(env!("CARGO_BIN_EXE_viscut"))
}

/// An icosphere with a dent, written as OBJ (no shared data needed).
fn write_mesh(dir: &Path) -> PathBuf {
    let m = viscut_mesh::primitives::icosphere(1.0, 3);
    let mut s = String::new();
    for p in &m.positions {
        let dent = if p.y > 0.6 { 0.6 } else { 1.0 };
        s += &format!("v {} {} {}\n", p.x, p.y * dent, p.z);
    }
    for t in &m.triangles {
        s += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    let p = dir.join("dented.obj");
    std::fs::write(&p, s).unwrap();
    p
}

const ARGS: &[&str] = &[
    "--log2-n",
    "12",
    "--spheres",
    "12",
    "--grid",
    "6",
    "--chunk-vertices",
    "32",
    "--chunk-points",
    "48",
    "--backend",
    "bvh",
    "--quiet",
];

/// `viscut precompute MESH -o OUT` with the small parameters.
fn precompute(mesh: &Path, out: &Path) -> Command {
    let mut c = viscut();
    c.arg("precompute").arg(mesh).arg("-o").arg(out).args(ARGS);
    c
}

fn chunks(out: &Path) -> usize {
    let mut partial = out.as_os_str().to_owned();
    partial.push(".partial");
    std::fs::read_dir(PathBuf::from(partial))
        .map(|d| {
            d.flatten()
                .filter(|e| e.path().extension().is_some_and(|x| x == "chunk"))
                .count()
        })
        .unwrap_or(0)
}

#[test]
fn killed_runs_resume_to_the_same_bytes() {
    let d = tempfile::tempdir().unwrap();
    let mesh = write_mesh(d.path());
    let clean = d.path().join("clean.vcut");
    let st = precompute(&mesh, &clean).status().unwrap();
    assert!(st.success());
    let want = std::fs::read(&clean).unwrap();

    let out = d.path().join("resumed.vcut");
    // Kill after a few chunks, then after more (in the VCF part), then finish.
    for target in [3usize, 25, 40] {
        let mut child = viscut()
            .arg("precompute")
            .arg(&mesh)
            .arg("-o")
            .arg(&out)
            .args(ARGS)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let t0 = Instant::now();
        while chunks(&out) < target && t0.elapsed() < Duration::from_secs(120) {
            if child.try_wait().unwrap().is_some() {
                break;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        let _ = child.kill();
        let _ = child.wait();
        assert!(
            !out.exists() || chunks(&out) == 0,
            "a killed run leaves no finished file"
        );
    }
    let st = viscut()
        .arg("precompute")
        .arg(&mesh)
        .arg("-o")
        .arg(&out)
        .args(ARGS)
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&st.stdout).unwrap();
    assert!(report["chunks_resumed"].as_u64().unwrap() > 0, "{report}");
    assert_eq!(
        std::fs::read(&out).unwrap(),
        want,
        "resumed file differs from the clean run"
    );
}

#[test]
fn bad_input_fails_cleanly_without_output() {
    let d = tempfile::tempdir().unwrap();
    let bad = d.path().join("bad.obj");
    std::fs::write(&bad, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n").unwrap();
    let out = d.path().join("x.vcut");
    let o = viscut()
        .arg("precompute")
        .arg(&bad)
        .arg("-o")
        .arg(&out)
        .args(ARGS)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("bad.obj") && (err.contains("vertex 8") || err.contains("out of bounds")),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out.exists());
    // A corrupted data file is refused by inspect with a clear message.
    let mesh = write_mesh(d.path());
    let good = d.path().join("good.vcut");
    assert!(
        viscut()
            .arg("precompute")
            .arg(&mesh)
            .arg("-o")
            .arg(&good)
            .args(ARGS)
            .status()
            .unwrap()
            .success()
    );
    let mut bytes = std::fs::read(&good).unwrap();
    let n = bytes.len();
    bytes[n - 10] ^= 0xff;
    std::fs::write(&good, &bytes).unwrap();
    let o = viscut().arg("inspect").arg(&good).output().unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("corrupted") && !err.contains("panicked"),
        "{err}"
    );
}

/// Issue 14, 5.: two precomputes writing one output at once. Each either finishes or
/// fails with a message; the file left is whole and byte-identical to a single run's.
#[test]
fn two_runs_to_one_output_at_once_leave_a_whole_file() {
    let d = tempfile::tempdir().unwrap();
    let mesh = write_mesh(d.path());
    let single = d.path().join("single.vcut");
    let ok = precompute(&mesh, &single).status().unwrap();
    assert!(ok.success());
    let out = d.path().join("both.vcut");
    let spawn = || {
        precompute(&mesh, &out)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (spawn(), spawn());
    let results = [a.wait_with_output().unwrap(), b.wait_with_output().unwrap()];
    for r in &results {
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(!err.contains("panicked"), "{err}");
        if !r.status.success() {
            assert!(err.contains("error:"), "a failure says why: {err}");
        }
    }
    assert!(
        results.iter().any(|r| r.status.success()),
        "one run finishes"
    );
    assert_eq!(
        std::fs::read(&out).unwrap(),
        std::fs::read(&single).unwrap(),
        "the file left is a whole one"
    );
}
