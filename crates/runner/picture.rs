//! Pictures of packings: the cell and its neighbouring images as SVG, with
//! arcs drawn as true SVG arcs, and the same rendered to PNG.

use anyhow::{Result, anyhow};
use densest_asc::Packing;
use densest_shapes::{Edge, Shape, Vec2};
use std::fmt::Write;

/// Colours per basis index (colour-blind-safe palette, cycled).
const PALETTE: [&str; 8] =
    ["#4477aa", "#ee6677", "#228833", "#ccbb44", "#66ccee", "#aa3377", "#bbbbbb", "#ee8866"];

/// SVG path data of a shape placed at `p` with angle `theta` (spikes
/// separately, as they have no area).
fn outline_path(shape: &Shape, p: Vec2, theta: f64) -> (String, Vec<(Vec2, Vec2)>) {
    let (s, c) = theta.sin_cos();
    let mut d = String::new();
    for (k, e) in shape.boundary().iter().enumerate() {
        let e = e.transformed(c, s, p);
        if k == 0 {
            let f = e.from();
            let _ = write!(d, "M{:.6} {:.6}", f.x, f.y);
        }
        match e {
            Edge::Segment(g) => {
                let _ = write!(d, "L{:.6} {:.6}", g.to.x, g.to.y);
            }
            Edge::Arc(a) => {
                let large = u8::from(a.sweep.abs() > std::f64::consts::PI);
                let sweep = u8::from(a.ccw);
                let _ =
                    write!(d, "A{r:.6} {r:.6} 0 {large} {sweep} {:.6} {:.6}", a.to.x, a.to.y, r = a.radius);
            }
            Edge::Spike(_) => {}
        }
    }
    d.push('Z');
    let spikes = shape
        .spikes()
        .iter()
        .map(|sp| {
            let f = |q: Vec2| Vec2::new(c * q.x - s * q.y + p.x, s * q.x + c * q.y + p.y);
            (f(sp.from), f(sp.to))
        })
        .collect();
    (d, spikes)
}

/// The packing's cell and its 3×3 neighbourhood of images, particles
/// coloured by basis index, with `caption` underneath.
pub fn svg(shape: &Shape, packing: &Packing, caption: &str) -> String {
    let (body, w, h) = panel(shape, packing, caption, "view");
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\">\n{body}</svg>\n"
    )
}

/// Several packings side by side, `columns` to a row, each panel `width`
/// pixels wide: a sweep's contact sheet.
pub fn contact_sheet(panels: &[(&Shape, &Packing, String)], columns: usize, width: f64) -> String {
    let columns = columns.max(1);
    let drawn: Vec<(String, f64, f64)> = panels
        .iter()
        .enumerate()
        .map(|(i, (shape, packing, caption))| panel(shape, packing, caption, &format!("view{i}")))
        .collect();
    let scale = |w: f64| width / w;
    let row_heights: Vec<f64> = drawn
        .chunks(columns)
        .map(|row| row.iter().map(|(_, w, h)| h * scale(*w)).fold(0.0, f64::max))
        .collect();
    let total_h: f64 = row_heights.iter().sum();
    let total_w = width * columns.min(drawn.len().max(1)) as f64;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{total_w:.0}" height="{total_h:.0}" viewBox="0 0 {total_w:.0} {total_h:.0}">"#
    );
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let mut y = 0.0;
    for (row, height) in drawn.chunks(columns).zip(&row_heights) {
        for (j, (body, w, h)) in row.iter().enumerate() {
            let _ = writeln!(
                out,
                r#"<svg x="{:.1}" y="{y:.1}" width="{width:.1}" height="{:.1}" viewBox="0 0 {w:.1} {h:.1}">{body}</svg>"#,
                width * j as f64,
                h * scale(*w)
            );
        }
        y += height;
    }
    out.push_str("</svg>\n");
    out
}

