//! Where the shared test and benchmark assets are.
//!
//! The project reads real models and environment maps from `../shared/data` beside the
//! project root, never from the repository itself. `VISCUT_DATA` overrides the
//! location (CI sets it when it tests a clone made elsewhere).

use std::path::PathBuf;

/// The shared data folder, if it exists: `$VISCUT_DATA`, else `<workspace>/../shared/data`.
pub fn shared_data() -> Option<PathBuf> {
    let p = match std::env::var_os("VISCUT_DATA") {
        Some(v) => PathBuf::from(v),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data"),
    };
    p.is_dir().then(|| p.canonicalize().unwrap_or(p))
}

/// A file of the shared data folder, or `None` with a message saying the test skips.
pub fn shared_file(relative: &str) -> Option<PathBuf> {
    match shared_data() {
        Some(d) if d.join(relative).is_file() => Some(d.join(relative)),
        _ => {
            eprintln!(
                "skipped: shared data file {relative} is absent (set VISCUT_DATA or provide ../shared/data)"
            );
            None
        }
    }
}
