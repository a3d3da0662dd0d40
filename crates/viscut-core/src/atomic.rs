//! Atomic file writes: an output is written to a temporary file beside it, synced and
//! renamed over it, so a reader sees the old file or the new one, never a part, and a
//! failed write leaves none (`docs/FORMAT.md`, "Writing"). Every file viscut writes goes
//! through [`temp_beside`].

use std::io::Write;
use std::path::Path;

/// A temporary file in `path`'s folder, named with `path`'s extension, to be persisted
/// over `path` once complete: the one mechanism behind every atomic write of viscut
/// (a reader never sees a half-written output, and a failed write leaves none).
pub fn temp_beside(path: &Path) -> std::io::Result<tempfile::NamedTempFile> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    tempfile::Builder::new()
        .suffix(&format!(
            ".{}",
            path.extension().and_then(|e| e.to_str()).unwrap_or("tmp")
        ))
        .tempfile_in(dir)
}

/// Writes `bytes` to `path` atomically (through [`temp_beside`], synced, then renamed),
/// with the usual permissions.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut tmp = temp_beside(path)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_data()?;
    tmp.persist(path).map_err(|e| e.error)?;
    make_readable(path)
}

/// Gives a file written through a temporary file the usual permissions (rw-r--r--):
/// temporary files are created private.
pub fn make_readable(path: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o644))?;
    }
    #[cfg(not(unix))]
    let _ = path;
    Ok(())
}
