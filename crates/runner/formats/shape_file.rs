//! Shape files (`shapes/*.toml`): a family and its parameter, or a custom
//! boundary given as edges or as vertices with DXF-style bulges.
//!
//! Every problem is reported with the file's name and, where it can be
//! traced, the line of the offending field or edge.

use anyhow::{Result, anyhow, bail};
use densest_shapes::{Arc, Edge, Segment, Shape, Vec2, families};
use serde::Deserialize;
use std::path::Path;
use toml::Spanned;

/// The parsed content of a shape file.
#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct ShapeFile {
    /// `"shape"` when given (the file's kind; files without it are told
    /// apart by their keys).
    #[serde(rename = "kind")]
    pub _kind: Option<String>,
    /// Display name.
    pub name: Option<String>,
    /// Family: regular_polygon, fat_cross, curved_triangle, moon,
    /// spheropolygon or custom.
    pub family: Spanned<String>,
    /// Number of sides (regular_polygon).
    pub sides: Option<Spanned<i64>>,
    /// Width ratio (fat_cross).
    pub w: Option<Spanned<f64>>,
    /// Curvature (curved_triangle, moon).
    pub k: Option<Spanned<f64>>,
    /// Inradius ratio of concave curved triangles (alternative to k).
    pub k_prime: Option<Spanned<f64>>,
    /// Custom boundary as explicit edges.
    pub edges: Option<Vec<Spanned<EdgeSpec>>>,
    /// Custom boundary as vertices with bulges (or the spheropolygon's
    /// polygon).
    pub vertices: Option<Vec<Spanned<VertexSpec>>>,
    /// Bulges of plain `[x, y]` vertices, one per vertex.
    pub bulges: Option<Spanned<Vec<f64>>>,
    /// Rounding radius (spheropolygon; HOOMD's name for it).
    pub sweep_radius: Option<Spanned<f64>>,
    /// Spikes of a custom shape.
    pub spikes: Option<Vec<Spanned<SpikeSpec>>>,
    /// Where the shape comes from (free text).
    pub source: Option<String>,
    /// Id of a reference density in the seed tables.
    pub reference: Option<String>,
}

/// One edge as written in a file (the packing JSON uses the same form).
#[derive(Debug, Deserialize, Clone, serde::Serialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum EdgeSpec {
    /// A straight edge.
    Segment {
        /// Start.
        from: [f64; 2],
        /// End.
        to: [f64; 2],
    },
    /// A circular edge.
    Arc {
        /// Centre.
        center: [f64; 2],
        /// Radius.
        radius: f64,
        /// Start.
        from: [f64; 2],
        /// End.
        to: [f64; 2],
        /// Counter-clockwise from `from` to `to`.
        ccw: bool,
    },
    /// A zero-width hard segment.
    Spike {
        /// Base on the boundary.
        from: [f64; 2],
        /// Tip.
        to: [f64; 2],
    },
}

/// A vertex of a bulge-form boundary: the edge from it to the next vertex is
/// straight (`bulge = 0`) or an arc with `bulge = tan(θ/4)`, θ its signed
/// sweep (positive: counter-clockwise, bulging to the right of travel).
/// Written `{at = [x, y], bulge = b}` or, as coxeter and HOOMD write
/// polygons, plainly `[x, y]` (then its bulge may come from a `bulges` list).
#[derive(Debug, Clone)]
pub struct VertexSpec {
    /// Position.
    pub at: [f64; 2],
    /// Bulge of the edge to the next vertex.
    pub bulge: f64,
    /// Whether it was written as a plain `[x, y]`.
    pub plain: bool,
}

/// The table form of a vertex.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct VertexTable {
    at: [f64; 2],
    #[serde(default)]
    bulge: f64,
}

