//! Replays every input of the fuzz corpora kept in the repository — the seeds and each
//! input that once crashed a target (`fuzz/regressions/<target>/`) — through the
//! target's code path, on stable Rust. A crash here is a regression of a fixed finding.

use std::path::PathBuf;

use viscut_fuzz::Target;

fn corpus(kind: &str, t: Target) -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz")
        .join(kind)
        .join(t.name());
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return Vec::new();
    };
    let mut files: Vec<PathBuf> = entries.flatten().map(|e| e.path()).collect();
    files.sort();
    files
}

#[test]
fn every_regression_input_is_refused_or_read_without_a_crash() {
    let mut total = 0;
    for t in Target::ALL {
        for f in corpus("regressions", t) {
            let data = std::fs::read(&f).unwrap();
            // Refused or read, the answer is not the point: reaching it is.
            let _ = t.run(&data);
            total += 1;
        }
    }
    assert!(total > 0, "the regression corpus is empty");
}

#[test]
fn every_seed_is_read() {
    for t in Target::ALL {
        for f in corpus("seeds", t) {
            let data = std::fs::read(&f).unwrap();
            let name = f.file_name().unwrap().to_string_lossy();
            // Seeds named "bad-…" are hand-made edge cases that must be refused.
            let accepted = t.run(&data);
            assert_eq!(
                accepted,
                !name.starts_with("bad-"),
                "{}: {} {}",
                t.name(),
                f.display(),
                if accepted {
                    "was accepted"
                } else {
                    "was refused"
                }
            );
        }
    }
}
