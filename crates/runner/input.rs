//! Input files: which kind a file is, decided in one place, and the readers
//! of each kind (shape, run, sweep and billiards files, packing files).
//!
//! A file's kind is its top-level `kind = "shape" | "run" | "sweep" |
//! "billiards"` key when it has one; otherwise, as the files written before
//! that key: a `family` key makes a shape file, a `[param]` table a sweep
//! file, a `billiards_` file-name prefix a billiards run file, anything else
//! an ASC run file.
//!
//! Files are read through [`read_text`], which also serves the copies
//! compiled into the binary (paths under [`crate::data::BUILTIN_ROOT`]).

pub mod billiards_file;
#[cfg(test)]
mod fuzz;
pub mod numbers;
pub mod run_file;
pub mod sweep_file;

pub use densest::formats::gsd_frame;

use anyhow::{Result, anyhow, bail};
use std::path::Path;

/// Shape files ([`densest::formats::shape_file`], and solids:
/// [`densest::formats::solid_file`]), read from the disk or the built-in
/// copies.
pub mod shape_file {
    pub use densest::formats::shape_file::*;
    pub use densest::formats::solid_file::{LoadedSolid, parse_solid, solid_family_of};

    use crate::input::Kind;
    use anyhow::{Context, Result};
    use std::path::Path;

    /// Reads and builds a 2D shape file, applying `--set` overrides. A file
    /// of another kind (a run file naming its `shape`, a sweep or billiards
    /// file) is refused as that kind, not by the shape file's keys; a solid
    /// is refused by [`parse_shape`].
    pub fn load_shape(path: &Path, sets: &[(String, f64)]) -> Result<LoadedShape> {
        parse_shape(&read_shape_text(path)?, path, sets)
    }

    /// Reads and builds a 2D or a 3D shape file, as [`load_shape`].
    pub fn load_any_shape(path: &Path, sets: &[(String, f64)]) -> Result<AnyShape> {
        parse_any_shape(&read_shape_text(path)?, path, sets)
    }

    /// The text of a shape file, refused when it is a file of another kind.
    fn read_shape_text(path: &Path) -> Result<String> {
        let text = crate::input::read_text(path)
            .with_context(|| format!("{}: cannot read the shape file", path.display()))?;
        if !is_json(&text)
            && let Ok(table) = toml::from_str::<toml::Table>(&text)
            && let Ok(kind) = crate::input::kind_of(path, &text)
            && (kind != Kind::Run || table.contains_key("shape"))
        {
            crate::input::expect_kind(path, kind, &[Kind::Shape])?;
        }
        Ok(text)
    }

    /// Builds a 2D shape file from its text, applying `--set` overrides; a
    /// shape whose parameters were set takes the seed tables' entry for the
    /// new values as its reference (the file's names its own parameters).
    /// A solid is refused: only `densest shape` and `densest overlap` read
    /// them so far.
    pub fn parse_shape(text: &str, path: &Path, sets: &[(String, f64)]) -> Result<LoadedShape> {
        if let Some(family) = solid_family_of(text) {
            anyhow::bail!(
                "{}: family {family:?} is a 3D shape: 3D search is not built yet \
                 (`densest shape` and `densest overlap` read 3D shapes)",
                path.display()
            );
        }
        let mut shape = densest::formats::shape_file::parse_shape(text, path, sets)?;
        if !sets.is_empty() {
            shape.reference = crate::reference::lookup(&shape.family, &shape.params)?.map(|e| e.id);
        }
        Ok(shape)
    }

    /// A 2D shape or a 3D solid, as its family says.
    #[derive(Debug, Clone)]
    pub enum AnyShape {
        /// A 2D shape (both boxed: the variants differ much in size).
        Plane(Box<LoadedShape>),
        /// A 3D solid.
        Space(Box<LoadedSolid>),
    }

    /// Builds a 2D or a 3D shape file from its text (see [`parse_shape`]).
    pub fn parse_any_shape(text: &str, path: &Path, sets: &[(String, f64)]) -> Result<AnyShape> {
        Ok(match solid_family_of(text) {
            Some(_) => AnyShape::Space(Box::new(parse_solid(text, path, sets)?)),
            None => AnyShape::Plane(Box::new(parse_shape(text, path, sets)?)),
        })
    }
}

