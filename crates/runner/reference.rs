//! Tabulated densities: the project's copy of the seed tables
//! (`tests/seed_tables.toml`), looked up by entry id.

use anyhow::{Context, Result, anyhow};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// One tabulated density.
#[derive(Debug, Clone, Deserialize)]
pub struct Entry {
    /// Entry id, e.g. `ajt-pentagon`.
    pub id: String,
    /// The value as printed.
    pub phi: Option<f64>,
    /// The exact value where an expression exists.
    pub phi_exact: Option<f64>,
    /// Where it is printed.
    pub source: Option<String>,
}

impl Entry {
    /// The most precise value: the exact one if known, else as printed.
    pub fn value(&self) -> Option<f64> {
        self.phi_exact.or(self.phi)
    }
}

#[derive(Deserialize)]
struct Tables {
    entry: Vec<Entry>,
}

/// Where the tables live: `tests/seed_tables.toml` in the workspace, found
/// from the working directory or from the binary's build location.
pub fn tables_path() -> PathBuf {
    let local = Path::new("tests/seed_tables.toml");
    if local.exists() {
        return local.to_path_buf();
    }
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/seed_tables.toml")
}

/// All entries.
pub fn load() -> Result<Vec<Entry>> {
    let path = tables_path();
    let text = std::fs::read_to_string(&path).with_context(|| format!("{}: cannot read", path.display()))?;
    let t: Tables = toml::from_str(&text).map_err(|e| anyhow!("{}: {e}", path.display()))?;
    Ok(t.entry)
}

/// The entry with this id.
pub fn find(id: &str) -> Result<Entry> {
    load()?
        .into_iter()
        .find(|e| e.id == id)
        .ok_or_else(|| anyhow!("reference {id:?} is not in {}", tables_path().display()))
}
