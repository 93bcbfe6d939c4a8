//! Solid files: shape files of three-dimensional bodies (DESIGN3D §2).
//!
//! A shape file's `family` fixes its dimension: `platonic` and
//! `archimedean` (with `solid = "<snake_case name>"`), `polyhedron` (with
//! `vertices = [[x, y, z], ...]`, coxeter's or GSD's lists verbatim, scale
//! kept), `truncated_tetrahedron` (`t`), `sphere`, `spherocylinder`
//! (`aspect`), `ellipsoid` (`a`, `b`, `c`) and `superball` (`p`) are solids;
//! every other family is a 2D shape ([`super::shape_file`]).
//!
//! Every refusal names the file and the line of the field (and the vertex
//! number); the solids crate's messages start with the field they are about.

use anyhow::{Result, anyhow, bail};
use densest_solids::{Ellipsoid, Polyhedron, Solid, SolidError, Sphere, Spherocylinder, Superball, families};
use serde::Deserialize;
use std::path::Path;
use toml::Spanned;

use super::shape_file::line_of;

/// The families of solid files, with the parameters each takes.
pub const SOLID_FAMILIES: [(&str, &[&str]); 8] = [
    ("platonic", &[]),
    ("archimedean", &[]),
    ("polyhedron", &[]),
    ("truncated_tetrahedron", &["t"]),
    ("sphere", &[]),
    ("spherocylinder", &["aspect"]),
    ("ellipsoid", &["a", "b", "c"]),
    ("superball", &["p"]),
];

/// Whether `family` is the family of a solid (a 3D shape).
pub fn is_solid_family(family: &str) -> bool {
    SOLID_FAMILIES.iter().any(|(name, _)| *name == family)
}

/// The family of a TOML shape file when it is a solid's, else `None` (a 2D
/// shape, or text that is not TOML: the 2D reader reports it).
pub fn solid_family_of(text: &str) -> Option<String> {
    let table: toml::Table = toml::from_str(text).ok()?;
    let family = table.get("family")?.as_str()?;
    is_solid_family(family).then(|| family.to_string())
}

/// The parsed content of a solid file.
#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct SolidFile {
    /// `"shape"` when given (the file's kind).
    #[serde(rename = "kind")]
    pub _kind: Option<String>,
    /// Display name.
    pub name: Option<String>,
    /// One of [`SOLID_FAMILIES`].
    pub family: Spanned<String>,
    /// The named solid (platonic, archimedean).
    pub solid: Option<Spanned<String>>,
    /// Vertices of a polyhedron, each `[x, y, z]`.
    pub vertices: Option<Spanned<Vec<Spanned<Vec<f64>>>>>,
    /// Truncation of a truncated tetrahedron, in [0, 1/2].
    pub t: Option<Spanned<f64>>,
    /// Cylinder length over diameter of a spherocylinder.
    pub aspect: Option<Spanned<f64>>,
    /// Semi-axis along x of an ellipsoid.
    pub a: Option<Spanned<f64>>,
    /// Semi-axis along y of an ellipsoid.
    pub b: Option<Spanned<f64>>,
    /// Semi-axis along z of an ellipsoid.
    pub c: Option<Spanned<f64>>,
    /// Exponent of a superball, p ≥ 1/2.
    pub p: Option<Spanned<f64>>,
    /// Where the shape comes from (free text).
    pub source: Option<String>,
    /// Id of a reference density.
    pub reference: Option<String>,
}

/// A loaded solid with what is known about where it came from.
#[derive(Debug, Clone)]
pub struct LoadedSolid {
    /// The checked solid.
    pub solid: Solid,
    /// The file's name for it, or else the named solid's or the family's.
    pub name: String,
    /// Family name as written in the file.
    pub family: String,
    /// The named solid (platonic, archimedean), if any.
    pub solid_name: Option<String>,
    /// Family parameters after `--set` (name, value).
    pub params: Vec<(String, f64)>,
    /// Reference id from the file, if any (none once a parameter is set).
    pub reference: Option<String>,
    /// Where the shape comes from (the file's `source`).
    pub source: Option<String>,
}