/// Packing files ([`densest::formats::packing_json`]), read from the disk,
/// the built-in copies or a GSD file.
pub mod packing_file {
    pub use densest::formats::packing_json::*;

    use super::gsd_frame::{self, GsdPacking};
    use anyhow::{Context, Result, bail};
    use std::path::Path;

    /// Reads a packing file: packing JSON, or a GSD file densest wrote (its
    /// exact packing, `log/densest/packing_json`).
    pub fn read(path: &Path) -> Result<PackingJson> {
        if gsd_frame::is_gsd(path) {
            return match gsd_frame::read(path)? {
                GsdPacking::Exact(json) => Ok(*json),
                GsdPacking::Float32(_) => bail!(
                    "{}: this GSD frame has no log/densest/packing_json, so its exact shape is unknown \
                     (a run can start from it: [start] packing in a run file that names the shape)",
                    path.display()
                ),
            };
        }
        let text =
            crate::input::read_text(path).with_context(|| format!("{}: cannot read", path.display()))?;
        from_text(&text, path)
    }
}

/// The kinds of TOML input file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A shape file (`shapes/*.toml`).
    Shape,
    /// An ASC run file: a shape, basis, seeds and schedule.
    Run,
    /// A parameter sweep over a run or shape file.
    Sweep,
    /// A billiards (growing disks) run file.
    Billiards,
}

impl Kind {
    /// The value of the `kind` key for this kind.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Shape => "shape",
            Kind::Run => "run",
            Kind::Sweep => "sweep",
            Kind::Billiards => "billiards",
        }
    }
}

/// The text of a file, from the disk or from the built-in copies.
pub fn read_text(path: &Path) -> std::io::Result<String> {
    match crate::data::builtin(path) {
        Some(text) => Ok(text.to_string()),
        None => std::fs::read_to_string(path),
    }
}

/// Whether a file exists, on the disk or among the built-in copies.
pub fn exists(path: &Path) -> bool {
    crate::data::builtin(path).is_some() || path.exists()
}

/// The parsed top-level table of a TOML file (`path` names it).
fn table_of(path: &Path, text: &str) -> Result<toml::Table> {
    toml::from_str(text).map_err(|e| anyhow!("{}: {}", path.display(), e.to_string().trim_end()))
}

/// The kind a table names with its `kind` key, if it has one.
fn named_kind(path: &Path, table: &toml::Table) -> Result<Option<Kind>> {
    let Some(kind) = table.get("kind") else { return Ok(None) };
    Ok(Some(match kind.as_str() {
        Some("shape") => Kind::Shape,
        Some("run") => Kind::Run,
        Some("sweep") => Kind::Sweep,
        Some("billiards") => Kind::Billiards,
        _ => {
            bail!("{}: kind = {kind}: must be \"shape\", \"run\", \"sweep\" or \"billiards\"", path.display())
        }
    }))
}

/// The kind a TOML file names with its `kind` key, if it has one.
pub fn explicit_kind(path: &Path, text: &str) -> Result<Option<Kind>> {
    named_kind(path, &table_of(path, text)?)
}

/// The kind of a TOML file whose text is `text` (`path` names it): its
/// `kind` key, or else the rules of the files written before that key.
pub fn kind_of(path: &Path, text: &str) -> Result<Kind> {
    if shape_file::is_json(text) {
        // A JSON shape with HOOMD's keys.
        return Ok(Kind::Shape);
    }
    let table = table_of(path, text)?;
    if let Some(kind) = named_kind(path, &table)? {
        return Ok(kind);
    }
    if table.contains_key("case") {
        bail!(
            "{}: this is a case file of `densest check --cases`, not a shape, run, sweep or billiards file",
            path.display()
        );
    }
    let billiards_name = path.file_name().is_some_and(|n| n.to_string_lossy().starts_with("billiards_"));
    Ok(if table.contains_key("family") {
        Kind::Shape
    } else if table.contains_key("param") {
        Kind::Sweep
    } else if billiards_name {
        Kind::Billiards
    } else {
        Kind::Run
    })
}

/// Reads a TOML input file: its kind and text.
pub fn read_toml(path: &Path) -> Result<(Kind, String)> {
    let text = read_text(path).map_err(|e| anyhow!("{}: cannot read: {e}", path.display()))?;
    let kind = kind_of(path, &text)?;
    Ok((kind, text))
}

