//! Axes of the plots: round tick values and their labels.

use crate::render::svg::Canvas;

/// A tick label: at most six decimals, trailing zeros dropped.
pub fn trim(t: f64) -> String {
    let s = format!("{t:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

/// About five round tick values in `[a, b]`.
pub fn nice_ticks(a: f64, b: f64) -> Vec<f64> {
    let span = (b - a).max(1e-12);
    let raw = span / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * mag).find(|s| *s >= raw).unwrap_or(10.0 * mag);
    let first = (a / step).ceil() as i64;
    let last = (b / step).floor() as i64;
    (first..=last).map(|i| i as f64 * step).collect()
}

/// Round ticks with labels on a vertical axis at `left`, from `y0` to `y1`
/// (`to_px` maps a value to its pixel row).
pub fn y_ticks(c: &mut Canvas, y0: f64, y1: f64, left: f64, to_px: impl Fn(f64) -> f64) {
    for t in nice_ticks(y0, y1) {
        let y = to_px(t);
        let row = format!("{y:.2}");
        c.leaf(
            "line",
            &[("x1", &(left - 5.0)), ("y1", &row), ("x2", &left), ("y2", &row), ("stroke", &"black")],
        );
        c.text(
            "text",
            &[("x", &(left - 8.0)), ("y", &format!("{:.2}", y + 4.0)), ("text-anchor", &"end")],
            &trim(t),
        );
    }
}

/// The outlines of plot panels spanning `left..right`, one per `(top, bottom)`.
pub fn panel_frames(c: &mut Canvas, left: f64, right: f64, panels: &[(f64, f64)]) {
    for &(t, b) in panels {
        c.leaf(
            "rect",
            &[
                ("x", &left),
                ("y", &t),
                ("width", &(right - left)),
                ("height", &(b - t)),
                ("fill", &"none"),
                ("stroke", &"black"),
            ],
        );
    }
}

/// Labelled ticks `(value, label)` under each panel bottom in `bottoms`
/// (`to_px` maps a value to its pixel column).
pub fn x_ticks(c: &mut Canvas, ticks: &[(f64, String)], to_px: impl Fn(f64) -> f64, bottoms: &[f64]) {
    for (t, label) in ticks {
        let x = format!("{:.2}", to_px(*t));
        for &b in bottoms {
            c.leaf("line", &[("x1", &x), ("y1", &b), ("x2", &x), ("y2", &(b + 5.0)), ("stroke", &"black")]);
            c.text("text", &[("x", &x), ("y", &(b + 18.0)), ("text-anchor", &"middle")], label);
        }
    }
}
