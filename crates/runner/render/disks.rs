//! Pictures of billiards packings: the container, the disks and their
//! periodic images, contacts, and the grain picture coloured by lattice
//! orientation.

use crate::render::svg::{Attrs, Canvas, MAX_ELEMENTS};
use densest_billiards::{ContactKind, Container, Disk, Packing};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// The outline of a container, in pixels.
enum Outline {
    /// The circle container: centre and radius, formatted.
    Circle([String; 3]),
    /// A polygon's `points`.
    Polygon(String),
}

/// The drawing area of a packing's pictures: the container outline, the
/// map from container to pixel coordinates, and the periodic images drawn.
struct Frame {
    container: Container,
    /// Bounding box of the outline.
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    /// Pixels per unit length.
    scale: f64,
    outline: Outline,
    /// Lattice vectors of the images drawn: the 3×3 neighbourhood in
    /// periodic directions.
    shifts: Vec<[f64; 2]>,
}

/// Margin around the drawing, pixels.
const PAD: f64 = 10.0;

/// Height of a caption line under a drawing, pixels.
const CAPTION_LINE: f64 = 20.0;

/// A coordinate in pixels as the pictures write it.
fn px(v: f64) -> String {
    format!("{v:.3}")
}

impl Frame {
    fn new(c: Container) -> Frame {
        let frame = c.frame();
        let corners: Vec<[f64; 2]> = match c {
            Container::Torus { aspect } | Container::Strip { aspect } => {
                vec![[0.0, 0.0], [1.0, 0.0], [1.0, aspect], [0.0, aspect]]
            }
            Container::Hexagon => (0..6)
                .map(|k| {
                    let a = std::f64::consts::PI / 6.0 + k as f64 * std::f64::consts::PI / 3.0;
                    [a.cos(), a.sin()]
                })
                .collect(),
            Container::Square => vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
            Container::Circle => vec![[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]],
            Container::Triangle => vec![[0.0, 0.0], [1.0, 0.0], [0.5, 3f64.sqrt() / 2.0]],
        };
        let (x0, x1) =
            corners.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, q| (a.0.min(q[0]), a.1.max(q[0])));
        let (y0, y1) =
            corners.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, q| (a.0.min(q[1]), a.1.max(q[1])));
        let scale = 800.0 / (x1 - x0);
        let mut f = Frame {
            container: c,
            x0,
            x1,
            y0,
            y1,
            scale,
            outline: Outline::Polygon(String::new()),
            shifts: Vec::new(),
        };
        f.outline = if c == Container::Circle {
            Outline::Circle([px(f.tx(0.0)), px(f.ty(0.0)), px(scale)])
        } else {
            let pts: Vec<String> =
                corners.iter().map(|q| format!("{:.3},{:.3}", f.tx(q[0]), f.ty(q[1]))).collect();
            Outline::Polygon(pts.join(" "))
        };
        let r0: &[f64] = if frame.periodic[0] { &[-1.0, 0.0, 1.0] } else { &[0.0] };
        let r1: &[f64] = if frame.periodic[1] { &[-1.0, 0.0, 1.0] } else { &[0.0] };
        for &a in r0 {
            for &b in r1 {
                f.shifts.push([
                    a * frame.basis[0][0] + b * frame.basis[1][0],
                    a * frame.basis[0][1] + b * frame.basis[1][1],
                ]);
            }
        }
        f
    }

    fn tx(&self, x: f64) -> f64 {
        PAD + (x - self.x0) * self.scale
    }

    fn ty(&self, y: f64) -> f64 {
        PAD + (self.y1 - y) * self.scale
    }

    /// Height of the drawing (without a caption), pixels.
    fn height(&self) -> f64 {
        (self.y1 - self.y0) * self.scale + 2.0 * PAD
    }

    /// Draws the outline with the style `attrs`.
    fn outline(&self, c: &mut Canvas, attrs: &Attrs) {
        match &self.outline {
            Outline::Circle([cx, cy, r]) => {
                let mut all: Vec<(&str, &dyn std::fmt::Display)> = vec![("cx", cx), ("cy", cy), ("r", r)];
                all.extend_from_slice(attrs);
                c.leaf("circle", &all);
            }
            Outline::Polygon(points) => {
                let mut all: Vec<(&str, &dyn std::fmt::Display)> = vec![("points", points)];
                all.extend_from_slice(attrs);
                c.leaf("polygon", &all);
            }
        }
    }

    /// Opens the document (with room for `caption_lines` lines under the
    /// drawing), a white background and the group clipped to the container.
    fn open(&self, title: &str, caption_lines: usize) -> Canvas {
        let caption_h = if caption_lines > 0 { CAPTION_LINE * caption_lines as f64 + 16.0 } else { 0.0 };
        let (w, h) = ((self.x1 - self.x0) * self.scale + 2.0 * PAD, self.height() + caption_h);
        let mut c = Canvas::new(&format!("{w:.0}"), &format!("{h:.0}"), &[]);
        c.begin("defs", &[]);
        c.begin("clipPath", &[("id", &"cell")]);
        self.outline(&mut c, &[]);
        c.end();
        c.end();
        c.text("title", &[], title);
        c.leaf("rect", &[("width", &"100%"), ("height", &"100%"), ("fill", &"white")]);
        c.begin("g", &[("clip-path", &"url(#cell)")]);
        c
    }

    /// Closes the clipped group, draws the outline (dashed where periodic)
    /// and the caption lines under the drawing, and closes the document.
    fn close(&self, mut c: Canvas, caption: &[&str]) -> String {
        c.end();
        let mut style: Vec<(&str, &dyn std::fmt::Display)> =
            vec![("fill", &"none"), ("stroke", &"black"), ("stroke-width", &1.5)];
        if self.container.is_periodic() {
            style.push(("stroke-dasharray", &"6,4"));
        }
        self.outline(&mut c, &style);
        for (k, line) in caption.iter().enumerate() {
            let y = format!("{:.0}", self.height() + 18.0 + CAPTION_LINE * k as f64);
            c.text(
                "text",
                &[("x", &PAD), ("y", &y), ("font-family", &"DejaVu Sans, sans-serif"), ("font-size", &14)],
                line,
            );
        }
        c.finish()
    }

    /// The centres of the images of disk `d` that reach into the bounding box.
    fn images<'a>(&'a self, d: &'a Disk) -> impl Iterator<Item = (f64, f64)> + 'a {
        self.shifts.iter().map(|s| (d.x + s[0], d.y + s[1])).filter(|&(x, y)| {
            !(x + d.r < self.x0 || x - d.r > self.x1 || y + d.r < self.y0 || y - d.r > self.y1)
        })
    }

    /// Whether a packing of `disks` disks with `contacts` contacts is drawn
    /// simply: its disks, contact segments and triangles (at most two for
    /// three contacts), each in every image, would pass [`MAX_ELEMENTS`].
    fn simple(&self, disks: usize, contacts: usize) -> bool {
        (disks + 2 * contacts) * self.shifts.len() > MAX_ELEMENTS
    }

    /// Appends the images of disk `d` that reach into the bounding box to
    /// the path data `path`, each a circle of two arcs.
    fn disk_path(&self, path: &mut String, d: &Disk) {
        let r = d.r * self.scale;
        for (x, y) in self.images(d) {
            let _ = write!(
                path,
                "M{} {}a{r:.3} {r:.3} 0 1 0 {} 0a{r:.3} {r:.3} 0 1 0 {} 0Z",
                px(self.tx(x) - r),
                px(self.ty(y)),
                px(2.0 * r),
                px(-2.0 * r)
            );
        }
    }

    /// Draws the disks of `paths` (path data by fill), one path a fill,
    /// without outlines.
    fn paths(&self, c: &mut Canvas, paths: &BTreeMap<String, String>) {
        for (fill, d) in paths {
            c.leaf("path", &[("d", d), ("fill", fill)]);
        }
    }

    /// Draws the images of disk `d` that reach into the bounding box.
    fn disk(&self, c: &mut Canvas, d: &Disk, fill: &str) {
        for (x, y) in self.images(d) {
            c.leaf(
                "circle",
                &[
                    ("cx", &px(self.tx(x))),
                    ("cy", &px(self.ty(y))),
                    ("r", &px(d.r * self.scale)),
                    ("fill", &fill),
                    ("stroke", &"black"),
                    ("stroke-width", &0.8),
                ],
            );
        }
    }
}