impl SolidFile {
    /// The parameter field `key` (one of the families' parameter names).
    fn parameter(&mut self, key: &str) -> Option<&mut Option<Spanned<f64>>> {
        Some(match key {
            "t" => &mut self.t,
            "aspect" => &mut self.aspect,
            "a" => &mut self.a,
            "b" => &mut self.b,
            "c" => &mut self.c,
            "p" => &mut self.p,
            _ => return None,
        })
    }
}

/// Builds a solid from the text of a solid file (`path` names it in
/// errors), applying `--set` overrides of its parameters.
pub fn parse_solid(text: &str, path: &Path, sets: &[(String, f64)]) -> Result<LoadedSolid> {
    let name = path.display().to_string();
    let mut file: SolidFile =
        toml::from_str(text).map_err(|e| anyhow!("{name}: {}", e.to_string().trim_end()))?;
    let at = |span: std::ops::Range<usize>| {
        if span.end == 0 { "(from --set)".to_string() } else { format!("line {}", line_of(text, span.start)) }
    };
    let family = file.family.get_ref().clone();
    let Some(&(_, takes)) = SOLID_FAMILIES.iter().find(|(f, _)| *f == family) else {
        bail!("{name}: {}: {family:?} is not a solid family", at(file.family.span()));
    };
    // The file's name and reference describe its own parameters only.
    let renamed = sets.iter().any(|(key, value)| {
        file.parameter(key).and_then(|v| v.as_ref().map(|s| *s.get_ref())) != Some(*value)
    });
    for (key, value) in sets {
        if !takes.contains(&key.as_str()) {
            let expected = if takes.is_empty() {
                format!("family {family:?} has no parameters to set")
            } else {
                format!("family {family:?} takes {}", takes.join(", "))
            };
            bail!("{name}: --set {key}: unknown parameter ({expected})");
        }
        let slot = file.parameter(key).expect("a family's parameters are fields");
        *slot = Some(Spanned::new(0..0, *value));
    }
    for key in ["t", "aspect", "a", "b", "c", "p"] {
        if !takes.contains(&key)
            && let Some(given) = file.parameter(key)
            && let Some(v) = given.as_ref()
        {
            bail!("{name}: {}: `{key}` does not apply to family {family:?}", at(v.span()));
        }
    }
    let named = matches!(family.as_str(), "platonic" | "archimedean");
    if let Some(s) = file.solid.as_ref().filter(|_| !named) {
        bail!("{name}: {}: `solid` applies to families \"platonic\" and \"archimedean\" only", at(s.span()));
    }
    if let Some(v) = file.vertices.as_ref().filter(|_| family != "polyhedron") {
        bail!("{name}: {}: `vertices` applies to family \"polyhedron\" only", at(v.span()));
    }
    let need = |v: &Option<Spanned<f64>>, key: &str| -> Result<(f64, String)> {
        match v {
            Some(s) => Ok((*s.get_ref(), at(s.span()))),
            None => bail!("{name}: family {family:?} needs the parameter `{key}`"),
        }
    };
    let built =
        |r: std::result::Result<Solid, SolidError>, line: &str| r.map_err(|e| anyhow!("{name}: {line}: {e}"));
    let family_line = at(file.family.span());
    let (solid, params) = match family.as_str() {
        "platonic" | "archimedean" => {
            let s = file.solid.as_ref().ok_or_else(|| {
                anyhow!("{name}: {family_line}: family {family:?} needs `solid = \"<name>\"`")
            })?;
            let line = at(s.span());
            let polyhedron = if family == "platonic" {
                families::Platonic::from_name(s.get_ref()).map(families::Platonic::polyhedron)
            } else {
                families::Archimedean::from_name(s.get_ref()).map(families::Archimedean::polyhedron)
            };
            (built(polyhedron.map(Solid::Polyhedron), &line)?, Vec::new())
        }
        "polyhedron" => {
            let list = file.vertices.as_ref().ok_or_else(|| {
                anyhow!("{name}: {family_line}: family \"polyhedron\" needs `vertices = [[x, y, z], ...]`")
            })?;
            (polyhedron(list, text, &name)?, Vec::new())
        }
        "truncated_tetrahedron" => {
            let (t, line) = need(&file.t, "t")?;
            (built(families::truncated_tetrahedron(t).map(Solid::Polyhedron), &line)?, vec![("t".into(), t)])
        }
        "sphere" => (built(Sphere::new(1.0).map(Solid::Sphere), &family_line)?, Vec::new()),
        "spherocylinder" => {
            let (aspect, line) = need(&file.aspect, "aspect")?;
            let s = Spherocylinder::new(aspect).map(Solid::Spherocylinder);
            (built(s, &line)?, vec![("aspect".into(), aspect)])
        }
        "ellipsoid" => {
            let mut axes = [0.0; 3];
            let mut lines = Vec::new();
            for (slot, (v, key)) in axes.iter_mut().zip([(&file.a, "a"), (&file.b, "b"), (&file.c, "c")]) {
                let (x, line) = need(v, key)?;
                *slot = x;
                lines.push(line);
            }
            let [a, b, c] = axes;
            let e = Ellipsoid::new(a, b, c).map(Solid::Ellipsoid).map_err(|e| {
                let line = match &e {
                    SolidError::NotPositive { field: "b", .. } => &lines[1],
                    SolidError::NotPositive { field: "c", .. } => &lines[2],
                    _ => &lines[0],
                };
                anyhow!("{name}: {line}: {e}")
            })?;
            (e, vec![("a".into(), a), ("b".into(), b), ("c".into(), c)])
        }
        "superball" => {
            let (p, line) = need(&file.p, "p")?;
            (built(Superball::new(p).map(Solid::Superball), &line)?, vec![("p".into(), p)])
        }
        _ => unreachable!("every solid family is matched"),
    };
    // Parameters each finite can still make a body f64 cannot measure.
    let (volume, circumradius) = (solid.volume(), solid.circumradius());
    if !(volume.is_finite() && volume > 0.0 && circumradius.is_finite()) {
        bail!(
            "{name}: the solid is too large or too small for f64: volume {volume:e}, circumradius {circumradius:e}"
        );
    }
    let solid_name = file.solid.as_ref().filter(|_| named).map(|s| s.get_ref().clone());
    let label = match (&file.name, &solid_name) {
        (Some(n), _) if !renamed => n.clone(),
        (_, Some(s)) => s.clone(),
        _ => family.clone(),
    };
    let reference = if sets.is_empty() { file.reference.clone() } else { None };
    Ok(LoadedSolid { solid, name: label, family, solid_name, params, reference, source: file.source.clone() })
}

