//! The folders a scene file's paths may lead into (docs/DESIGN.md, "Untrusted input").
//!
//! A scene names files — meshes, an environment map, the data folder (`cache`) — and
//! a scene from someone else must not make viscut read or write outside the folders
//! the user meant: `mesh = "/etc/passwd"` or `cache = "../../.ssh"`. So every path a
//! scene file names must lead, with `..` and symbolic links followed as the operating
//! system follows them, into the scene's own folder or into a folder the user allows
//! ([`Folders`], `--allow DIR` or `VISCUT_ALLOW` on the command line). A path that
//! leaves them is refused with the key and the path named.
//!
//! The check is on the path the file will be opened by: the path is made absolute and
//! canonicalised by the operating system ([`std::fs::canonicalize`]), so `a/../b`,
//! `./b` and a link to `b` are judged where they really lead, not by their spelling. A
//! path that does not exist yet (a data folder made on first use) is judged by its
//! deepest existing ancestor, and the rest must then be plain names (no `..`).
//! Paths set by the program itself after reading (`--cache`, the viewer's map field)
//! are the user's own and are not checked.

use std::path::{Component, Path, PathBuf};

/// The folders, beyond the scene's own, that a scene's paths may lead into.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Folders {
    /// Canonical folders.
    allowed: Vec<PathBuf>,
}

/// Why a folder cannot be allowed.
#[derive(Debug, thiserror::Error)]
#[error("cannot allow {}: {reason}", path.display())]
pub struct FolderError {
    /// The folder as given.
    pub path: PathBuf,
    /// What is wrong with it.
    pub reason: String,
}

/// The environment variable of folders a scene may read from, an OS path list (`:`
/// between folders on Unix).
pub const ALLOW_VAR: &str = "VISCUT_ALLOW";

impl Folders {
    /// Only the scene's own folder.
    pub fn none() -> Self {
        Self::default()
    }

    /// The scene's folder and `dirs`, each of which must be an existing folder.
    pub fn allowing<P: AsRef<Path>>(
        dirs: impl IntoIterator<Item = P>,
    ) -> Result<Self, FolderError> {
        let mut allowed = Vec::new();
        for d in dirs {
            let d = d.as_ref();
            let c = std::fs::canonicalize(d).map_err(|e| FolderError {
                path: d.to_path_buf(),
                reason: e.to_string(),
            })?;
            if !c.is_dir() {
                return Err(FolderError {
                    path: d.to_path_buf(),
                    reason: "not a folder".into(),
                });
            }
            allowed.push(c);
        }
        Ok(Self { allowed })
    }

    /// `dirs` and the folders of [`ALLOW_VAR`] (empty entries skipped).
    pub fn allowing_with_env<P: AsRef<Path>>(
        dirs: impl IntoIterator<Item = P>,
    ) -> Result<Self, FolderError> {
        let mut all: Vec<PathBuf> = dirs.into_iter().map(|d| d.as_ref().to_path_buf()).collect();
        if let Some(v) = std::env::var_os(ALLOW_VAR) {
            all.extend(std::env::split_paths(&v).filter(|p| !p.as_os_str().is_empty()));
        }
        Self::allowing(all)
    }

    /// The allowed folders besides a scene's own (canonical).
    pub fn allowed(&self) -> &[PathBuf] {
        &self.allowed
    }

    /// `written`, a path from a scene file in `base`, resolved against `base`; an
    /// error (a sentence) when it leads outside `base` and the allowed folders.
    pub fn resolve(&self, base: &Path, written: &Path) -> Result<PathBuf, String> {
        let base = if base.as_os_str().is_empty() {
            Path::new(".")
        } else {
            base
        };
        let joined = base.join(written);
        let real =
            real_path(&joined).map_err(|e| format!("cannot resolve {}: {e}", written.display()))?;
        let home = std::fs::canonicalize(base)
            .map_err(|e| format!("cannot resolve the scene's folder {}: {e}", base.display()))?;
        if real.starts_with(&home) || self.allowed.iter().any(|a| real.starts_with(a)) {
            return Ok(joined);
        }
        Err(format!(
            "{} leads outside the scene's folder {} (to {}); a scene reads and writes only inside its folder, or in a folder allowed with --allow DIR or {ALLOW_VAR}",
            written.display(),
            home.display(),
            real.display()
        ))
    }
}