/// The paper's picture: disks (rattlers unshaded), contact segments between
/// centres, triangles of mutually touching disks shaded, dots at wall
/// contacts. Periodic containers show the images that reach into the cell.
pub fn svg(p: &Packing) -> String {
    let c = p.container;
    let frame = c.frame();
    let f = Frame::new(c);
    let (tx, ty) = (|x| px(f.tx(x)), |y| px(f.ty(y)));
    let title = format!(
        "{} disks, {}, phi = {:.12}, {} contacts, {} rattlers",
        p.disks.len(),
        c,
        p.phi,
        p.contacts.len(),
        p.rattlers.len()
    );
    let pos: Vec<[f64; 2]> = p.disks.iter().map(|d| [d.x, d.y]).collect();
    let rattler: Vec<bool> = {
        let mut v = vec![false; pos.len()];
        p.rattlers.iter().for_each(|&i| v[i] = true);
        v
    };
    let fill = |i: usize| if rattler[i] { "white" } else { "#c8d4e8" };
    if f.simple(p.disks.len(), p.contacts.len()) {
        // Too many elements: the disks only, one path a fill.
        let mut canvas = f.open(&format!("{title} (drawn simply: disks only, rattlers white)"), 0);
        let mut paths = BTreeMap::new();
        for (i, d) in p.disks.iter().enumerate() {
            f.disk_path(paths.entry(fill(i).to_string()).or_default(), d);
        }
        f.paths(&mut canvas, &paths);
        return f.close(canvas, &[]);
    }
    let mut canvas = f.open(&title, 0);
    // Contact graph with displacement vectors (minimum image).
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); pos.len()];
    let disp = |i: usize, j: usize| frame.min_image([pos[j][0] - pos[i][0], pos[j][1] - pos[i][1]]);
    for ct in &p.contacts {
        if let ContactKind::Pair { j, .. } = ct.kind {
            adj[ct.i].push(j);
            adj[j].push(ct.i);
        }
    }
    for (i, d) in p.disks.iter().enumerate() {
        f.disk(&mut canvas, d, fill(i));
    }
    // Contact triangles.
    for i in 0..pos.len() {
        for &j in adj[i].iter().filter(|&&j| j > i) {
            for &k in adj[j].iter().filter(|&&k| k > j) {
                if !adj[i].contains(&k) {
                    continue;
                }
                let (a, b) = (disp(i, j), disp(i, k));
                for s in &f.shifts {
                    let q = [pos[i][0] + s[0], pos[i][1] + s[1]];
                    let points = format!(
                        "{},{} {},{} {},{}",
                        tx(q[0]),
                        ty(q[1]),
                        tx(q[0] + a[0]),
                        ty(q[1] + a[1]),
                        tx(q[0] + b[0]),
                        ty(q[1] + b[1])
                    );
                    canvas.leaf(
                        "polygon",
                        &[("points", &points), ("fill", &"#5a6f96"), ("fill-opacity", &0.6)],
                    );
                }
            }
        }
    }
    // Contact segments and wall-contact dots.
    let walls = c.walls();
    for ct in &p.contacts {
        let q0 = pos[ct.i];
        match ct.kind {
            ContactKind::Pair { j, .. } => {
                let a = disp(ct.i, j);
                for s in &f.shifts {
                    canvas.leaf(
                        "line",
                        &[
                            ("x1", &tx(q0[0] + s[0])),
                            ("y1", &ty(q0[1] + s[1])),
                            ("x2", &tx(q0[0] + s[0] + a[0])),
                            ("y2", &ty(q0[1] + s[1] + a[1])),
                            ("stroke", &"black"),
                            ("stroke-width", &1.2),
                        ],
                    );
                }
            }
            ContactKind::Wall { wall } => {
                let w = walls[wall];
                let r = p.disks[ct.i].r;
                let q = [q0[0] - r * w.normal[0], q0[1] - r * w.normal[1]];
                canvas
                    .leaf("circle", &[("cx", &tx(q[0])), ("cy", &ty(q[1])), ("r", &2.5), ("fill", &"black")]);
            }
            ContactKind::Circle => {
                let l = (q0[0] * q0[0] + q0[1] * q0[1]).sqrt().max(1e-300);
                let q = [q0[0] / l, q0[1] / l];
                canvas
                    .leaf("circle", &[("cx", &tx(q[0])), ("cy", &ty(q[1])), ("r", &2.5), ("fill", &"black")]);
            }
        }
    }
    f.close(canvas, &[])
}

