//! The partial folder of a run, `<output>.partial/`: where finished chunks are kept
//! until the data file is assembled, with a manifest that says whose chunks they are
//! (the source hash, and the back end and codings that shaped them). A run that finds
//! a folder with its own manifest resumes from the chunks in it; any other folder is
//! started afresh.

use std::path::{Path, PathBuf};

use crate::PrecomputeError;

/// `<out>.partial`, where chunks of a run are kept until it finishes.
pub fn partial_dir(out: &Path) -> PathBuf {
    let mut s = out.as_os_str().to_owned();
    s.push(".partial");
    PathBuf::from(s)
}

/// Makes sure the partial folder belongs to this data, back end and coding; starts it
/// afresh otherwise.
pub(crate) fn prepare_partial(
    dir: &Path,
    hash: &[u8; 32],
    layout: &str,
) -> Result<(), PrecomputeError> {
    let io = |e: std::io::Error| PrecomputeError::Io {
        path: dir.to_path_buf(),
        source: e,
    };
    let manifest = dir.join("manifest");
    let want = format!(
        "{}\n{layout}\n",
        hash.iter().map(|b| format!("{b:02x}")).collect::<String>()
    );
    match std::fs::read_to_string(&manifest) {
        Ok(m) if m == want => return Ok(()),
        Ok(_) => std::fs::remove_dir_all(dir).map_err(io)?,
        Err(_) if dir.exists() => std::fs::remove_dir_all(dir).map_err(io)?,
        Err(_) => {}
    }
    std::fs::create_dir_all(dir).map_err(io)?;
    viscut_core::atomic::write_atomic(&manifest, want.as_bytes()).map_err(io)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_partial_folder_sits_beside_the_output() {
        assert_eq!(
            partial_dir(Path::new("cache/bunny.vcut")),
            Path::new("cache/bunny.vcut.partial")
        );
    }

    #[test]
    fn a_folder_is_kept_only_for_its_own_manifest() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("x.vcut.partial");
        let chunk = dir.join("svc-00000.chunk");
        prepare_partial(&dir, &[7; 32], "bvh height bit bit").unwrap();
        let manifest = std::fs::read_to_string(dir.join("manifest")).unwrap();
        assert_eq!(
            manifest,
            format!("{}\nbvh height bit bit\n", "07".repeat(32))
        );
        std::fs::write(&chunk, b"chunk").unwrap();
        // The same data, back end and codings: resumed, chunks kept.
        prepare_partial(&dir, &[7; 32], "bvh height bit bit").unwrap();
        assert!(chunk.exists());
        // Another coding: started afresh.
        prepare_partial(&dir, &[7; 32], "bvh index bit bit").unwrap();
        assert!(!chunk.exists());
        std::fs::write(&chunk, b"chunk").unwrap();
        // Another hash: started afresh.
        prepare_partial(&dir, &[8; 32], "bvh index bit bit").unwrap();
        assert!(!chunk.exists());
        // No manifest at all: started afresh.
        std::fs::remove_file(dir.join("manifest")).unwrap();
        std::fs::write(&chunk, b"chunk").unwrap();
        prepare_partial(&dir, &[8; 32], "bvh index bit bit").unwrap();
        assert!(!chunk.exists());
        assert!(dir.join("manifest").exists());
    }
}
