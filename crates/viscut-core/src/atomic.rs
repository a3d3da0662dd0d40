//! Atomic file writes: an output is written to a temporary file beside it, synced and
//! renamed over it, so a reader sees the old file or the new one, never a part, and a
//! failed write leaves none (`docs/FORMAT.md`, "Writing"). Every file viscut writes goes
//! through [`temp_beside`].
//!
//! An output replaces only a regular file (never a device, a folder or a pipe that
//! happens to carry the name), and its folder must exist: viscut creates folders only
//! where the user asks for it ([`create_parents`]). Both are checked before anything is
//! written ([`check_output`]), and long jobs check at their start that the folder takes
//! a file at all ([`check_writable`]).

use std::io::{Error, ErrorKind, Write};
use std::path::Path;

/// The folder an output goes to (`.` for a bare file name).
fn folder_of(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Refuses an output path that is not a regular file (when it exists) or whose folder
/// does not exist; the error says which and names the path.
pub fn check_output(path: &Path) -> std::io::Result<()> {
    match std::fs::metadata(path) {
        Ok(m) if !m.is_file() => {
            return Err(Error::new(
                ErrorKind::InvalidInput,
                format!(
                    "{} exists and is not a regular file; viscut replaces only regular files",
                    path.display()
                ),
            ));
        }
        Ok(_) => {}
        Err(e) if e.kind() == ErrorKind::NotFound => {}
        Err(e) => return Err(Error::new(e.kind(), format!("{}: {e}", path.display()))),
    }
    let dir = folder_of(path);
    match std::fs::metadata(dir) {
        Ok(m) if m.is_dir() => Ok(()),
        Ok(_) => Err(Error::new(
            ErrorKind::InvalidInput,
            format!("{} is not a folder", dir.display()),
        )),
        Err(e) if e.kind() == ErrorKind::NotFound => Err(Error::new(
            ErrorKind::NotFound,
            format!(
                "the output folder {} does not exist; create it first",
                dir.display()
            ),
        )),
        Err(e) => Err(Error::new(e.kind(), format!("{}: {e}", dir.display()))),
    }
}

/// Creates the missing folders above `path`: only on the user's request (`--parents`).
pub fn create_parents(path: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(folder_of(path))
}

/// [`check_output`], then proves that the folder takes a new file by creating and
/// removing one: for jobs that would otherwise find out only after hours of work.
pub fn check_writable(path: &Path) -> std::io::Result<()> {
    check_output(path)?;
    let dir = folder_of(path);
    tempfile::Builder::new()
        .prefix(".viscut-write-check")
        .tempfile_in(dir)
        .map(drop)
        .map_err(|e| Error::new(e.kind(), format!("cannot write in {}: {e}", dir.display())))
}

/// A temporary file in `path`'s folder, named with `path`'s extension, to be persisted
/// over `path` once complete: the one mechanism behind every atomic write of viscut
/// (a reader never sees a half-written output, and a failed write leaves none).
/// The path is checked first ([`check_output`]).
pub fn temp_beside(path: &Path) -> std::io::Result<tempfile::NamedTempFile> {
    check_output(path)?;
    let dir = folder_of(path);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outputs_replace_only_regular_files_in_existing_folders() {
        let d = tempfile::tempdir().unwrap();
        let f = d.path().join("a.txt");
        write_atomic(&f, b"one").unwrap();
        write_atomic(&f, b"two").unwrap();
        assert_eq!(std::fs::read(&f).unwrap(), b"two");
        let e = write_atomic(d.path(), b"x").unwrap_err().to_string();
        assert!(e.contains("is not a regular file"), "{e}");
        let deep = d.path().join("missing/b.txt");
        let e = write_atomic(&deep, b"x").unwrap_err().to_string();
        assert!(e.contains("missing") && e.contains("does not exist"), "{e}");
        assert!(!deep.parent().unwrap().exists(), "no folder was made");
        create_parents(&deep).unwrap();
        write_atomic(&deep, b"x").unwrap();
        #[cfg(unix)]
        {
            let e = check_output(Path::new("/dev/null"))
                .unwrap_err()
                .to_string();
            assert!(
                e.contains("/dev/null") && e.contains("not a regular file"),
                "{e}"
            );
        }
        check_writable(&d.path().join("c.vcut")).unwrap();
        let left: Vec<_> = std::fs::read_dir(d.path()).unwrap().collect();
        assert_eq!(left.len(), 2, "the write check leaves nothing behind");
    }
}
