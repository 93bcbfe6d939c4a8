//! Pictures of packings: the cell and its neighbouring images as SVG, with
//! arcs drawn as true SVG arcs, and the same rendered to PNG.

use crate::render::svg::{Canvas, MAX_ELEMENTS};
use densest_asc::Packing;
use densest_shapes::{Edge, Motion, Shape, Vec2};
use std::collections::BTreeMap;
use std::fmt::Write;

/// Colours per basis index (colour-blind-safe palette, cycled).
const PALETTE: [&str; 8] =
    ["#4477aa", "#ee6677", "#228833", "#ccbb44", "#66ccee", "#aa3377", "#bbbbbb", "#ee8866"];

/// SVG path data of a shape placed at `p` with angle `theta` (spikes
/// separately, as they have no area).
fn outline_path(shape: &Shape, p: Vec2, theta: f64) -> (String, Vec<(Vec2, Vec2)>) {
    let place = Motion::from_angle(theta, p);
    let mut d = String::new();
    for (k, e) in shape.boundary().iter().enumerate() {
        let e = e.transformed(place.cos, place.sin, place.offset);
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
    let spikes = shape.spikes().iter().map(|sp| (place.apply(sp.from), place.apply(sp.to))).collect();
    (d, spikes)
}

/// The packing's cell and its 3×3 neighbourhood of images, particles
/// coloured by basis index, with `caption` underneath.
pub fn svg(shape: &Shape, packing: &Packing, caption: &str) -> String {
    let view = View::new(shape, packing);
    let (w, h) = view.size();
    let mut c = Canvas::new(&format!("{w:.0}"), &format!("{h:.0}"), &[]);
    panel(&mut c, &view, shape, packing, caption, "view");
    c.finish()
}

/// Several packings side by side, `columns` to a row, each panel `width`
/// pixels wide: a sweep's contact sheet.
pub fn contact_sheet(panels: &[(&Shape, &Packing, String)], columns: usize, width: f64) -> String {
    let columns = columns.max(1);
    let views: Vec<View> = panels.iter().map(|(shape, packing, _)| View::new(shape, packing)).collect();
    let scale = |w: f64| width / w;
    let row_heights: Vec<f64> = views
        .chunks(columns)
        .map(|row| {
            row.iter()
                .map(|v| {
                    let (w, h) = v.size();
                    h * scale(w)
                })
                .fold(0.0, f64::max)
        })
        .collect();
    let total_h: f64 = row_heights.iter().sum();
    let total_w = width * columns.min(views.len().max(1)) as f64;
    let mut c = Canvas::new(&format!("{total_w:.0}"), &format!("{total_h:.0}"), &[]);
    c.leaf("rect", &[("width", &"100%"), ("height", &"100%"), ("fill", &"white")]);
    let mut y = 0.0;
    let mut index = 0;
    for (row, height) in views.chunks(columns).zip(&row_heights) {
        for (j, view) in row.iter().enumerate() {
            let (w, h) = view.size();
            let (shape, packing, caption) = &panels[index];
            c.begin_svg(
                &[
                    ("x", &format!("{:.1}", width * j as f64)),
                    ("y", &format!("{y:.1}")),
                    ("width", &format!("{width:.1}")),
                    ("height", &format!("{:.1}", h * scale(w))),
                    ("viewBox", &format!("0 0 {w:.1} {h:.1}")),
                ],
                &[],
            );
            panel(&mut c, view, shape, packing, caption, &format!("view{index}"));
            c.end();
            index += 1;
        }
        y += height;
    }
    c.finish()
}

/// Height of the caption under a panel, pixels.
const CAPTION_H: f64 = 40.0;

/// What a panel shows: the 3×3 block of cells, clipped to a box around the
/// central cell, and its scale to 800 pixels.
struct View {
    lo: Vec2,
    hi: Vec2,
    scale: f64,
}

impl View {
    fn new(shape: &Shape, packing: &Packing) -> View {
        let a: Vec2 = packing.lattice.column(0).into();
        let b: Vec2 = packing.lattice.column(1).into();
        let corners = [Vec2::zeros(), a, b, a + b];
        let (mut lo, mut hi) = (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY));
        for c in corners {
            lo = lo.inf(&c);
            hi = hi.sup(&c);
        }
        let margin = (hi - lo).norm() * 0.35 + shape.circumradius();
        lo -= Vec2::repeat(margin);
        hi += Vec2::repeat(margin);
        let (w, h) = (hi.x - lo.x, hi.y - lo.y);
        View { lo, hi, scale: 800.0 / w.max(h) }
    }

    /// Drawing width and height, pixels (without the caption).
    fn image(&self) -> (f64, f64) {
        ((self.hi.x - self.lo.x) * self.scale, (self.hi.y - self.lo.y) * self.scale)
    }

    /// Panel width and height with the caption, pixels.
    fn size(&self) -> (f64, f64) {
        let (w, h) = self.image();
        (w, h + CAPTION_H)
    }
}

