//! Writing results: the output directory checked before any work, files
//! replaced atomically, advisory locks on directories, and the files of a
//! found packing (best.json, best.svg, best.png).

use crate::input::packing_file::PackingJson;
use crate::render;
use anyhow::{Context, Result, anyhow, bail};
pub use densest::formats::atomic_file::write_atomic;
use densest::formats::atomic_file::{parent_dir, refuse_non_file, resolve_links};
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

/// Checks, before any work, the files a command will write: refuses an
/// output that is (or whose links lead to) one of `inputs`, an output that
/// exists and is not a regular file (a directory, device or FIFO), and two
/// outputs that are one file; creates each output's directory and writes
/// and removes a probe file in it, so that an output that cannot be
/// written is found now rather than after the search. Errors name the
/// output as the user gave it.
pub fn check_outputs(outputs: &[&Path], inputs: &[&Path]) -> Result<()> {
    let inputs: Vec<(&Path, std::fs::Metadata)> =
        inputs.iter().filter_map(|p| std::fs::metadata(p).ok().map(|m| (*p, m))).collect();
    let mut targets: Vec<(&Path, PathBuf)> = Vec::new();
    for &out in outputs {
        let target = resolve_links(out)?;
        refuse_non_file(out, &target)?;
        if let Ok(m) = std::fs::metadata(&target)
            && let Some((input, _)) = inputs.iter().find(|(_, i)| same_file(i, &m))
        {
            bail!("{}: is the input file {}; refusing to overwrite it", out.display(), input.display());
        }
        let dir = parent_dir(&target);
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create the directory {}", out.display(), dir.display()))?;
        let probe = dir.join(format!(".densest-write-test.{}", std::process::id()));
        std::fs::write(&probe, b"")
            .with_context(|| format!("{}: cannot write in the directory {}", out.display(), dir.display()))?;
        let _ = std::fs::remove_file(&probe);
        let absolute = std::fs::canonicalize(dir)?.join(target.file_name().unwrap_or_default());
        if let Some((other, _)) = targets.iter().find(|(_, t)| *t == absolute) {
            bail!("{}: is also the output {}; give them different paths", out.display(), other.display());
        }
        targets.push((out, absolute));
    }
    Ok(())
}

/// Whether two metadata describe one file (one device and inode).
fn same_file(a: &std::fs::Metadata, b: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    a.dev() == b.dev() && a.ino() == b.ino()
}

/// The files of a found packing in `dir`, best.json first.
pub fn packing_files(dir: &Path) -> [PathBuf; 3] {
    ["best.json", "best.svg", "best.png"].map(|f| dir.join(f))
}

/// Writes `text`, a result that took a search to find, to `path`; when
/// that fails, keeps it in a file beside the output directory
/// (`<dir>.rescued.<name>`) or, failing that too, prints it on stderr, and
/// the error says where it is, so that a search is never lost.
pub fn write_result(path: &Path, text: &str) -> Result<()> {
    let Err(e) = write_atomic(path, text.as_bytes()) else { return Ok(()) };
    let dir = parent_dir(path);
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let rescue = PathBuf::from(format!("{}.rescued.{name}", dir.display()));
    let kept = match write_atomic(&rescue, text.as_bytes()) {
        Ok(()) => format!("the result is kept in {} instead", rescue.display()),
        Err(_) => {
            crate::console::error_text(&format!("{text}\n"));
            "the result is printed above on stderr instead".to_string()
        }
    };
    Err(e.context(kept))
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

/// Writes best.json, best.svg and best.png into `dir`, best.json first
/// and through [`write_result`] (so the packing is kept somewhere when it
/// fails); an error says which of the files were written.
pub fn write_packing(
    dir: &std::path::Path,
    json: &PackingJson,
    shape: &densest_shapes::Shape,
    packing: &Packing,
) -> Result<()> {
    let [json_path, svg_path, png_path] = packing_files(dir);
    write_result(&json_path, &serde_json::to_string_pretty(json)?)
        .context("best.json, best.svg and best.png were not written")?;
    let caption = format!(
        "{}  N = {}  φ = {:.10}{}",
        shape.label(),
        packing.len(),
        json.phi,
        if json.interrupted { "  (interrupted)" } else { "" }
    );
    let svg = render::packing::svg(shape, packing, &caption);
    write_atomic(&svg_path, svg.as_bytes())
        .context("best.json was written, best.svg and best.png were not")?;
    write_atomic(&png_path, &render::png(&svg)?)
        .context("best.json and best.svg were written, best.png was not")?;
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
    fn outputs_that_are_an_input_a_directory_or_one_another_are_refused() {
        let dir = scratch("check");
        std::fs::write(dir.join("in.json"), "{}").unwrap();
        std::os::unix::fs::symlink("in.json", dir.join("link.gsd")).unwrap();
        std::fs::hard_link(dir.join("in.json"), dir.join("hard.gsd")).unwrap();
        std::fs::create_dir(dir.join("d.gsd")).unwrap();
        let input = dir.join("in.json");
        let check = |out: &str| check_outputs(&[&dir.join(out)], &[&input]).map_err(|e| e.to_string());
        for out in ["in.json", "link.gsd", "hard.gsd"] {
            let e = check(out).unwrap_err();
            assert!(e.contains(out) && e.contains("is the input file"), "{e}");
        }
        assert!(check("d.gsd").unwrap_err().contains("d.gsd: exists and is not a regular file"));
        assert!(check("/dev/null").is_err() && check("new/x.gsd").is_ok() && dir.join("new").is_dir());
        let (a, b) = (dir.join("x.gsd"), dir.join("new/../x.gsd"));
        let e = check_outputs(&[&a, &b], &[]).unwrap_err().to_string();
        assert!(e.contains("is also the output"), "{e}");
    }

    #[test]
    fn a_result_that_cannot_be_written_is_kept_beside_its_directory() {
        let dir = scratch("rescue");
        std::fs::create_dir_all(dir.join("out/best.json")).unwrap();
        let e = format!("{:#}", write_result(&dir.join("out/best.json"), "{\"phi\": 0.5}").unwrap_err());
        let rescue = dir.join("out.rescued.best.json");
        assert!(e.contains(&format!("the result is kept in {}", rescue.display())), "{e}");
        assert_eq!(std::fs::read_to_string(rescue).unwrap(), "{\"phi\": 0.5}");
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
