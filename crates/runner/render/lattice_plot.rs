//! The lattice sweep's plot, in the style of Ras, Schilling & Weigel
//! (2011), Figs. 2 and 4: φ(X) above, the optimal orientation below.

use crate::render::axes::{nice_ticks, panel_frames, trim, x_ticks, y_ticks};
use crate::render::svg::Canvas;

/// One point of the curve.
pub struct CurvePoint {
    /// Aspect ratio X.
    pub aspect: f64,
    /// Densest φ at X.
    pub phi: f64,
    /// The optimal orientation in degrees (ω, or the axis's polar angle).
    pub orientation_deg: f64,
    /// Number of contacts.
    pub contacts: usize,
}

/// A local extremum of φ(X).
pub struct Extremum {
    /// A maximum (else a minimum).
    pub is_max: bool,
    /// Where it is.
    pub point: CurvePoint,
}

/// What the plot shows.
pub struct LatticePlot {
    /// The body's name.
    pub body: String,
    /// The lattice's name.
    pub lattice: String,
    /// A 2D body (orientation ω in [0°, 180°]) rather than a spheroid.
    pub planar: bool,
    /// The sampled curve, by increasing X.
    pub points: Vec<CurvePoint>,
    /// Its local extrema.
    pub extrema: Vec<Extremum>,
    /// Reference densities drawn as dashed lines, with their labels.
    pub references: Vec<(f64, &'static str)>,
    /// X on a logarithmic axis.
    pub log_x: bool,
}

/// The SVG plot: in the style of the paper's Figs. 2 and 4: φ(X) above, the
/// orientation below; local maxima (red crosses) and minima (blue circles).
pub fn lattice_plot(plot: &LatticePlot) -> String {
    let (points, singular, log_x) = (&plot.points, &plot.extrema, plot.log_x);
    let (w, h) = (900.0, 640.0);
    let (left, right) = (80.0, 870.0);
    let (top1, bot1) = (40.0, 400.0);
    let (top2, bot2) = (450.0, 590.0);
    let xs: Vec<f64> = points.iter().map(|p| if log_x { p.aspect.log10() } else { p.aspect }).collect();
    let (x0, x1) = (xs[0], xs[xs.len() - 1]);
    let refs = &plot.references;
    let lo = points.iter().map(|p| p.phi).fold(f64::INFINITY, f64::min);
    let hi = points.iter().map(|p| p.phi).chain(refs.iter().map(|r| r.0)).fold(f64::NEG_INFINITY, f64::max);
    let pad = 0.05 * (hi - lo).max(1e-6);
    let (y0, y1) = (lo - pad, hi + pad);
    let sx = |x: f64| left + (x - x0) / (x1 - x0) * (right - left);
    let sy = |y: f64| bot1 - (y - y0) / (y1 - y0) * (bot1 - top1);
    let omax = if plot.planar { 180.0 } else { 90.0 };
    let so = |o: f64| bot2 - o / omax * (bot2 - top2);
    let mut c = Canvas::new(&w, &h, &[("font-family", &"sans-serif"), ("font-size", &12)]);
    c.leaf("rect", &[("width", &w), ("height", &h), ("fill", &"white")]);
    c.text(
        "text",
        &[("x", &(0.5 * (left + right))), ("y", &22), ("text-anchor", &"middle"), ("font-size", &15)],
        &format!("{} on the {} lattice: densest φ(X), one body per site", plot.body, plot.lattice),
    );
    panel_frames(&mut c, left, right, &[(top1, bot1), (top2, bot2)]);
    // X ticks.
    let ticks: Vec<(f64, String)> = if log_x {
        (x0.floor() as i64..=x1.ceil() as i64)
            .map(|e| e as f64)
            .filter(|&e| e >= x0 - 1e-9 && e <= x1 + 1e-9)
            .map(|e| (e, format!("10^{e}")))
            .collect()
    } else {
        nice_ticks(x0, x1).into_iter().map(|t| (t, trim(t))).collect()
    };
    x_ticks(&mut c, &ticks, sx, &[bot1, bot2]);
    c.text(
        "text",
        &[("x", &(0.5 * (left + right))), ("y", &(bot2 + 38.0)), ("text-anchor", &"middle")],
        &format!("aspect ratio X{}", if log_x { " (log scale)" } else { "" }),
    );
    y_ticks(&mut c, y0, y1, left, sy);
    let mid1 = 0.5 * (top1 + bot1);
    c.text(
        "text",
        &[
            ("x", &20),
            ("y", &mid1),
            ("transform", &format!("rotate(-90 20 {mid1})")),
            ("text-anchor", &"middle"),
        ],
        "φ",
    );
    for o in [0.0, omax / 2.0, omax] {
        let y = so(o);
        c.text(
            "text",
            &[("x", &(left - 8.0)), ("y", &format!("{:.2}", y + 4.0)), ("text-anchor", &"end")],
            &format!("{o}°"),
        );
    }
    let mid2 = 0.5 * (top2 + bot2);
    c.text(
        "text",
        &[
            ("x", &20),
            ("y", &mid2),
            ("transform", &format!("rotate(-90 20 {mid2})")),
            ("text-anchor", &"middle"),
        ],
        if plot.planar { "ω" } else { "axis polar angle" },
    );
    for (v, label) in refs {
        let y = format!("{:.2}", sy(*v));
        c.leaf(
            "line",
            &[
                ("x1", &left),
                ("y1", &y),
                ("x2", &right),
                ("y2", &y),
                ("stroke", &"gray"),
                ("stroke-dasharray", &"5,4"),
            ],
        );
        c.text(
            "text",
            &[("x", &(right - 40.0)), ("y", &format!("{:.2}", sy(*v) - 4.0)), ("fill", &"gray")],
            label,
        );
    }
    let path: Vec<String> =
        points.iter().zip(&xs).map(|(p, &x)| format!("{:.2},{:.2}", sx(x), sy(p.phi))).collect();
    c.leaf(
        "polyline",
        &[("points", &path.join(" ")), ("fill", &"none"), ("stroke", &"#1f4fbf"), ("stroke-width", &1.3)],
    );
    for (p, &x) in points.iter().zip(&xs) {
        c.leaf(
            "circle",
            &[
                ("cx", &format!("{:.2}", sx(x))),
                ("cy", &format!("{:.2}", so(p.orientation_deg))),
                ("r", &1.2),
                ("fill", &"#1f4fbf"),
            ],
        );
    }
    for sg in singular {
        let x = sx(if log_x { sg.point.aspect.log10() } else { sg.point.aspect });
        let y = sy(sg.point.phi);
        let (kind, p) = (if sg.is_max { "max" } else { "min" }, &sg.point);
        let tip = format!("{kind} X={} φ={} contacts={}", p.aspect, p.phi, p.contacts);
        if sg.is_max {
            c.with_title(
                "path",
                &[
                    ("d", &format!("M{:.2},{:.2}l8,8m0,-8l-8,8", x - 4.0, y - 4.0)),
                    ("stroke", &"#c00"),
                    ("stroke-width", &1.5),
                ],
                &tip,
            );
        } else {
            c.with_title(
                "circle",
                &[
                    ("cx", &format!("{x:.2}")),
                    ("cy", &format!("{y:.2}")),
                    ("r", &3.5),
                    ("fill", &"none"),
                    ("stroke", &"#080"),
                    ("stroke-width", &1.3),
                ],
                &tip,
            );
        }
    }
    c.text(
        "text",
        &[("x", &left), ("y", &(h - 8.0)), ("fill", &"#444")],
        "red ×: local maxima, green ○: local minima (golden-section refined); lower panel: optimal orientation",
    );
    c.finish()
}