/// Refuses a file of another kind than the command reads.
pub fn expect_kind(path: &Path, found: Kind, wanted: &[Kind]) -> Result<()> {
    if wanted.contains(&found) {
        return Ok(());
    }
    let names: Vec<&str> = wanted.iter().map(|k| k.name()).collect();
    bail!("{}: this is a {} file; expected a {} file", path.display(), found.name(), names.join(" or "))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    /// Every `.toml` under `dir`, subfolders included.
    fn toml_files(dir: &Path) -> Vec<PathBuf> {
        let mut out = Vec::new();
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            // A sweep's output directory (runs/records/*) holds copies and row's workflow.
            if path.is_dir() && !path.join("sweep.json").exists() {
                out.extend(toml_files(&path));
            } else if path.extension().is_some_and(|e| e == "toml") {
                out.push(path);
            }
        }
        out
    }

    /// Every run file the repository ships is accepted by the command it is
    /// written for (so a renamed shape or a moved start packing is caught).
    #[test]
    fn every_file_in_runs_loads() {
        let files = toml_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("runs"));
        assert!(files.len() > 20, "{} files", files.len());
        for path in files {
            let loaded = read_toml(&path).and_then(|(kind, text)| match kind {
                Kind::Sweep => sweep_file::parse_sweep(&path, &text).map(drop),
                Kind::Billiards => billiards_file::plan(Some(&path), &Default::default(), false).map(drop),
                Kind::Run | Kind::Shape => run_file::plan_from_text(&path, kind, &text, &[])
                    .and_then(|plan| run_file::load_start(&plan))
                    .map(drop),
            });
            if let Err(e) = loaded {
                panic!("{}: {e:#}", path.display());
            }
        }
    }

    #[test]
    fn the_kind_key_wins_over_the_old_rules() {
        let kind = |name: &str, text: &str| kind_of(Path::new(name), text).unwrap();
        assert_eq!(kind("a.toml", "family = \"moon\"\nk = 0.5"), Kind::Shape);
        assert_eq!(kind("a.toml", "shape = \"s.toml\"\n[param]\nw = [0.2]"), Kind::Sweep);
        assert_eq!(kind("billiards_a.toml", "n = 10"), Kind::Billiards);
        assert_eq!(kind("a.toml", "shape = \"s.toml\""), Kind::Run);
        assert_eq!(kind("billiards_a.toml", "kind = \"run\"\nshape = \"s.toml\""), Kind::Run);
        assert_eq!(kind("a.toml", "kind = \"billiards\"\nn = 10"), Kind::Billiards);
        let e = kind_of(Path::new("c.toml"), "[[case]]\nname = \"x\"").unwrap_err().to_string();
        assert!(e.starts_with("c.toml: this is a case file of `densest check --cases`"), "{e}");
        let e = kind_of(Path::new("a.toml"), "kind = \"lattice\"").unwrap_err().to_string();
        assert!(e.contains("a.toml") && e.contains("must be"), "{e}");
        let e = expect_kind(Path::new("a.toml"), Kind::Sweep, &[Kind::Run, Kind::Shape]).unwrap_err();
        assert!(e.to_string().contains("sweep file; expected a run or shape file"), "{e}");
    }

    /// Every kind's reader accepts its `kind` key.
    #[test]
    fn readers_accept_the_kind_key() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let shape = std::fs::read_to_string(root.join("shapes/octagon.toml")).unwrap();
        let path = root.join("shapes/octagon.toml");
        shape_file::parse_shape(&format!("kind = \"shape\"\n{shape}"), &path, &[]).unwrap();
        let run = root.join("runs/octagon_N1.toml");
        let text = std::fs::read_to_string(&run).unwrap();
        run_file::parse_run(&run, &format!("kind = \"run\"\n{text}"), &[]).unwrap();
        let sweep = root.join("runs/sweep_ci_fat_cross.toml");
        let text = std::fs::read_to_string(&sweep).unwrap();
        sweep_file::parse_sweep(&sweep, &format!("kind = \"sweep\"\n{text}")).unwrap();
        let options: billiards_file::Options = toml::from_str("kind = \"billiards\"\nn = 10").unwrap();
        assert_eq!(options.n, Some(10));
    }
}
