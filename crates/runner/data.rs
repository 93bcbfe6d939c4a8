//! Data compiled into the binary, so that an installed `densest` needs no
//! source tree: the project's copy of the seed tables, the reference cases
//! of `densest check`, and the run and shape files those cases name.
//!
//! The tables and the cases can be replaced at run time by a file named in
//! `DENSEST_SEED_TABLES` or `DENSEST_CHECK_CASES` (and the cases also by
//! `densest check --cases FILE`).

use anyhow::{Context, Result};
use std::path::{Component, Path, PathBuf};

/// Environment variable naming a seed-tables file to use instead of the built-in one.
pub const SEED_TABLES_VAR: &str = "DENSEST_SEED_TABLES";

/// Environment variable naming a check-case file to use instead of the built-in one.
pub const CHECK_CASES_VAR: &str = "DENSEST_CHECK_CASES";

/// The folder name under which built-in files are addressed: a built-in
/// file `runs/x.toml` reads as `(built-in)/runs/x.toml`, so relative paths
/// inside it (`../shapes/y.toml`) resolve among the built-in files too.
pub const BUILTIN_ROOT: &str = "(built-in)";

/// The repository files compiled in, by their path from the repository root.
const FILES: [(&str, &str); 21] = [
    ("tests/seed_tables.toml", include_str!("../../tests/seed_tables.toml")),
    ("tests/billiards_best_known.toml", include_str!("../../tests/billiards_best_known.toml")),
    ("tests/check.toml", include_str!("../../tests/check.toml")),
    ("tests/check_records.toml", include_str!("../../tests/check_records.toml")),
    ("runs/pentagon_N2.toml", include_str!("../../runs/pentagon_N2.toml")),
    ("runs/octagon_N1.toml", include_str!("../../runs/octagon_N1.toml")),
    ("runs/fat_cross_w0.3_N1.toml", include_str!("../../runs/fat_cross_w0.3_N1.toml")),
    ("runs/curved_triangle_k0.3_N2.toml", include_str!("../../runs/curved_triangle_k0.3_N2.toml")),
    ("runs/moon_k0.5_N2.toml", include_str!("../../runs/moon_k0.5_N2.toml")),
    ("runs/crescent_k-0.5_N2.toml", include_str!("../../runs/crescent_k-0.5_N2.toml")),
    ("runs/crescent_table4_N2.toml", include_str!("../../runs/crescent_table4_N2.toml")),
    ("runs/crescent_k-0.8_N2.toml", include_str!("../../runs/crescent_k-0.8_N2.toml")),
    ("runs/spiked_kp0.05_N2.toml", include_str!("../../runs/spiked_kp0.05_N2.toml")),
    ("runs/records/moons_base.toml", include_str!("../../runs/records/moons_base.toml")),
    ("shapes/pentagon.toml", include_str!("../../shapes/pentagon.toml")),
    ("shapes/octagon.toml", include_str!("../../shapes/octagon.toml")),
    ("shapes/fat_cross.toml", include_str!("../../shapes/fat_cross.toml")),
    ("shapes/curved_triangle.toml", include_str!("../../shapes/curved_triangle.toml")),
    ("shapes/moon.toml", include_str!("../../shapes/moon.toml")),
    ("shapes/crescent.toml", include_str!("../../shapes/crescent.toml")),
    ("shapes/concave_curved_triangle.toml", include_str!("../../shapes/concave_curved_triangle.toml")),
];

/// The path under which the built-in copy of repository file `rel` is read.
pub fn builtin_path(rel: &str) -> PathBuf {
    Path::new(BUILTIN_ROOT).join(rel)
}

/// The text of a built-in file addressed as `(built-in)/...` (with `..`
/// resolved), or `None` when `path` is not a built-in file.
pub fn builtin(path: &Path) -> Option<&'static str> {
    let mut parts: Vec<String> = Vec::new();
    let mut components = path.components();
    if components.next() != Some(Component::Normal(BUILTIN_ROOT.as_ref())) {
        return None;
    }
    for c in components {
        match c {
            Component::Normal(s) => parts.push(s.to_string_lossy().into_owned()),
            Component::ParentDir => {
                parts.pop()?;
            }
            Component::CurDir => {}
            _ => return None,
        }
    }
    let rel = parts.join("/");
    FILES.iter().find(|(p, _)| *p == rel).map(|(_, text)| *text)
}

/// A data file: the one named by the environment variable `var` if set,
/// else the built-in copy of repository file `rel`. Returns its name for
/// messages and its text.
fn data_file(var: &str, rel: &str) -> Result<(String, String)> {
    match std::env::var_os(var) {
        Some(path) => {
            let path = PathBuf::from(path);
            let text = std::fs::read_to_string(&path)
                .with_context(|| format!("{} (from {var}): cannot read", path.display()))?;
            Ok((path.display().to_string(), text))
        }
        None => {
            let path = builtin_path(rel);
            let text = builtin(&path).expect("the data file is compiled in");
            Ok((path.display().to_string(), text.to_string()))
        }
    }
}

/// The seed tables: name (for messages) and text.
pub fn seed_tables() -> Result<(String, String)> {
    data_file(SEED_TABLES_VAR, "tests/seed_tables.toml")
}

/// The records' check cases (`tests/check_records.toml`, written by
/// `runs/records/regenerate.sh`): name and text. They run with the
/// built-in cases, not with a case file given instead.
pub fn record_cases() -> (String, String) {
    let rel = "tests/check_records.toml";
    let path = builtin_path(rel);
    let text = builtin(&path).expect("the records' cases are compiled in");
    (path.display().to_string(), text.to_string())
}

/// The best-known densities of small disk packings in the square, circle
/// and triangle (`densest check`'s billiards cases): name and text.
pub fn billiards_best_known() -> (String, &'static str) {
    let path = builtin_path("tests/billiards_best_known.toml");
    let text = builtin(&path).expect("the data file is compiled in");
    (path.display().to_string(), text)
}

/// The default check cases: name, text, and whether they are the built-in
/// ones (whose run files are read from the built-in copies).
pub fn check_cases() -> Result<(String, String, bool)> {
    let (name, text) = data_file(CHECK_CASES_VAR, "tests/check.toml")?;
    Ok((name, text, std::env::var_os(CHECK_CASES_VAR).is_none()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every built-in copy is the repository file it stands for.
    #[test]
    fn builtin_files_resolve_with_parent_steps() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        for (rel, text) in FILES {
            assert_eq!(std::fs::read_to_string(root.join(rel)).unwrap(), text, "{rel}");
        }
        let shape = builtin(&builtin_path("runs/../shapes/pentagon.toml")).unwrap();
        assert!(shape.contains("regular_polygon") || shape.contains("family"), "{shape}");
        assert!(builtin(&builtin_path("runs/../../etc/passwd")).is_none());
        assert!(builtin(Path::new("runs/pentagon_N2.toml")).is_none());
    }
}