/// The particles of a panel, each its own path (and its spikes lines).
fn particles(c: &mut Canvas, shape: &Shape, items: &[(usize, Vec2, f64, bool)], stroke: f64) {
    for (i, p, theta, central) in items {
        let (d, spikes) = outline_path(shape, *p, *theta);
        let opacity = if *central { 1.0 } else { 0.45 };
        c.leaf(
            "path",
            &[
                ("d", &d),
                ("fill", &PALETTE[i % PALETTE.len()]),
                ("fill-opacity", &opacity),
                ("stroke", &"black"),
                ("stroke-width", &format!("{stroke:.5}")),
            ],
        );
        for (f, t) in spikes {
            c.leaf(
                "line",
                &[
                    ("x1", &format!("{:.6}", f.x)),
                    ("y1", &format!("{:.6}", f.y)),
                    ("x2", &format!("{:.6}", t.x)),
                    ("y2", &format!("{:.6}", t.y)),
                    ("stroke", &"black"),
                    ("stroke-width", &format!("{:.5}", 2.0 * stroke)),
                ],
            );
        }
    }
}

/// The particles of a panel with more than [`MAX_ELEMENTS`] elements,
/// drawn simply: those that reach into the view, one path per colour and
/// opacity (outlines and all), the spikes one path.
fn simple_particles(
    c: &mut Canvas,
    view: &View,
    shape: &Shape,
    items: &[(usize, Vec2, f64, bool)],
    stroke: f64,
) {
    let reach = shape.circumradius();
    let mut paths: BTreeMap<(usize, bool), String> = BTreeMap::new();
    let mut spikes = String::new();
    for (i, p, theta, central) in items {
        if p.x + reach < view.lo.x
            || p.x - reach > view.hi.x
            || p.y + reach < view.lo.y
            || p.y - reach > view.hi.y
        {
            continue;
        }
        let (d, sp) = outline_path(shape, *p, *theta);
        paths.entry((i % PALETTE.len(), *central)).or_default().push_str(&d);
        for (f, t) in sp {
            let _ = write!(spikes, "M{:.6} {:.6}L{:.6} {:.6}", f.x, f.y, t.x, t.y);
        }
    }
    for ((colour, central), d) in &paths {
        c.leaf(
            "path",
            &[
                ("d", d),
                ("fill", &PALETTE[*colour]),
                ("fill-opacity", &if *central { 1.0 } else { 0.45 }),
                ("stroke", &"black"),
                ("stroke-width", &format!("{stroke:.5}")),
            ],
        );
    }
    if !spikes.is_empty() {
        c.leaf(
            "path",
            &[
                ("d", &spikes),
                ("fill", &"none"),
                ("stroke", &"black"),
                ("stroke-width", &format!("{:.5}", 2.0 * stroke)),
            ],
        );
    }
}