/// Hues of a grain picture drawn simply (one path per colour).
const SIMPLE_HUES: f64 = 36.0;

/// Fill of disks that are not crystalline in the grain picture.
const DISORDERED_FILL: &str = "#b4b4b4";

/// `#rrggbb` of hue `h` (turns, any real) at HSL saturation `s` and lightness `l`.
fn hsl(h: f64, s: f64, l: f64) -> String {
    let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
    let h6 = h.rem_euclid(1.0) * 6.0;
    let x = c * (1.0 - (h6.rem_euclid(2.0) - 1.0).abs());
    let (r, g, b) = match h6 as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = l - c / 2.0;
    let byte = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    format!("#{:02x}{:02x}{:02x}", byte(r), byte(g), byte(b))
}

/// The grain picture: crystalline disks coloured by their lattice
/// orientation `arg ψ6 / 6` (the hue goes once round over 60°), those in
/// counted grains strongly, those in smaller crystalline patches pale;
/// disks that are not crystalline grey. A caption gives the statistics.
pub fn grains_svg(p: &Packing, rate: f64) -> String {
    let g = p.grains();
    let f = Frame::new(p.container);
    let title = format!("{} disks, {}, E = {rate}, phi = {:.12}", p.disks.len(), p.container, p.phi);
    let summary = format!(
        "crystalline {:.3}, {} grains of >= {} disks, mean {:.1}, largest {} ({:.3} of n)",
        g.crystalline_fraction(),
        g.sizes.len(),
        g.thresholds.min_grain,
        g.mean_size(),
        g.largest(),
        g.largest_fraction()
    );
    let simple = f.simple(p.disks.len(), 0);
    let mut canvas = f.open(&format!("{title}: {summary}"), 3);
    let mut paths = BTreeMap::new();
    for (i, d) in p.disks.iter().enumerate() {
        let [re, im] = g.psi6[i];
        let mut hue = (im.atan2(re) / std::f64::consts::TAU).rem_euclid(1.0);
        if simple {
            hue = (hue * SIMPLE_HUES).round() / SIMPLE_HUES;
        }
        let fill = match (g.crystalline[i], g.grain[i]) {
            (false, _) => DISORDERED_FILL.to_string(),
            (true, Some(_)) => hsl(hue, 0.85, 0.5),
            (true, None) => hsl(hue, 0.6, 0.8),
        };
        if simple {
            f.disk_path(paths.entry(fill).or_default(), d);
        } else {
            f.disk(&mut canvas, d, &fill);
        }
    }
    f.paths(&mut canvas, &paths);
    let legend = if simple {
        "colour: lattice orientation arg(psi6)/6 in steps of 60/36 degrees; grey: not crystalline (drawn simply)"
    } else {
        "colour: lattice orientation arg(psi6)/6, the hue once round over 60 degrees; grey: not crystalline"
    };
    f.close(canvas, &[&title, &summary, legend])
}