impl<'de> Deserialize<'de> for VertexSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct Form;
        impl<'de> serde::de::Visitor<'de> for Form {
            type Value = VertexSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a vertex: [x, y] or {at = [x, y], bulge = b}")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> std::result::Result<VertexSpec, A::Error> {
                use serde::de::Error;
                let two = &"an array of length 2";
                let x = seq.next_element::<f64>()?.ok_or_else(|| A::Error::invalid_length(0, two))?;
                let y = seq.next_element::<f64>()?.ok_or_else(|| A::Error::invalid_length(1, two))?;
                let mut len = 2;
                while seq.next_element::<serde::de::IgnoredAny>()?.is_some() {
                    len += 1;
                }
                if len != 2 {
                    return Err(A::Error::invalid_length(len, two));
                }
                Ok(VertexSpec { at: [x, y], bulge: 0.0, plain: true })
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> std::result::Result<VertexSpec, A::Error> {
                let t = VertexTable::deserialize(serde::de::value::MapAccessDeserializer::new(map))?;
                Ok(VertexSpec { at: t.at, bulge: t.bulge, plain: false })
            }
        }
        d.deserialize_any(Form)
    }
}

/// A spike of a custom shape.
#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct SpikeSpec {
    /// Base on the boundary.
    pub from: [f64; 2],
    /// Tip.
    pub to: [f64; 2],
}

/// A loaded shape with what is known about where it came from.
#[derive(Debug, Clone)]
pub struct LoadedShape {
    /// The checked shape.
    pub shape: Shape,
    /// Family name as written in the file.
    pub family: String,
    /// Family parameters after `--set` (name, value).
    pub params: Vec<(String, f64)>,
    /// Reference id from the file, if any.
    pub reference: Option<String>,
    /// Where the shape comes from (the file's `source`).
    pub source: Option<String>,
}

/// Converts an edge as written into a shapes-crate edge.
pub fn edge_from_spec(spec: &EdgeSpec) -> Edge {
    let v = |p: [f64; 2]| Vec2::new(p[0], p[1]);
    match *spec {
        EdgeSpec::Segment { from, to } => Edge::Segment(Segment { from: v(from), to: v(to) }),
        EdgeSpec::Spike { from, to } => Edge::Spike(Segment { from: v(from), to: v(to) }),
        EdgeSpec::Arc { center, radius, from, to, ccw } => {
            Edge::Arc(Arc::new(v(center), radius, v(from), v(to), ccw))
        }
    }
}

/// The written form of an edge.
pub fn edge_to_spec(e: &Edge) -> EdgeSpec {
    let p = |v: Vec2| [v.x, v.y];
    match e {
        Edge::Segment(s) => EdgeSpec::Segment { from: p(s.from), to: p(s.to) },
        Edge::Spike(s) => EdgeSpec::Spike { from: p(s.from), to: p(s.to) },
        Edge::Arc(a) => {
            EdgeSpec::Arc { center: p(a.center), radius: a.radius, from: p(a.from), to: p(a.to), ccw: a.ccw }
        }
    }
}

/// 1-based line number of a byte offset.
pub fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].bytes().filter(|b| *b == b'\n').count() + 1
}

/// Parses `key=value` overrides; a key given twice, or both `k` and
/// `k_prime` (one curvature under two names), is refused.
pub fn parse_sets(sets: &[String]) -> Result<Vec<(String, f64)>> {
    let parsed: Vec<(String, f64)> = sets
        .iter()
        .map(|s| {
            let (k, v) = s.split_once('=').ok_or_else(|| anyhow!("--set {s}: expected key=value"))?;
            let value: f64 = v.trim().parse().map_err(|_| anyhow!("--set {s}: {v:?} is not a number"))?;
            if !value.is_finite() {
                bail!("--set {s}: value must be finite");
            }
            Ok((k.trim().to_string(), value))
        })
        .collect::<Result<_>>()?;
    for (i, (key, _)) in parsed.iter().enumerate() {
        if parsed[..i].iter().any(|(k, _)| k == key) {
            bail!("--set {key}: given twice");
        }
    }
    let has = |key: &str| parsed.iter().any(|(k, _)| k == key);
    if has("k") && has("k_prime") {
        bail!("--set k and --set k_prime: give either, not both (they set the same curvature)");
    }
    Ok(parsed)
}