/// Draws one packing: its elements on a white panel with the caption;
/// `clip_id` must be unique in the document.
fn panel(c: &mut Canvas, view: &View, shape: &Shape, packing: &Packing, caption: &str, clip_id: &str) {
    let a: Vec2 = packing.lattice.column(0).into();
    let b: Vec2 = packing.lattice.column(1).into();
    let mut items = Vec::new();
    for n1 in -1..=1 {
        for n2 in -1..=1 {
            let shift = a * n1 as f64 + b * n2 as f64;
            for i in 0..packing.len() {
                items.push((i, packing.position(i) + shift, packing.angle[i], n1 == 0 && n2 == 0));
            }
        }
    }
    let (lo, hi, scale) = (view.lo, view.hi, view.scale);
    let (img_w, img_h) = view.image();
    c.leaf(
        "rect",
        &[
            ("width", &format!("{img_w:.1}")),
            ("height", &format!("{:.1}", img_h + CAPTION_H)),
            ("fill", &"white"),
        ],
    );
    c.begin("defs", &[]);
    c.begin("clipPath", &[("id", &clip_id)]);
    c.leaf("rect", &[("width", &format!("{img_w:.1}")), ("height", &format!("{img_h:.1}"))]);
    c.end();
    c.end();
    c.begin("g", &[("clip-path", &format!("url(#{clip_id})"))]);
    c.begin(
        "g",
        &[(
            "transform",
            &format!("translate({:.4} {:.4}) scale({scale:.6} {:.6})", -lo.x * scale, hi.y * scale, -scale),
        )],
    );
    let stroke = 1.0 / scale;
    if items.len() * (1 + shape.spikes().len()) > MAX_ELEMENTS {
        simple_particles(c, view, shape, &items, stroke);
    } else {
        particles(c, shape, &items, stroke);
    }
    let cell = [Vec2::zeros(), a, a + b, b];
    let pts: Vec<String> = cell.iter().map(|q| format!("{:.6},{:.6}", q.x, q.y)).collect();
    c.leaf(
        "polygon",
        &[
            ("points", &pts.join(" ")),
            ("fill", &"none"),
            ("stroke", &"black"),
            ("stroke-width", &format!("{:.5}", 2.0 * stroke)),
            ("stroke-dasharray", &format!("{:.5} {:.5}", 8.0 * stroke, 5.0 * stroke)),
        ],
    );
    c.end();
    c.end();
    c.text(
        "text",
        &[
            ("x", &10),
            ("y", &format!("{:.0}", img_h + 27.0)),
            ("font-family", &"DejaVu Sans, sans-serif"),
            ("font-size", &18),
        ],
        caption,
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix2;

    /// `k × k` pentagons on the square lattice of the cell `[[k, 0], [0, k]]`.
    fn square_of_pentagons(k: usize) -> (Shape, Packing) {
        let shape = densest_shapes::families::regular_polygon(5).unwrap();
        let side = 2.0 * k as f64;
        let frac =
            (0..k * k).map(|i| Vec2::new((i % k) as f64 / k as f64, (i / k) as f64 / k as f64)).collect();
        let packing = Packing { lattice: Matrix2::new(side, 0.0, 0.0, side), frac, angle: vec![0.0; k * k] };
        (shape, packing)
    }

    #[test]
    fn a_packing_of_many_particles_is_drawn_simply_and_the_picture_renders() {
        // 120,000 particles and their 8 images are more nodes than resvg takes.
        let (shape, packing) = square_of_pentagons(347);
        let picture = svg(&shape, &packing, "many");
        assert!(picture.matches("<path").count() <= 16, "one path per colour and opacity");
        let png = crate::render::png(&picture).expect("the picture renders");
        assert!(png.starts_with(b"\x89PNG"));
    }

    #[test]
    fn a_small_packing_has_a_path_per_particle_image() {
        let (shape, packing) = square_of_pentagons(3);
        assert_eq!(svg(&shape, &packing, "nine").matches("<path").count(), 81);
    }
}