#[cfg(test)]
mod tests {
    use super::*;
    use densest_billiards::StopReason;

    /// `rows × per_row` disks of radius just below half their spacing in
    /// rows on the square torus, with no contacts.
    fn rows_on_the_torus(rows: usize, per_row: usize) -> Packing {
        let container = Container::Torus { aspect: 1.0 };
        let r = 0.4999 / per_row.max(rows) as f64;
        let disks: Vec<Disk> = densest_billiards::start::hex_rows(&container, rows, per_row)
            .into_iter()
            .map(|[x, y]| Disk { x, y, r })
            .collect();
        let n = disks.len();
        Packing {
            container,
            phi: n as f64 * std::f64::consts::PI * r * r,
            phi_dynamics: 0.0,
            disks,
            contacts: Vec::new(),
            rattlers: Vec::new(),
            contact_tol: 1e-12,
            min_noncontact_gap: 0.05,
            collisions: 0,
            polished: false,
            certified: None,
            stop: StopReason::CollisionLimit,
        }
    }

    #[test]
    fn a_million_disks_are_drawn_simply_and_the_picture_renders() {
        // Regression: a 1,000,000-disk run ended in exit 2, "cannot parse the
        // SVG: ... nodes limit reached" (resvg takes at most a million nodes).
        let p = rows_on_the_torus(1000, 1000);
        for picture in [svg(&p), grains_svg(&p, 0.001)] {
            assert!(picture.matches("<path").count() < 100, "one path per colour");
            let png = crate::render::png(&picture).expect("the picture renders");
            assert!(png.starts_with(b"\x89PNG"));
        }
    }

    #[test]
    fn a_small_packing_is_drawn_disk_by_disk() {
        let p = rows_on_the_torus(10, 10);
        let picture = svg(&p);
        assert!(picture.matches("<circle").count() >= 100);
        assert!(!picture.contains("<path"));
    }
}