/// Builds a shape from the text of a shape file (`path` names it in errors):
/// TOML, or a JSON object with HOOMD's keys ([`hoomd_shape`]).
pub fn parse_shape(text: &str, path: &Path, sets: &[(String, f64)]) -> Result<LoadedShape> {
    if is_json(text) {
        if let Some((key, _)) = sets.first() {
            bail!("{}: --set {key}: a HOOMD shape has no parameters to set", path.display());
        }
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| anyhow!("{}: {e}", path.display()))?;
        let (shape, radius) = hoomd_shape(&value).map_err(|e| anyhow!("{}: {e}", path.display()))?;
        let (family, params) = match radius {
            Some(r) => ("spheropolygon", vec![("sweep_radius".to_string(), r)]),
            None => ("custom", Vec::new()),
        };
        return Ok(LoadedShape { shape, family: family.to_string(), params, reference: None, source: None });
    }
    let file: ShapeFile =
        toml::from_str(text).map_err(|e| anyhow!("{}: {}", path.display(), e.to_string().trim_end()))?;
    shape_from_file(file, text, path, sets)
}

/// Whether a shape file's text is JSON (a TOML file cannot start with `{`).
pub fn is_json(text: &str) -> bool {
    text.trim_start().starts_with('{')
}

/// Keys of HOOMD's and coxeter's shape dictionaries that say nothing about
/// the boundary, accepted and not used.
const HOOMD_IGNORED_KEYS: [&str; 5] = ["ignore_statistics", "area", "centroid", "moment_inertia", "name"];

/// A shape from a dictionary with HOOMD's keys: `{"type": "Polygon" |
/// "ConvexPolygon" | "SimplePolygon", "vertices": [[x, y], ...]}`
/// (`rounding_radius`, as in GSD's `type_shapes`, makes a spheropolygon),
/// `{"type": "ConvexSpheropolygon", "vertices": ..., "sweep_radius": r}`, or
/// `{"type": "Sphere" | "Disk", "diameter": d}`. Returns the shape and the
/// rounding radius when there is one.
pub fn hoomd_shape(value: &serde_json::Value) -> Result<(Shape, Option<f64>)> {
    let obj = value.as_object().ok_or_else(|| anyhow!("a HOOMD shape is a JSON object"))?;
    let kind = obj.get("type").and_then(|t| t.as_str()).ok_or_else(|| {
        anyhow!("a HOOMD shape needs a \"type\" (Polygon, ConvexPolygon, ConvexSpheropolygon, Sphere)")
    })?;
    let allowed: &[&str] = match kind {
        "Polygon" => &["vertices", "rounding_radius"],
        "ConvexPolygon" | "SimplePolygon" => &["vertices"],
        "ConvexSpheropolygon" => &["vertices", "sweep_radius"],
        "Sphere" | "Disk" => &["diameter"],
        other => bail!(
            "type {other:?}: not a 2D shape densest reads (Polygon, ConvexPolygon, SimplePolygon, ConvexSpheropolygon, Sphere, Disk)"
        ),
    };
    if let Some(key) = obj
        .keys()
        .find(|k| *k != "type" && !allowed.contains(&k.as_str()) && !HOOMD_IGNORED_KEYS.contains(&k.as_str()))
    {
        bail!("{kind}: unknown key {key:?} (expected {})", allowed.join(", "));
    }
    let number = |key: &str| -> Result<Option<f64>> {
        match obj.get(key) {
            None => Ok(None),
            Some(v) => match v.as_f64().filter(|x| x.is_finite() && *x >= 0.0) {
                Some(x) => Ok(Some(x)),
                None => bail!("{kind}: \"{key}\" = {v}: must be a finite number >= 0"),
            },
        }
    };
    if matches!(kind, "Sphere" | "Disk") {
        let d = number("diameter")?.ok_or_else(|| anyhow!("{kind}: needs \"diameter\""))?;
        if d <= 0.0 {
            bail!("{kind}: \"diameter\" must be positive");
        }
        let s = families::spheropolygon(&[Vec2::zeros()], 0.5 * d).map_err(|e| anyhow!("{kind}: {e}"))?;
        return Ok((s, Some(0.5 * d)));
    }
    let list = obj
        .get("vertices")
        .and_then(|v| v.as_array())
        .ok_or_else(|| anyhow!("{kind}: needs \"vertices\": [[x, y], ...]"))?;
    let mut points = Vec::with_capacity(list.len());
    for (i, v) in list.iter().enumerate() {
        let xy = v.as_array().filter(|a| a.len() == 2 || (a.len() == 3 && a[2].as_f64() == Some(0.0)));
        let xy = xy.and_then(|a| Some(Vec2::new(a[0].as_f64()?, a[1].as_f64()?)));
        match xy.filter(|p| p.x.is_finite() && p.y.is_finite()) {
            Some(p) => points.push(p),
            None => bail!("{kind}: vertices[{i}] = {v}: expected [x, y] (finite numbers)"),
        }
    }
    let radius = match kind {
        "ConvexSpheropolygon" => {
            Some(number("sweep_radius")?.ok_or_else(|| anyhow!("{kind}: needs \"sweep_radius\""))?)
        }
        "Polygon" => number("rounding_radius")?,
        _ => None,
    }
    .filter(|&r| r > 0.0);
    let built = match radius {
        Some(r) => families::spheropolygon(&points, r),
        None => Shape::new("custom", polygon_segments(&points), Vec::new()),
    };
    let shape = built.map_err(|e| anyhow!("{kind}: {e}"))?;
    if kind == "ConvexPolygon" && !shape.is_convex() {
        bail!("{kind}: the polygon is not convex");
    }
    Ok((shape, radius))
}

