//! Shape files (`shapes/*.toml`): a family and its parameter, or a custom
//! boundary given as edges or as vertices with DXF-style bulges.
//!
//! Every problem is reported with the file's name and, where it can be
//! traced, the line of the offending field or edge.

use anyhow::{Context, Result, anyhow, bail};
use densest_shapes::{Arc, Edge, Segment, Shape, Vec2, families};
use serde::Deserialize;
use std::path::Path;
use toml::Spanned;

/// The parsed content of a shape file.
#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct ShapeFile {
    /// `"shape"` when given (see [`crate::input::Kind`]).
    #[serde(rename = "kind")]
    pub _kind: Option<String>,
    /// Display name.
    pub name: Option<String>,
    /// Family: regular_polygon, fat_cross, curved_triangle, moon or custom.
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
    /// Custom boundary as vertices with bulges.
    pub vertices: Option<Vec<Spanned<VertexSpec>>>,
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
#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct VertexSpec {
    /// Position.
    pub at: [f64; 2],
    /// Bulge of the edge to the next vertex.
    #[serde(default)]
    pub bulge: f64,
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

/// Reads and builds a shape file, applying `--set` overrides.
pub fn load_shape(path: &Path, sets: &[(String, f64)]) -> Result<LoadedShape> {
    let text = crate::input::read_text(path)
        .with_context(|| format!("{}: cannot read the shape file", path.display()))?;
    parse_shape(&text, path, sets)
}

/// Builds a shape from the text of a shape file (`path` names it in errors).
pub fn parse_shape(text: &str, path: &Path, sets: &[(String, f64)]) -> Result<LoadedShape> {
    let file: ShapeFile =
        toml::from_str(text).map_err(|e| anyhow!("{}: {}", path.display(), e.to_string().trim_end()))?;
    shape_from_file(file, text, path, sets)
}

/// Builds a shape from an already parsed shape table.
pub fn shape_from_file(
    mut file: ShapeFile,
    text: &str,
    path: &Path,
    sets: &[(String, f64)],
) -> Result<LoadedShape> {
    let name = path.display().to_string();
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
            "k" => {
                file.k = Some(Spanned::new(span, *value));
                file.k_prime = None;
            }
            "k_prime" => {
                file.k_prime = Some(Spanned::new(span, *value));
                file.k = None;
            }
            other => bail!("{name}: --set {other}: unknown parameter (expected sides, w, k or k_prime)"),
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
    let custom_present = file.edges.is_some() || file.vertices.is_some() || file.spikes.is_some();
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
        "custom" => {
            forbid(file.sides.is_some(), "sides")?;
            forbid(file.w.is_some(), "w")?;
            forbid(file.k.is_some() || file.k_prime.is_some(), "k")?;
            (custom_shape(&file, text, &name)?, Vec::new())
        }
        other => bail!(
            "{name}: {family_line}: unknown family {other:?} (expected regular_polygon, fat_cross, curved_triangle, moon or custom)"
        ),
    };
    let shape = match &file.name {
        Some(n) => shape.with_label(n.clone()),
        None => shape,
    };
    Ok(LoadedShape { shape, family, params, reference: file.reference.clone(), source: file.source.clone() })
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
            for (i, v) in vertices.iter().enumerate() {
                let line = line_of(text, v.span().start);
                let p = v.get_ref();
                let q = vertices[(i + 1) % n].get_ref();
                let (a, b) = (Vec2::new(p.at[0], p.at[1]), Vec2::new(q.at[0], q.at[1]));
                if !p.bulge.is_finite() || !a.x.is_finite() || !a.y.is_finite() {
                    bail!("{name}: line {line}: vertex {} has a number that is not finite", i + 1);
                }
                boundary.push(bulge_edge(a, b, p.bulge));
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

/// The edge from `a` to `b` with DXF bulge `tan(θ/4)`.
fn bulge_edge(a: Vec2, b: Vec2, bulge: f64) -> Edge {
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
}