/// Where `p` really leads: the canonical path of its deepest existing ancestor, then
/// the rest, which must be plain names.
fn real_path(p: &Path) -> std::io::Result<PathBuf> {
    let p = std::path::absolute(p)?;
    let mut head = p.as_path();
    let mut tail = Vec::new();
    loop {
        match std::fs::canonicalize(head) {
            Ok(c) => {
                return Ok(tail.iter().rev().fold(c, |acc, name| acc.join(name)));
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                let Some(Component::Normal(name)) = head.components().next_back() else {
                    return Err(std::io::Error::other(
                        "\"..\" after a folder that does not exist",
                    ));
                };
                tail.push(name.to_os_string());
                head = head.parent().expect("a path ending in a name has a parent");
            }
            Err(e) => return Err(e),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_inside_the_folder_resolve_and_others_are_refused() {
        let root = tempfile::tempdir().unwrap();
        let scene = root.path().join("scene");
        let outside = root.path().join("outside");
        std::fs::create_dir_all(scene.join("models")).unwrap();
        std::fs::create_dir_all(&outside).unwrap();
        std::fs::write(scene.join("models/a.obj"), "").unwrap();
        std::fs::write(outside.join("b.obj"), "").unwrap();
        let f = Folders::none();
        assert_eq!(
            f.resolve(&scene, Path::new("models/a.obj")).unwrap(),
            scene.join("models/a.obj")
        );
        // Spelled with `..` but inside.
        f.resolve(&scene, Path::new("models/../models/a.obj"))
            .unwrap();
        // Not yet made: judged by its existing ancestor.
        f.resolve(&scene, Path::new("cache/new")).unwrap();
        for bad in ["../outside/b.obj", "/etc/passwd", "models/../../outside"] {
            let e = f.resolve(&scene, Path::new(bad)).unwrap_err();
            assert!(e.contains(bad) && e.contains("--allow"), "{bad}: {e}");
        }
        // Where a missing folder's ".." leads cannot be known: refused.
        let e = f
            .resolve(&scene, Path::new("cache/../../outside"))
            .unwrap_err();
        assert!(e.contains("does not exist"), "{e}");
        // Allowed by name.
        let g = Folders::allowing([&outside]).unwrap();
        g.resolve(&scene, Path::new("../outside/b.obj")).unwrap();
        g.resolve(&scene, &outside.join("b.obj")).unwrap();
        assert!(g.resolve(&scene, Path::new("/etc/passwd")).is_err());
    }

    #[cfg(unix)]
    #[test]
    fn a_link_out_of_the_folder_is_judged_where_it_leads() {
        let root = tempfile::tempdir().unwrap();
        let scene = root.path().join("scene");
        std::fs::create_dir_all(&scene).unwrap();
        std::os::unix::fs::symlink("/etc", scene.join("etc")).unwrap();
        let e = Folders::none()
            .resolve(&scene, Path::new("etc/passwd"))
            .unwrap_err();
        assert!(e.contains("leads outside"), "{e}");
    }

    #[test]
    fn a_missing_or_plain_file_cannot_be_allowed() {
        let root = tempfile::tempdir().unwrap();
        let e = Folders::allowing([root.path().join("nope")]).unwrap_err();
        assert!(e.to_string().contains("nope"), "{e}");
        std::fs::write(root.path().join("f"), "").unwrap();
        let e = Folders::allowing([root.path().join("f")]).unwrap_err();
        assert!(e.to_string().ends_with("not a folder"), "{e}");
    }
}