/// The closed polygon through `points`, as segments.
fn polygon_segments(points: &[Vec2]) -> Vec<Edge> {
    let n = points.len();
    (0..n).map(|i| Edge::Segment(Segment { from: points[i], to: points[(i + 1) % n] })).collect()
}

/// Builds a shape from an already parsed shape table.
pub fn shape_from_file(
    mut file: ShapeFile,
    text: &str,
    path: &Path,
    sets: &[(String, f64)],
) -> Result<LoadedShape> {
    let name = path.display().to_string();
    // The file's own name describes its own parameters only.
    let renamed = sets.iter().any(|(key, value)| file_parameter(&file, key) != Some(*value));
    for (key, value) in sets {
        let span = 0..0;
        match key.as_str() {
            "sides" => {
                if value.fract() != 0.0 {
                    bail!("{name}: --set sides={value}: sides must be an integer");
                }
                file.sides = Some(Spanned::new(span, *value as i64));
            }
            "w" => file.w = Some(Spanned::new(span, *value)),
            "sweep_radius" => file.sweep_radius = Some(Spanned::new(span, *value)),
            "k" => {
                file.k = Some(Spanned::new(span, *value));
                file.k_prime = None;
            }
            "k_prime" => {
                file.k_prime = Some(Spanned::new(span, *value));
                file.k = None;
            }
            other => bail!(
                "{name}: --set {other}: unknown parameter (expected sides, w, k, k_prime or sweep_radius)"
            ),
        }
    }
    let at = |span: std::ops::Range<usize>| {
        if span.end == 0 {
            "(from `set` or --set)".to_string()
        } else {
            format!("line {}", line_of(text, span.start))
        }
    };
    let family = file.family.get_ref().clone();
    let family_line = at(file.family.span());
    let need_f = |v: &Option<Spanned<f64>>, key: &str| -> Result<(f64, String)> {
        match v {
            Some(s) => {
                if !s.get_ref().is_finite() {
                    bail!("{name}: {}: `{key}` must be a finite number", at(s.span()));
                }
                Ok((*s.get_ref(), at(s.span())))
            }
            None => bail!("{name}: family {family:?} needs the parameter `{key}`"),
        }
    };
    let forbid = |present: bool, key: &str| -> Result<()> {
        if present {
            bail!("{name}: `{key}` does not apply to family {family:?}");
        }
        Ok(())
    };
    let custom_present =
        file.edges.is_some() || file.vertices.is_some() || file.spikes.is_some() || file.bulges.is_some();
    forbid(family != "spheropolygon" && file.sweep_radius.is_some(), "sweep_radius")?;
    let (shape, params) = match family.as_str() {
        "regular_polygon" => {
            forbid(file.w.is_some(), "w")?;
            forbid(file.k.is_some() || file.k_prime.is_some(), "k")?;
            forbid(custom_present, "edges")?;
            let sides = file
                .sides
                .as_ref()
                .ok_or_else(|| anyhow!("{name}: family \"regular_polygon\" needs `sides`"))?;
            let n = *sides.get_ref();
            if n < 3 {
                bail!("{name}: {}: `sides` = {n} is outside its range (integers >= 3)", at(sides.span()));
            }
            let s = families::regular_polygon(n as usize).map_err(|e| anyhow!("{name}: {e}"))?;
            (s, vec![("sides".to_string(), n as f64)])
        }
        "fat_cross" => {
            forbid(file.sides.is_some(), "sides")?;
            forbid(file.k.is_some() || file.k_prime.is_some(), "k")?;
            forbid(custom_present, "edges")?;
            let (w, line) = need_f(&file.w, "w")?;
            let s = families::fat_cross(w).map_err(|e| anyhow!("{name}: {line}: {e}"))?;
            (s, vec![("w".to_string(), w)])
        }
        "curved_triangle" => {
            forbid(file.sides.is_some(), "sides")?;
            forbid(file.w.is_some(), "w")?;
            forbid(custom_present, "edges")?;
            let (k, line, params) = match (&file.k, &file.k_prime) {
                (Some(_), Some(_)) => bail!("{name}: give either `k` or `k_prime`, not both"),
                (None, Some(_)) => {
                    let (kp, line) = need_f(&file.k_prime, "k_prime")?;
                    let k = families::curved_triangle_k_from_k_prime(kp)
                        .map_err(|e| anyhow!("{name}: {line}: {e}"))?;
                    (k, line, vec![("k_prime".to_string(), kp)])
                }
                _ => {
                    let (k, line) = need_f(&file.k, "k")?;
                    (k, line, vec![("k".to_string(), k)])
                }
            };
            let s = families::curved_triangle(k).map_err(|e| anyhow!("{name}: {line}: {e}"))?;
            (s, params)
        }
        "moon" => {
            forbid(file.sides.is_some(), "sides")?;
            forbid(file.w.is_some(), "w")?;
            forbid(file.k_prime.is_some(), "k_prime")?;
            forbid(custom_present, "edges")?;
            let (k, line) = need_f(&file.k, "k")?;
            let s = families::moon(k).map_err(|e| anyhow!("{name}: {line}: {e}"))?;
            (s, vec![("k".to_string(), k)])
        }
        "spheropolygon" => {
            forbid(file.sides.is_some(), "sides")?;
            forbid(file.w.is_some(), "w")?;
            forbid(file.k.is_some() || file.k_prime.is_some(), "k")?;
            forbid(file.edges.is_some(), "edges")?;
            forbid(file.spikes.is_some(), "spikes")?;
            forbid(file.bulges.is_some(), "bulges")?;
            let (radius, line) = need_f(&file.sweep_radius, "sweep_radius")?;
            let vertices = file.vertices.as_ref().ok_or_else(|| {
                anyhow!("{name}: family \"spheropolygon\" needs `vertices = [[x, y], ...]`")
            })?;
            let mut points = Vec::new();
            for (i, v) in vertices.iter().enumerate() {
                let p = v.get_ref();
                let line = line_of(text, v.span().start);
                if !p.plain || p.bulge != 0.0 {
                    bail!(
                        "{name}: line {line}: vertex {}: a spheropolygon's vertices are plain [x, y]",
                        i + 1
                    );
                }
                if !(p.at[0].is_finite() && p.at[1].is_finite()) {
                    bail!("{name}: line {line}: vertex {} has a number that is not finite", i + 1);
                }
                points.push(Vec2::new(p.at[0], p.at[1]));
            }
            let s = families::spheropolygon(&points, radius).map_err(|e| anyhow!("{name}: {line}: {e}"))?;
            (s, vec![("sweep_radius".to_string(), radius)])
        }
        "custom" => {
            forbid(file.sides.is_some(), "sides")?;
            forbid(file.w.is_some(), "w")?;
            forbid(file.k.is_some() || file.k_prime.is_some(), "k")?;
            (custom_shape(&file, text, &name)?, Vec::new())
        }
        other => bail!(
            "{name}: {family_line}: unknown family {other:?} (expected regular_polygon, fat_cross, curved_triangle, moon, spheropolygon or custom)"
        ),
    };
    // A `--set` that changes a parameter leaves the family's label
    // ("regular 6-gon"), not the file's name for its own value.
    let shape = match &file.name {
        Some(n) if !renamed => shape.with_label(n.clone()),
        _ => shape,
    };
    // The file's reference belongs to its own parameters: a shape whose
    // parameters were set has none (the command looks one up by the new
    // values).
    let reference = if sets.is_empty() { file.reference.clone() } else { None };
    Ok(LoadedShape { shape, family, params, reference, source: file.source.clone() })
}

