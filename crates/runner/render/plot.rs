//! The sweep plot: found φ against a shape parameter beside the tabulated
//! values, in the style of the paper's Figs. 7, 9, 15 and 18.

use crate::render::axes::{nice_ticks, panel_frames, trim, x_ticks, y_ticks};
use crate::render::svg::Canvas;

/// Colours of the found-φ series, one per basis size (and a seventh, near
/// black, for the best over the sizes, drawn last).
const SERIES_COLOURS: [&str; 7] =
    ["#1f4fbf", "#d0602a", "#2a9d4b", "#8e3fb8", "#b8912a", "#2aa0b8", "#202020"];

/// Found densities of one basis size (or other fixed setting).
pub struct Series {
    /// Legend text.
    pub label: String,
    /// (parameter value, found φ, tabulated φ if any).
    pub points: Vec<(f64, f64, Option<f64>)>,
}

/// A tabulated value drawn beside the found ones.
pub struct Tabulated {
    /// Parameter value.
    pub x: f64,
    /// Tabulated φ.
    pub phi: f64,
    /// False where the tables flag the printed number as wrong or unconfirmed.
    pub trusted: bool,
    /// The tables' own independent value, if they computed one.
    pub independent: Option<f64>,
}

/// φ against the parameter (above) and found − tabulated (below).
pub fn sweep_plot(title: &str, x_label: &str, series: &[Series], tabulated: &[Tabulated]) -> String {
    let (w, h) = (900.0, 660.0);
    let (left, right) = (90.0, 870.0);
    let (top1, bot1) = (50.0, 410.0);
    let (top2, bot2) = (460.0, 590.0);
    let xs = series.iter().flat_map(|s| s.points.iter().map(|p| p.0)).chain(tabulated.iter().map(|t| t.x));
    let (mut x0, mut x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    if x1 <= x0 {
        (x0, x1) = (x0 - 0.5, x0 + 0.5);
    }
    let pad_x = 0.04 * (x1 - x0);
    (x0, x1) = (x0 - pad_x, x1 + pad_x);
    let ys = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .chain(tabulated.iter().map(|t| t.phi))
        .chain(tabulated.iter().filter_map(|t| t.independent));
    let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| (a.min(y), b.max(y)));
    let pad = 0.06 * (hi - lo).max(1e-4);
    let (y0, y1) = (lo - pad, hi + pad);
    let diffs: Vec<f64> =
        series.iter().flat_map(|s| s.points.iter().filter_map(|p| p.2.map(|t| p.1 - t))).collect();
    let dmax = diffs.iter().fold(1e-9f64, |m, d| m.max(d.abs())) * 1.15;
    let sx = |x: f64| left + (x - x0) / (x1 - x0) * (right - left);
    let sy = |y: f64| bot1 - (y - y0) / (y1 - y0) * (bot1 - top1);
    let sd = |d: f64| 0.5 * (top2 + bot2) - d / dmax * 0.5 * (bot2 - top2);
    let mut c = Canvas::new(&w, &h, &[("font-family", &"DejaVu Sans, sans-serif"), ("font-size", &12)]);
    c.leaf("rect", &[("width", &w), ("height", &h), ("fill", &"white")]);
    c.text(
        "text",
        &[("x", &(0.5 * (left + right))), ("y", &26), ("text-anchor", &"middle"), ("font-size", &16)],
        title,
    );
    panel_frames(&mut c, left, right, &[(top1, bot1), (top2, bot2)]);
    let ticks: Vec<(f64, String)> = nice_ticks(x0, x1).into_iter().map(|t| (t, trim(t))).collect();
    x_ticks(&mut c, &ticks, sx, &[bot1, bot2]);
    c.text(
        "text",
        &[
            ("x", &(0.5 * (left + right))),
            ("y", &(bot2 + 40.0)),
            ("text-anchor", &"middle"),
            ("font-size", &14),
        ],
        x_label,
    );
    y_ticks(&mut c, y0, y1, left, sy);
    let mid1 = 0.5 * (top1 + bot1);
    c.text(
        "text",
        &[
            ("x", &22),
            ("y", &mid1),
            ("transform", &format!("rotate(-90 22 {mid1})")),
            ("text-anchor", &"middle"),
            ("font-size", &14),
        ],
        "φ",
    );
    for d in [-dmax / 1.15, 0.0, dmax / 1.15] {
        let y = sd(d);
        let label = if d == 0.0 { "0".to_string() } else { format!("{d:+.1e}") };
        c.text(
            "text",
            &[("x", &(left - 8.0)), ("y", &format!("{:.2}", y + 4.0)), ("text-anchor", &"end")],
            &label,
        );
    }
    let zero = format!("{:.2}", sd(0.0));
    c.leaf(
        "line",
        &[
            ("x1", &left),
            ("y1", &zero),
            ("x2", &right),
            ("y2", &zero),
            ("stroke", &"gray"),
            ("stroke-dasharray", &"4,3"),
        ],
    );
    let mid2 = 0.5 * (top2 + bot2);
    c.text(
        "text",
        &[
            ("x", &22),
            ("y", &mid2),
            ("transform", &format!("rotate(-90 22 {mid2})")),
            ("text-anchor", &"middle"),
        ],
        "found − tabulated",
    );
    for t in tabulated {
        let (x, y) = (sx(t.x), sy(t.phi));
        let (stroke, dash): (&str, Option<&str>) =
            if t.trusted { ("black", None) } else { ("#999", Some("2,2")) };
        let (bx, by) = (format!("{:.2}", x - 5.5), format!("{:.2}", y - 5.5));
        let mut attrs: Vec<(&str, &dyn std::fmt::Display)> = vec![
            ("x", &bx),
            ("y", &by),
            ("width", &11),
            ("height", &11),
            ("fill", &"none"),
            ("stroke", &stroke),
        ];
        if let Some(dash) = &dash {
            attrs.push(("stroke-dasharray", dash));
        }
        attrs.push(("stroke-width", &1.4));
        c.with_title("rect", &attrs, &format!("tabulated {} = {}", trim(t.x), t.phi));
    }
    for (t, v) in tabulated.iter().filter_map(|t| t.independent.map(|v| (t, v))) {
        let (x, y) = (sx(t.x), sy(v));
        c.with_title(
            "path",
            &[
                ("d", &format!("M{:.2},{y:.2}h12M{x:.2},{:.2}v12", x - 6.0, y - 6.0)),
                ("stroke", &"#2a7d2a"),
                ("stroke-width", &1.4),
            ],
            &format!("independent {} = {v}", trim(t.x)),
        );
    }
    for (i, series) in series.iter().enumerate() {
        let colour = SERIES_COLOURS[i % SERIES_COLOURS.len()];
        let mut pts = series.points.clone();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let path: Vec<String> = pts.iter().map(|p| format!("{:.2},{:.2}", sx(p.0), sy(p.1))).collect();
        c.leaf(
            "polyline",
            &[("points", &path.join(" ")), ("fill", &"none"), ("stroke", &colour), ("stroke-width", &1.3)],
        );
        for &(x, phi, tab) in &pts {
            let cx = format!("{:.2}", sx(x));
            c.with_title(
                "circle",
                &[("cx", &cx), ("cy", &format!("{:.2}", sy(phi))), ("r", &3.2), ("fill", &colour)],
                &format!("{x_label} = {}: φ = {phi:.10}", trim(x)),
            );
            if let Some(t) = tab {
                c.leaf(
                    "circle",
                    &[("cx", &cx), ("cy", &format!("{:.2}", sd(phi - t))), ("r", &3), ("fill", &colour)],
                );
            }
        }
    }
    // The legend, in the corner of the φ panel that hides the fewest marks.
    let independent = tabulated.iter().any(|t| t.independent.is_some());
    let rows = series.len() + 1 + usize::from(independent);
    let size = (250.0, 18.0 * rows as f64 + 10.0);
    let mut marks: Vec<(f64, f64)> = Vec::new();
    for series in series {
        let mut pts: Vec<(f64, f64)> = series.points.iter().map(|p| (sx(p.0), sy(p.1))).collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        marks.extend(pts.windows(2).flat_map(|ab| {
            (0..8).map(move |k| {
                let t = k as f64 / 8.0;
                (ab[0].0 + t * (ab[1].0 - ab[0].0), ab[0].1 + t * (ab[1].1 - ab[0].1))
            })
        }));
        marks.extend(pts.last());
    }
    marks.extend(tabulated.iter().map(|t| (sx(t.x), sy(t.phi))));
    let (bx, by) = legend_corner(&marks, (left, right, top1, bot1), size);
    c.leaf(
        "rect",
        &[
            ("x", &format!("{bx:.1}")),
            ("y", &format!("{by:.1}")),
            ("width", &size.0),
            ("height", &format!("{:.1}", size.1)),
            ("fill", &"white"),
            ("fill-opacity", &0.85),
            ("stroke", &"#ccc"),
        ],
    );
    let (mx, tx) = (bx + 14.0, bx + 24.0);
    let row_y = |i: usize| by + 14.0 + 18.0 * i as f64;
    for (i, series) in series.iter().enumerate() {
        let colour = SERIES_COLOURS[i % SERIES_COLOURS.len()];
        let ly = row_y(i);
        c.leaf(
            "circle",
            &[("cx", &format!("{mx:.1}")), ("cy", &format!("{ly:.1}")), ("r", &4), ("fill", &colour)],
        );
        c.text(
            "text",
            &[("x", &format!("{tx:.1}")), ("y", &format!("{:.1}", ly + 4.0))],
            &format!("found, {}", series.label),
        );
    }
    let ly = row_y(series.len());
    c.leaf(
        "rect",
        &[
            ("x", &format!("{:.1}", mx - 4.5)),
            ("y", &format!("{:.1}", ly - 4.5)),
            ("width", &9),
            ("height", &9),
            ("fill", &"none"),
            ("stroke", &"black"),
        ],
    );
    c.text(
        "text",
        &[("x", &format!("{tx:.1}")), ("y", &format!("{:.1}", ly + 4.0))],
        "tabulated (grey: flagged)",
    );
    if independent {
        let ly = row_y(series.len() + 1);
        c.leaf(
            "path",
            &[
                ("d", &format!("M{:.1},{ly:.1}h10M{mx:.1},{:.1}v10", mx - 5.0, ly - 5.0)),
                ("stroke", &"#2a7d2a"),
                ("stroke-width", &1.4),
            ],
        );
        c.text(
            "text",
            &[("x", &format!("{tx:.1}")), ("y", &format!("{:.1}", ly + 4.0))],
            "independent check (seed tables)",
        );
    }
    c.finish()
}

