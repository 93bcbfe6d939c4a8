//! Small SVG plotting helpers shared by the lattice and sweep commands, and
//! the sweep plot: found φ against a shape parameter beside the tabulated
//! values, in the style of the paper's Figs. 7, 9, 15 and 18.

use std::fmt::Write as _;

/// Escapes text for SVG.
pub fn xml(t: &str) -> String {
    t.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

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
pub fn y_ticks(s: &mut String, y0: f64, y1: f64, left: f64, to_px: impl Fn(f64) -> f64) {
    for t in nice_ticks(y0, y1) {
        let y = to_px(t);
        let _ =
            writeln!(s, r#"<line x1="{}" y1="{y:.2}" x2="{left}" y2="{y:.2}" stroke="black"/>"#, left - 5.0);
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{:.2}" text-anchor="end">{}</text>"#,
            left - 8.0,
            y + 4.0,
            trim(t)
        );
    }
}

/// Colours of the found-φ series, one per basis size.
const SERIES_COLOURS: [&str; 6] = ["#1f4fbf", "#d0602a", "#2a9d4b", "#8e3fb8", "#b8912a", "#2aa0b8"];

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
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="DejaVu Sans, sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="26" text-anchor="middle" font-size="16">{}</text>"#,
        0.5 * (left + right),
        xml(title)
    );
    for (t, b) in [(top1, bot1), (top2, bot2)] {
        let _ = writeln!(
            s,
            r#"<rect x="{left}" y="{t}" width="{}" height="{}" fill="none" stroke="black"/>"#,
            right - left,
            b - t
        );
    }
    for t in nice_ticks(x0, x1) {
        let x = sx(t);
        for b in [bot1, bot2] {
            let _ =
                writeln!(s, r#"<line x1="{x:.2}" y1="{b}" x2="{x:.2}" y2="{}" stroke="black"/>"#, b + 5.0);
            let _ =
                writeln!(s, r#"<text x="{x:.2}" y="{}" text-anchor="middle">{}</text>"#, b + 18.0, trim(t));
        }
    }
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle" font-size="14">{}</text>"#,
        0.5 * (left + right),
        bot2 + 40.0,
        xml(x_label)
    );
    y_ticks(&mut s, y0, y1, left, sy);
    let mid1 = 0.5 * (top1 + bot1);
    let _ = writeln!(
        s,
        r#"<text x="22" y="{mid1}" transform="rotate(-90 22 {mid1})" text-anchor="middle" font-size="14">φ</text>"#
    );
    for d in [-dmax / 1.15, 0.0, dmax / 1.15] {
        let y = sd(d);
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{:.2}" text-anchor="end">{}</text>"#,
            left - 8.0,
            y + 4.0,
            if d == 0.0 { "0".to_string() } else { format!("{d:+.1e}") }
        );
    }
    let _ = writeln!(
        s,
        r#"<line x1="{left}" y1="{:.2}" x2="{right}" y2="{:.2}" stroke="gray" stroke-dasharray="4,3"/>"#,
        sd(0.0),
        sd(0.0)
    );
    let mid2 = 0.5 * (top2 + bot2);
    let _ = writeln!(
        s,
        r#"<text x="22" y="{mid2}" transform="rotate(-90 22 {mid2})" text-anchor="middle">found − tabulated</text>"#
    );
    for t in tabulated {
        let (x, y) = (sx(t.x), sy(t.phi));
        let style = if t.trusted { r#"stroke="black""# } else { r##"stroke="#999" stroke-dasharray="2,2""## };
        let _ = writeln!(
            s,
            r#"<rect x="{:.2}" y="{:.2}" width="11" height="11" fill="none" {style} stroke-width="1.4"><title>tabulated {} = {}</title></rect>"#,
            x - 5.5,
            y - 5.5,
            trim(t.x),
            t.phi
        );
    }
    for (t, v) in tabulated.iter().filter_map(|t| t.independent.map(|v| (t, v))) {
        let (x, y) = (sx(t.x), sy(v));
        let _ = writeln!(
            s,
            r##"<path d="M{:.2},{y:.2}h12M{x:.2},{:.2}v12" stroke="#2a7d2a" stroke-width="1.4"><title>independent {} = {v}</title></path>"##,
            x - 6.0,
            y - 6.0,
            trim(t.x)
        );
    }
    for (i, series) in series.iter().enumerate() {
        let colour = SERIES_COLOURS[i % SERIES_COLOURS.len()];
        let mut pts = series.points.clone();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let path: Vec<String> = pts.iter().map(|p| format!("{:.2},{:.2}", sx(p.0), sy(p.1))).collect();
        let _ = writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="1.3"/>"#,
            path.join(" ")
        );
        for &(x, phi, tab) in &pts {
            let _ = writeln!(
                s,
                r#"<circle cx="{:.2}" cy="{:.2}" r="3.2" fill="{colour}"><title>{} = {}: φ = {phi:.10}</title></circle>"#,
                sx(x),
                sy(phi),
                xml(x_label),
                trim(x)
            );
            if let Some(t) = tab {
                let _ = writeln!(
                    s,
                    r#"<circle cx="{:.2}" cy="{:.2}" r="3" fill="{colour}"/>"#,
                    sx(x),
                    sd(phi - t)
                );
            }
        }
        let ly = top1 + 18.0 + 18.0 * i as f64;
        let _ = writeln!(
            s,
            r#"<circle cx="{}" cy="{ly}" r="4" fill="{colour}"/><text x="{}" y="{}">found, {}</text>"#,
            right - 240.0,
            right - 230.0,
            ly + 4.0,
            xml(&series.label)
        );
    }
    let ly = top1 + 18.0 + 18.0 * series.len() as f64;
    let _ = writeln!(
        s,
        r#"<rect x="{}" y="{}" width="9" height="9" fill="none" stroke="black"/><text x="{}" y="{}">tabulated (grey: flagged)</text>"#,
        right - 244.5,
        ly - 4.5,
        right - 230.0,
        ly + 4.0
    );
    if tabulated.iter().any(|t| t.independent.is_some()) {
        let ly = ly + 18.0;
        let _ = writeln!(
            s,
            r##"<path d="M{:.1},{ly}h10M{:.1},{:.1}v10" stroke="#2a7d2a" stroke-width="1.4"/><text x="{}" y="{}">independent check (seed tables)</text>"##,
            right - 245.0,
            right - 240.0,
            ly - 5.0,
            right - 230.0,
            ly + 4.0
        );
    }
    s.push_str("</svg>\n");
    s
}