/// The value the file itself gives parameter `key`, if any.
fn file_parameter(file: &ShapeFile, key: &str) -> Option<f64> {
    let value = |v: &Option<Spanned<f64>>| v.as_ref().map(|s| *s.get_ref());
    match key {
        "sides" => file.sides.as_ref().map(|s| *s.get_ref() as f64),
        "w" => value(&file.w),
        "k" => value(&file.k),
        "k_prime" => value(&file.k_prime),
        "sweep_radius" => value(&file.sweep_radius),
        _ => None,
    }
}

fn custom_shape(file: &ShapeFile, text: &str, name: &str) -> Result<Shape> {
    let mut lines = Vec::new();
    let mut boundary = Vec::new();
    let mut spikes = Vec::new();
    let mut spike_lines = Vec::new();
    match (&file.edges, &file.vertices) {
        (Some(_), Some(_)) => bail!("{name}: give the boundary as `edges` or as `vertices`, not both"),
        (None, None) => bail!("{name}: family \"custom\" needs `edges` or `vertices`"),
        (Some(edges), None) => {
            for e in edges {
                let line = line_of(text, e.span().start);
                match edge_from_spec(e.get_ref()) {
                    Edge::Spike(s) => {
                        spikes.push(s);
                        spike_lines.push(line);
                    }
                    edge => {
                        boundary.push(edge);
                        lines.push(line);
                    }
                }
            }
        }
        (None, Some(vertices)) => {
            let n = vertices.len();
            let bulges = match &file.bulges {
                None => vec![None; n],
                Some(list) => {
                    let line = line_of(text, list.span().start);
                    if list.get_ref().len() != n {
                        bail!(
                            "{name}: line {line}: `bulges` lists {} numbers for {n} vertices (one per vertex)",
                            list.get_ref().len()
                        );
                    }
                    if let Some(i) = vertices.iter().position(|v| !v.get_ref().plain) {
                        bail!(
                            "{name}: line {}: vertex {} has its own bulge table; with `bulges`, write vertices as [x, y]",
                            line_of(text, vertices[i].span().start),
                            i + 1
                        );
                    }
                    list.get_ref().iter().map(|&b| Some(b)).collect()
                }
            };
            for (i, v) in vertices.iter().enumerate() {
                let line = line_of(text, v.span().start);
                let p = v.get_ref();
                let q = vertices[(i + 1) % n].get_ref();
                let (a, b) = (Vec2::new(p.at[0], p.at[1]), Vec2::new(q.at[0], q.at[1]));
                let bulge = bulges[i].unwrap_or(p.bulge);
                if !bulge.is_finite() || !a.x.is_finite() || !a.y.is_finite() {
                    bail!("{name}: line {line}: vertex {} has a number that is not finite", i + 1);
                }
                boundary.push(bulge_edge(a, b, bulge));
                lines.push(line);
            }
        }
    }
    for s in file.spikes.iter().flatten() {
        spike_lines.push(line_of(text, s.span().start));
        let sp = s.get_ref();
        spikes.push(Segment { from: Vec2::new(sp.from[0], sp.from[1]), to: Vec2::new(sp.to[0], sp.to[1]) });
    }
    Shape::new("custom", boundary, spikes).map_err(|e| {
        use densest_shapes::ShapeError as E;
        let edge_line =
            |i: usize| lines.get(i.wrapping_sub(1)).map(|l| format!("line {l}: ")).unwrap_or_default();
        let where_ = match &e {
            E::NonFinite { edge, .. }
            | E::ZeroLength { edge }
            | E::BadRadius { edge, .. }
            | E::OffCircle { edge, .. }
            | E::ChordTooLong { edge, .. }
            | E::Open { edge, .. } => edge_line(*edge),
            E::SelfIntersecting { a, .. } => edge_line(*a),
            E::BadSpike { spike, .. } => {
                spike_lines.get(spike - 1).map(|l| format!("line {l}: ")).unwrap_or_default()
            }
            _ => String::new(),
        };
        anyhow!("{name}: {where_}{e}")
    })
}

