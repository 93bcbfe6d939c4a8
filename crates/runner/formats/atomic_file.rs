//! Files replaced atomically and safely: written to a temporary file beside
//! the target, then renamed over it, so a reader never sees half a file. A
//! symbolic link is followed (its target is replaced, the link kept), and a
//! path that exists but is not a regular file (a directory, device or FIFO)
//! is refused rather than replaced. Errors name the caller's path, never
//! the temporary one.

use anyhow::{Context, Result, anyhow, bail};
use std::path::{Path, PathBuf};

/// Most symbolic links followed from one path (as the kernel's limit).
const MAX_LINKS: usize = 40;

/// The file a path names once its symbolic links are followed (the path
/// itself when it is not a link; the last target when a link dangles).
pub fn resolve_links(path: &Path) -> Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::read_link(&p) {
            Ok(target) => {
                let dir = p.parent().unwrap_or(Path::new("."));
                p = if target.is_absolute() { target } else { dir.join(target) };
            }
            Err(_) => return Ok(p),
        }
    }
    bail!("{}: more than {MAX_LINKS} symbolic links in a row", path.display())
}

/// The directory a file path lies in (`.` for a bare name).
pub fn parent_dir(path: &Path) -> &Path {
    path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."))
}

/// Refuses `path` (the caller's name) when `target` (where its links lead)
/// exists and is not a regular file.
pub fn refuse_non_file(path: &Path, target: &Path) -> Result<()> {
    match std::fs::metadata(target) {
        Ok(m) if !m.is_file() => bail!(
            "{}: exists and is not a regular file (a directory, device or FIFO); refusing to replace it",
            path.display()
        ),
        _ => Ok(()),
    }
}

/// The temporary name beside `target` that a write goes to first.
pub fn temporary_beside(path: &Path, target: &Path) -> Result<PathBuf> {
    let name = target.file_name().ok_or_else(|| anyhow!("{}: not a file path", path.display()))?;
    Ok(parent_dir(target).join(format!(".{}.tmp{}", name.to_string_lossy(), std::process::id())))
}

/// Writes the file at `path` atomically through `write`, which is given the
/// temporary path to create and fill; then renames it into place (over a
/// link's target). A failure removes the temporary file and is reported
/// under `path`.
pub fn write_atomic_with(path: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let target = resolve_links(path)?;
    refuse_non_file(path, &target)?;
    let dir = parent_dir(&target);
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{}: cannot create the directory {}", path.display(), dir.display()))?;
    let tmp = temporary_beside(path, &target)?;
    if let Err(e) = write(&tmp) {
        let _ = std::fs::remove_file(&tmp);
        let cause = format!("{e:#}").replace(&tmp.display().to_string(), &path.display().to_string());
        bail!("{}: cannot write: {cause}", path.display());
    }
    if let Err(e) = std::fs::rename(&tmp, &target) {
        let _ = std::fs::remove_file(&tmp);
        bail!("{}: cannot rename into place: {e}", path.display());
    }
    Ok(())
}

/// Writes `bytes` to `path` atomically (see [`write_atomic_with`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, |tmp| Ok(std::fs::write(tmp, bytes)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("densest-atomic-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_write_through_a_symbolic_link_replaces_its_target_and_keeps_the_link() {
        let dir = scratch("link");
        std::fs::create_dir(dir.join("real")).unwrap();
        std::fs::write(dir.join("real/best.json"), "old").unwrap();
        std::os::unix::fs::symlink("real/best.json", dir.join("best.json")).unwrap();
        write_atomic(&dir.join("best.json"), b"new").unwrap();
        assert!(std::fs::symlink_metadata(dir.join("best.json")).unwrap().file_type().is_symlink());
        assert_eq!(std::fs::read_to_string(dir.join("real/best.json")).unwrap(), "new");
    }

    #[test]
    fn a_directory_in_the_way_is_refused_and_the_error_names_the_callers_path() {
        let dir = scratch("dir");
        std::fs::create_dir(dir.join("x.gsd")).unwrap();
        let e = write_atomic(&dir.join("x.gsd"), b"new").unwrap_err().to_string();
        assert!(e.contains("x.gsd: exists and is not a regular file"), "{e}");
        assert!(dir.join("x.gsd").is_dir());
        let e = write_atomic_with(&dir.join("y.gsd"), |tmp| Err(anyhow!("{} broke", tmp.display())))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("y.gsd: cannot write:") && e.ends_with("y.gsd broke") && !e.contains(".tmp"),
            "{e}"
        );
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "no temporary file is left");
    }
}
