//! Starting arrangements for the paper's frustration experiments.

use crate::container::{Container, SQRT3};

/// `rows` rows of `per_row` centres, alternate rows shifted by half a
/// spacing, spread evenly over the container's frame (a hexagonal
/// arrangement stretched to the box). For a periodic direction the spacing
/// divides the period; between hard walls the rows sit at the centres of
/// equal bands.
pub fn hex_rows(container: &Container, rows: usize, per_row: usize) -> Vec<[f64; 2]> {
    let f = container.frame();
    let mut out = Vec::with_capacity(rows * per_row);
    for r in 0..rows {
        let off = if r % 2 == 1 { 0.5 } else { 0.0 };
        let v = (r as f64 + 0.5) / rows as f64;
        for c in 0..per_row {
            let u = (c as f64 + 0.25 + off) / per_row as f64;
            out.push([
                f.origin[0] + u * f.basis[0][0] + v * f.basis[1][0],
                f.origin[1] + u * f.basis[0][1] + v * f.basis[1][1],
            ]);
        }
    }
    out
}

/// The perfect hexagonal arrangement of `3k²` centres in the periodic
/// hexagon of unit side (spacing `1/k`), as in the paper's Fig. 4.4.
pub fn hexagon_lattice(k: usize) -> Vec<[f64; 2]> {
    let frame = Container::Hexagon.frame();
    let inv = frame.inverse();
    let a = 1.0 / k as f64;
    // Fine lattice: spacing a, rotated 30° against the cell lattice.
    let b1 = [a * SQRT3 / 2.0, a * 0.5];
    let b2 = [0.0, a];
    let mut out = Vec::with_capacity(3 * k * k);
    let span = 4 * k as i64 + 2;
    for i in -span..=span {
        for j in -span..=span {
            let p = [i as f64 * b1[0] + j as f64 * b2[0], i as f64 * b1[1] + j as f64 * b2[1]];
            let f0 = inv[0][0] * p[0] + inv[0][1] * p[1];
            let f1 = inv[1][0] * p[0] + inv[1][1] * p[1];
            let eps = 1e-9;
            if (-eps..1.0 - eps).contains(&f0) && (-eps..1.0 - eps).contains(&f1) {
                out.push(frame.wrap(p));
            }
        }
    }
    out
}

/// Largest base radius `R` at which disks of sizes `s` at `pos` fit without
/// overlap in the container (brute force over pairs).
pub(crate) fn max_radius(container: &Container, pos: &[[f64; 2]], s: &[f64]) -> f64 {
    let frame = container.frame();
    let walls = container.walls();
    let mut r = container.inradius() / s.iter().cloned().fold(1.0, f64::max);
    for (i, p) in pos.iter().enumerate() {
        for w in &walls {
            r = r.min((w.normal[0] * p[0] + w.normal[1] * p[1] - w.offset) / s[i]);
        }
        if let Some(rc) = container.circle_radius() {
            r = r.min((rc - (p[0] * p[0] + p[1] * p[1]).sqrt()) / s[i]);
        }
        for j in 0..i {
            let d = frame.min_image([pos[j][0] - p[0], pos[j][1] - p[1]]);
            r = r.min((d[0] * d[0] + d[1] * d[1]).sqrt() / (s[i] + s[j]));
        }
    }
    r
}

/// A point at the middle of the container.
pub(crate) fn centre(c: &Container) -> [f64; 2] {
    match *c {
        Container::Torus { aspect } | Container::Strip { aspect } => [0.5, 0.5 * aspect],
        Container::Hexagon | Container::Circle => [0.0, 0.0],
        Container::Square => [0.5, 0.5],
        Container::Triangle => [0.5, SQRT3 / 6.0],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hexagon_lattice_has_3k2_points_at_spacing_1_over_k() {
        for k in [1usize, 2, 5] {
            let pts = hexagon_lattice(k);
            assert_eq!(pts.len(), 3 * k * k, "k = {k}");
            let f = Container::Hexagon.frame();
            let mut dmin = f64::INFINITY;
            for i in 0..pts.len() {
                for j in 0..i {
                    let d = f.min_image([pts[j][0] - pts[i][0], pts[j][1] - pts[i][1]]);
                    dmin = dmin.min((d[0] * d[0] + d[1] * d[1]).sqrt());
                }
            }
            if k > 1 {
                assert!((dmin - 1.0 / k as f64).abs() < 1e-12, "k = {k}: {dmin}");
            }
        }
    }

    #[test]
    fn hex_rows_fill_the_torus() {
        let c = Container::Torus { aspect: 1.0 };
        let p = hex_rows(&c, 8, 7);
        assert_eq!(p.len(), 56);
        assert!(p.iter().all(|q| (0.0..1.0).contains(&q[0]) && (0.0..1.0).contains(&q[1])));
    }
}