/// The edge from `a` to `b` with DXF bulge `tan(θ/4)` (θ the signed sweep
/// of the arc; 0 gives a segment).
pub fn bulge_edge(a: Vec2, b: Vec2, bulge: f64) -> Edge {
    if bulge == 0.0 {
        return Edge::Segment(Segment { from: a, to: b });
    }
    let sweep = 4.0 * bulge.atan();
    let chord = b - a;
    let len = chord.norm();
    let radius = len / (2.0 * (0.5 * sweep).sin().abs());
    // Centre: from the chord midpoint along the chord's left normal by
    // (len/2)·cot(θ/2) (signed by the sweep).
    let mid = 0.5 * (a + b);
    let left = if len > 0.0 { Vec2::new(-chord.y, chord.x) / len } else { Vec2::zeros() };
    let center = mid + left * (0.5 * len / (0.5 * sweep).tan());
    let mut arc = Arc::new(center, radius, a, b, sweep > 0.0);
    arc.sweep = sweep;
    Edge::Arc(arc)
}

#[cfg(test)]
mod fuzz {
    use super::*;
    use proptest::prelude::*;

    fn seeds() -> Vec<String> {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shapes");
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| std::fs::read_to_string(e.unwrap().path()).unwrap())
            .collect();
        v.sort();
        v
    }

    /// Tokens that tend to reach deep into the builder when spliced in.
    const TOKENS: [&str; 14] = [
        "0",
        "-1",
        "1e308",
        "nan",
        "inf",
        "0.0",
        "1e-300",
        "\"arc\"",
        "\"spike\"",
        "true",
        "[",
        "]",
        "{",
        "=",
    ];

    proptest! {
        #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

        /// Mutated shape files are either built or refused, never a panic.
        #[test]
        fn mutated_shape_files_never_panic(
            which in 0usize..16,
            edits in prop::collection::vec((0usize..4096, 0usize..TOKENS.len(), 0u8..3, any::<u8>()), 1..6),
        ) {
            let seeds = seeds();
            let mut text = seeds[which % seeds.len()].clone().into_bytes();
            for (pos, tok, op, byte) in edits {
                let at = if text.is_empty() { 0 } else { pos % text.len() };
                match op {
                    0 => { text.splice(at..at, TOKENS[tok].bytes()); }
                    1 => { if !text.is_empty() { text.remove(at); } }
                    _ => { if !text.is_empty() { text[at] = byte; } }
                }
            }
            let text = String::from_utf8_lossy(&text).into_owned();
            let _ = parse_shape(&text, Path::new("fuzz.toml"), &[]);
        }

        /// Random custom boundaries (vertices with bulges, spikes) are either
        /// built or refused with an error, never a panic.
        #[test]
        fn random_custom_boundaries_never_panic(
            pts in prop::collection::vec((-3.0f64..3.0, -3.0f64..3.0, -2.0f64..2.0), 0..9),
            spike in prop::option::of((-3.0f64..3.0, -3.0f64..3.0, -3.0f64..3.0, -3.0f64..3.0)),
        ) {
            let mut text = String::from("family = \"custom\"\nvertices = [\n");
            for (x, y, b) in &pts {
                text.push_str(&format!("  {{ at = [{x}, {y}], bulge = {b} }},\n"));
            }
            text.push_str("]\n");
            if let Some((a, b, c, d)) = spike {
                text.push_str(&format!("spikes = [ {{ from = [{a}, {b}], to = [{c}, {d}] }} ]\n"));
            }
            let _ = parse_shape(&text, Path::new("fuzz.toml"), &[]);
        }
    }

    /// The file's name labels its own parameters only: a `--set` to
    /// another value labels the shape by its family and value.
    #[test]
    fn the_label_follows_a_set_parameter() {
        let text = "name = \"pentagon\"\nfamily = \"regular_polygon\"\nsides = 5\n";
        let label = |sets: &[(String, f64)]| {
            parse_shape(text, Path::new("p.toml"), sets).unwrap().shape.label().to_string()
        };
        assert_eq!(label(&[]), "pentagon");
        assert_eq!(label(&[("sides".to_string(), 5.0)]), "pentagon");
        assert_eq!(label(&[("sides".to_string(), 6.0)]), "regular 6-gon");
    }
}