/// The top-left corner of a legend box of `size` inside the panel
/// `(left, right, top, bottom)`: of the panel's four corners (top right
/// first), the one whose box covers the fewest of `marks` (screen points).
fn legend_corner(
    marks: &[(f64, f64)],
    (left, right, top, bottom): (f64, f64, f64, f64),
    size: (f64, f64),
) -> (f64, f64) {
    let (w, h) = size;
    let corners = [
        (right - w - 6.0, top + 6.0),
        (left + 6.0, top + 6.0),
        (right - w - 6.0, bottom - h - 6.0),
        (left + 6.0, bottom - h - 6.0),
    ];
    let covered = |&(x, y): &(f64, f64)| {
        marks.iter().filter(|m| (x..=x + w).contains(&m.0) && (y..=y + h).contains(&m.1)).count()
    };
    corners.into_iter().min_by_key(covered).expect("four corners")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_legend_goes_to_the_emptiest_corner() {
        let panel = (0.0, 100.0, 0.0, 100.0);
        let size = (30.0, 20.0);
        // Nothing plotted: the top right.
        assert_eq!(legend_corner(&[], panel, size), (64.0, 6.0));
        // Marks in the top right: the top left.
        let top_right = [(80.0, 10.0), (90.0, 15.0)];
        assert_eq!(legend_corner(&top_right, panel, size), (6.0, 6.0));
        // Marks along the top: a bottom corner.
        let top = [(10.0, 10.0), (80.0, 10.0)];
        assert_eq!(legend_corner(&top, panel, size), (64.0, 74.0));
    }
}