/// The drawing of one packing without the enclosing document: its SVG
/// elements, width and height; `clip_id` must be unique in the document.
fn panel(shape: &Shape, packing: &Packing, caption: &str, clip_id: &str) -> (String, f64, f64) {
    let a: Vec2 = packing.lattice.column(0).into();
    let b: Vec2 = packing.lattice.column(1).into();
    let r = shape.circumradius();
    let mut items = Vec::new();
    for n1 in -1..=1 {
        for n2 in -1..=1 {
            let shift = a * n1 as f64 + b * n2 as f64;
            for i in 0..packing.len() {
                items.push((i, packing.position(i) + shift, packing.angle[i], n1 == 0 && n2 == 0));
            }
        }
    }
    // View: the 3×3 block of cells, clipped to a box around the central cell.
    let corners = [Vec2::zeros(), a, b, a + b];
    let (mut lo, mut hi) = (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY));
    for c in corners {
        lo = lo.inf(&c);
        hi = hi.sup(&c);
    }
    let margin = (hi - lo).norm() * 0.35 + r;
    lo -= Vec2::repeat(margin);
    hi += Vec2::repeat(margin);
    let (w, h) = (hi.x - lo.x, hi.y - lo.y);
    let px = 800.0;
    let scale = px / w.max(h);
    let (img_w, img_h) = (w * scale, h * scale);
    let caption_h = 40.0;
    let mut out = String::new();
    let _ = writeln!(out, r#"<rect width="{img_w:.1}" height="{:.1}" fill="white"/>"#, img_h + caption_h);
    let _ = writeln!(
        out,
        r#"<defs><clipPath id="{clip_id}"><rect width="{img_w:.1}" height="{img_h:.1}"/></clipPath></defs>"#
    );
    let _ = writeln!(
        out,
        r#"<g clip-path="url(#{clip_id})"><g transform="translate({:.4} {:.4}) scale({scale:.6} {:.6})">"#,
        -lo.x * scale,
        hi.y * scale,
        -scale
    );
    let stroke = 1.0 / scale;
    for (i, p, theta, central) in &items {
        let (d, spikes) = outline_path(shape, *p, *theta);
        let opacity = if *central { 1.0 } else { 0.45 };
        let _ = writeln!(
            out,
            r#"<path d="{d}" fill="{}" fill-opacity="{opacity}" stroke="black" stroke-width="{stroke:.5}"/>"#,
            PALETTE[i % PALETTE.len()]
        );
        for (f, t) in spikes {
            let _ = writeln!(
                out,
                r#"<line x1="{:.6}" y1="{:.6}" x2="{:.6}" y2="{:.6}" stroke="black" stroke-width="{:.5}"/>"#,
                f.x,
                f.y,
                t.x,
                t.y,
                2.0 * stroke
            );
        }
    }
    let cell = [Vec2::zeros(), a, a + b, b];
    let pts: Vec<String> = cell.iter().map(|q| format!("{:.6},{:.6}", q.x, q.y)).collect();
    let _ = writeln!(
        out,
        r#"<polygon points="{}" fill="none" stroke="black" stroke-width="{:.5}" stroke-dasharray="{:.5} {:.5}"/>"#,
        pts.join(" "),
        2.0 * stroke,
        8.0 * stroke,
        5.0 * stroke
    );
    let _ = writeln!(out, "</g></g>");
    let _ = writeln!(
        out,
        r#"<text x="10" y="{:.0}" font-family="DejaVu Sans, sans-serif" font-size="18">{}</text>"#,
        img_h + 27.0,
        crate::plot::xml(caption)
    );
    (out, img_w, img_h + caption_h)
}

/// Renders an SVG document to PNG bytes.
pub fn png(svg: &str) -> Result<Vec<u8>> {
    let mut options = resvg::usvg::Options::default();
    options.fontdb_mut().load_system_fonts();
    let tree =
        resvg::usvg::Tree::from_str(svg, &options).map_err(|e| anyhow!("cannot parse the SVG: {e}"))?;
    let size = tree.size().to_int_size();
    let mut pixmap =
        resvg::tiny_skia::Pixmap::new(size.width(), size.height()).ok_or_else(|| anyhow!("empty picture"))?;
    resvg::render(&tree, resvg::tiny_skia::Transform::default(), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(|e| anyhow!("cannot encode the PNG: {e}"))
}