#[cfg(test)]
mod hoomd_tests {
    use super::*;

    fn json(text: &str) -> Result<LoadedShape> {
        parse_shape(text, Path::new("s.json"), &[])
    }

    #[test]
    fn hoomd_dictionaries_build_polygons_spheropolygons_and_disks() {
        let square = "[[-1, -1], [1, -1], [1, 1], [-1, 1]]";
        let p = json(&format!("{{\"type\": \"ConvexPolygon\", \"vertices\": {square}}}")).unwrap();
        assert!((p.shape.area() - 4.0).abs() < 1e-12 && p.family == "custom");
        let g = json(&format!("{{\"type\": \"Polygon\", \"rounding_radius\": 0.0, \"vertices\": {square}}}"))
            .unwrap();
        assert!((g.shape.area() - 4.0).abs() < 1e-12);
        let s = json(&format!(
            "{{\"type\": \"ConvexSpheropolygon\", \"sweep_radius\": 0.5, \"ignore_statistics\": false, \"vertices\": {square}}}"
        ))
        .unwrap();
        assert_eq!(
            (s.family.as_str(), s.params.clone()),
            ("spheropolygon", vec![("sweep_radius".to_string(), 0.5)])
        );
        assert!((s.shape.area() - (4.0 + 4.0 + std::f64::consts::PI * 0.25)).abs() < 1e-12);
        let d = json("{\"type\": \"Sphere\", \"diameter\": 2}").unwrap();
        assert!((d.shape.area() - std::f64::consts::PI).abs() < 1e-12);
        // 3D-style vertices with z = 0 are accepted (coxeter writes them so).
        json("{\"type\": \"Polygon\", \"vertices\": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}").unwrap();
    }