/// The polyhedron of a `vertices` list; a refusal names the line of the
/// vertex it is about (or of the list).
fn polyhedron(list: &Spanned<Vec<Spanned<Vec<f64>>>>, text: &str, name: &str) -> Result<Solid> {
    let line_of_vertex = |i: usize| match list.get_ref().get(i.wrapping_sub(1)) {
        Some(v) => line_of(text, v.span().start),
        None => line_of(text, list.span().start),
    };
    let mut points = Vec::with_capacity(list.get_ref().len());
    for (i, v) in list.get_ref().iter().enumerate() {
        match v.get_ref().as_slice() {
            &[x, y, z] => points.push([x, y, z]),
            other => bail!(
                "{name}: line {}: vertices: vertex {} has {} numbers, expected [x, y, z]",
                line_of_vertex(i + 1),
                i + 1,
                other.len()
            ),
        }
    }
    Polyhedron::from_vertices(&points).map(Solid::Polyhedron).map_err(|e| {
        let line = match e {
            SolidError::NonFinite { vertex }
            | SolidError::NotACorner(vertex)
            | SolidError::Degenerate(vertex) => line_of_vertex(vertex),
            SolidError::Duplicate { second, .. } => line_of_vertex(second),
            _ => line_of(text, list.span().start),
        };
        anyhow!("{name}: line {line}: {e}")
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str, sets: &[(String, f64)]) -> Result<LoadedSolid> {
        parse_solid(text, Path::new("s.toml"), sets)
    }

    fn error(text: &str) -> String {
        parse(text, &[]).unwrap_err().to_string()
    }

    #[test]
    fn the_family_decides_the_dimension() {
        assert_eq!(solid_family_of("family = \"superball\"\np = 2").as_deref(), Some("superball"));
        assert_eq!(solid_family_of("family = \"moon\"\nk = 0.5"), None);
        assert_eq!(solid_family_of("family = [1]"), None);
        assert_eq!(solid_family_of("not toml ["), None);
    }

    #[test]
    fn named_solids_and_parameters_build() {
        let cube = parse("family = \"platonic\"\nsolid = \"cube\"", &[]).unwrap();
        assert_eq!(cube.name, "cube");
        assert!((cube.solid.volume() - (2.0 / 3f64.sqrt()).powi(3)).abs() < 1e-14);
        let s = parse("name = \"rod\"\nfamily = \"spherocylinder\"\naspect = 2", &[]).unwrap();
        assert_eq!((s.name.as_str(), s.params.clone()), ("rod", vec![("aspect".to_string(), 2.0)]));
        // A set parameter takes the family's label and drops the reference.
        let text = "name = \"rod\"\nfamily = \"spherocylinder\"\naspect = 2\nreference = \"x\"";
        let s = parse(text, &[("aspect".into(), 1.0)]).unwrap();
        assert_eq!((s.name.as_str(), s.reference.as_deref()), ("spherocylinder", None));
        assert!((s.solid.volume() - std::f64::consts::PI * (4.0 / 3.0 + 2.0)).abs() < 1e-13);
    }

    #[test]
    fn misplaced_and_missing_keys_are_refused_by_line() {
        let e = error("family = \"sphere\"\np = 2");
        assert_eq!(e, "s.toml: line 2: `p` does not apply to family \"sphere\"");
        let e = error("family = \"ellipsoid\"\na = 1\nb = 1");
        assert_eq!(e, "s.toml: family \"ellipsoid\" needs the parameter `c`");
        let e = error("family = \"ellipsoid\"\na = 1\nb = 0\nc = 1");
        assert!(e.starts_with("s.toml: line 3: b: must be a positive"), "{e}");
        let e = error("family = \"platonic\"\nsolid = \"cubes\"");
        assert_eq!(e, "s.toml: line 2: solid: \"cubes\" is not a platonic solid");
        let e = error("family = \"polyhedron\"\nvertices = [\n[0, 0, 0],\n[1, 0],\n]");
        assert_eq!(e, "s.toml: line 4: vertices: vertex 2 has 2 numbers, expected [x, y, z]");
        let e = error("family = \"sphere\"\nsolid = \"cube\"");
        assert!(e.contains("line 2: `solid` applies to"), "{e}");
        let e = parse("family = \"sphere\"", &[("p".into(), 1.0)]).unwrap_err().to_string();
        assert!(e.contains("--set p: unknown parameter (family \"sphere\" has no parameters to set)"), "{e}");
        assert!(error("family = \"sphere\"\nradius = 2").contains("unknown field `radius`"));
        let e = error("family = \"ellipsoid\"\na = 1e308\nb = 1e308\nc = 1");
        assert!(e.starts_with("s.toml: the solid is too large or too small for f64: volume inf"), "{e}");
        assert!(error("family = \"spherocylinder\"\naspect = 1e308").contains("too large or too small"));
    }
}
