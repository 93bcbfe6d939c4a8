//! Writing results: the output directory checked before any work, files
//! replaced atomically, advisory locks on directories, and the files of a
//! found packing (best.json, best.svg, best.png).

use crate::input::packing_file::PackingJson;
use crate::render;
use anyhow::{Context, Result, anyhow, bail};
use densest_asc::Packing;
use std::fs::{File, TryLockError};
use std::path::{Path, PathBuf};

/// Creates the output directory `dir` (and its parents) and writes and
/// removes a probe file in it, so that an output that cannot be written
/// (read-only, or a file in the way) is refused before the search rather
/// than after it.
pub fn prepare_dir(dir: &Path) -> Result<()> {
    if dir.exists() && !dir.is_dir() {
        bail!("{}: the output directory exists and is not a directory", dir.display());
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{}: cannot create the output directory", dir.display()))?;
    let probe = dir.join(format!(".densest-write-test.{}", std::process::id()));
    std::fs::write(&probe, b"")
        .with_context(|| format!("{}: cannot write in the output directory", dir.display()))?;
    std::fs::remove_file(&probe)
        .with_context(|| format!("{}: cannot remove a file in the output directory", dir.display()))?;
    Ok(())
}

/// Most symbolic links followed from one path (as the kernel's limit).
const MAX_LINKS: usize = 40;

/// The file a path names once its symbolic links are followed (the path
/// itself when it is not a link; the last target when a link dangles).
fn resolve_links(path: &Path) -> Result<PathBuf> {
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

/// Writes `bytes` to `path` atomically: a temporary file in the same
/// directory, then a rename, so a reader never sees half a file. A
/// symbolic link is followed: its target is replaced, the link kept.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let path = &resolve_links(path)?;
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create directory", dir.display()))?;
    let name = path.file_name().ok_or_else(|| anyhow!("{}: not a file path", path.display()))?;
    let tmp = dir.join(format!(".{}.tmp{}", name.to_string_lossy(), std::process::id()));
    std::fs::write(&tmp, bytes).with_context(|| format!("{}: cannot write", tmp.display()))?;
    if let Err(e) = std::fs::rename(&tmp, path) {
        let _ = std::fs::remove_file(&tmp);
        return Err(anyhow!("{}: cannot rename into place: {e}", path.display()));
    }
    Ok(())
}

/// The name of the lock file in a locked directory.
pub const LOCK_FILE: &str = ".densest.lock";

/// An advisory lock on a directory (on its [`LOCK_FILE`]), held until
/// dropped; the system releases it when the process ends, however it ends.
#[derive(Debug)]
pub struct DirLock {
    _file: File,
}

/// How a directory is locked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LockMode {
    /// Alone: no other lock of either mode.
    Exclusive,
    /// Beside other shared locks, but no exclusive one.
    Shared,
}

/// Locks the existing directory `dir` without waiting. When another
/// process holds a conflicting lock the error is `busy` (a message saying
/// what holds the directory and what to do), after the directory's name.
pub fn lock_dir(dir: &Path, mode: LockMode, busy: &str) -> Result<DirLock> {
    let path = dir.join(LOCK_FILE);
    let file = File::options()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .with_context(|| format!("{}: cannot open the lock file", path.display()))?;
    let taken = match mode {
        LockMode::Exclusive => file.try_lock(),
        LockMode::Shared => file.try_lock_shared(),
    };
    match taken {
        Ok(()) => Ok(DirLock { _file: file }),
        Err(TryLockError::WouldBlock) => bail!("{}: {busy}", dir.display()),
        Err(TryLockError::Error(e)) => Err(anyhow!("{}: cannot lock: {e}", path.display())),
    }
}

/// Writes best.json, best.svg and best.png into `dir`.
pub fn write_packing(
    dir: &std::path::Path,
    json: &PackingJson,
    shape: &densest_shapes::Shape,
    packing: &Packing,
) -> Result<()> {
    write_atomic(&dir.join("best.json"), serde_json::to_string_pretty(json)?.as_bytes())?;
    let caption = format!(
        "{}  N = {}  φ = {:.10}{}",
        shape.label(),
        packing.len(),
        json.phi,
        if json.interrupted { "  (interrupted)" } else { "" }
    );
    let svg = render::packing::svg(shape, packing, &caption);
    write_atomic(&dir.join("best.svg"), svg.as_bytes())?;
    write_atomic(&dir.join("best.png"), &render::png(&svg)?)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("densest-output-{}-{name}", std::process::id()));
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
    fn an_output_path_occupied_by_a_file_is_refused() {
        let dir = scratch("occupied");
        std::fs::write(dir.join("out"), "").unwrap();
        let e = prepare_dir(&dir.join("out")).unwrap_err().to_string();
        assert!(e.contains("exists and is not a directory"), "{e}");
        prepare_dir(&dir.join("new/deeper")).unwrap();
        assert!(dir.join("new/deeper").is_dir());
    }

    #[test]
    fn a_second_exclusive_lock_is_refused_and_shared_locks_coexist() {
        let dir = scratch("lock");
        let held = lock_dir(&dir, LockMode::Exclusive, "busy").unwrap();
        let e = lock_dir(&dir, LockMode::Shared, "held by another sweep").unwrap_err().to_string();
        assert!(e.ends_with("held by another sweep"), "{e}");
        drop(held);
        let a = lock_dir(&dir, LockMode::Shared, "busy").unwrap();
        let _b = lock_dir(&dir, LockMode::Shared, "busy").unwrap();
        assert!(lock_dir(&dir, LockMode::Exclusive, "busy").is_err());
        drop(a);
    }
}