    #[test]
    fn bad_hoomd_dictionaries_are_refused_with_a_message() {
        let cases = [
            ("{\"vertices\": [[0, 0], [1, 0], [0, 1]]}", "needs a \"type\""),
            ("{\"type\": \"ConvexPolyhedron\", \"vertices\": []}", "not a 2D shape"),
            (
                "{\"type\": \"Polygon\", \"vertices\": [[0, 0], [1, 0], [0, 1]], \"colour\": 1}",
                "unknown key \"colour\"",
            ),
            (
                "{\"type\": \"ConvexSpheropolygon\", \"vertices\": [[0, 0], [1, 0], [0, 1]]}",
                "needs \"sweep_radius\"",
            ),
            ("{\"type\": \"Polygon\", \"vertices\": [[0, 0], [1, 0, 2], [0, 1]]}", "vertices[1]"),
            (
                "{\"type\": \"ConvexPolygon\", \"vertices\": [[0, 0], [2, 0], [1, 0.5], [2, 1], [0, 1]]}",
                "not convex",
            ),
            ("{\"type\": \"Disk\", \"diameter\": -1}", "must be a finite number >= 0"),
            ("{\"type\": \"Polygon\", \"vertices\": [[0, 0], [0, 1], [1, 0]]}", "clockwise"),
        ];
        for (text, want) in cases {
            let e = format!("{:#}", json(text).unwrap_err());
            assert!(e.starts_with("s.json: ") && e.contains(want), "{text}: {e}");
        }
    }

    #[test]
    fn plain_vertices_take_a_parallel_bulge_list() {
        let text = "family = \"custom\"\nvertices = [[0, 0], [2, 0], [2, 1], [0, 1]]\nbulges = [0, 0.4142135623730951, 0, 0]\n";
        let s = parse_shape(text, Path::new("v.toml"), &[]).unwrap();
        // A quarter-circle cap on the unit chord: (r²/2)(θ − sin θ), r = 1/√2, θ = π/2.
        let cap = 0.25 * (std::f64::consts::FRAC_PI_2 - 1.0);
        assert!((s.shape.area() - (2.0 + cap)).abs() < 1e-12, "{}", s.shape.area());
    }
}
