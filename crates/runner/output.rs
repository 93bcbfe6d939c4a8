//! Writing results: files replaced atomically, and the files of a found
//! packing (best.json, best.svg, best.png).

use crate::input::packing_file::PackingJson;
use crate::render;
use anyhow::{Context, Result, anyhow};
use densest_asc::Packing;
use std::path::Path;

/// Writes `bytes` to `path` atomically: a temporary file in the same
/// directory, then a rename, so a reader never sees half a file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create directory", dir.display()))?;
    let name = path.file_name().ok_or_else(|| anyhow!("{}: not a file path", path.display()))?;
    let tmp = dir.join(format!(".{}.tmp{}", name.to_string_lossy(), std::process::id()));
    std::fs::write(&tmp, bytes).with_context(|| format!("{}: cannot write", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("{}: cannot rename into place", path.display()))?;
    Ok(())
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
