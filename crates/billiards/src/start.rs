//! Starting arrangements for the paper's frustration experiments.

use std::f64::consts::PI;

use crate::cells::{CellGrid, SEARCH_CELLS_PER_AXIS};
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
/// overlap in the container.
///
/// The pairs are those of a cell grid cut at twice the largest radius the
/// container's area allows: a pair farther apart than the cut cannot bind
/// once some pair or wall within it binds below half the cut, which is
/// checked; otherwise the cut doubles. Linear in the number of disks; each
/// pair's distance is its minimum image, so the result is the minimum over
/// all pairs, bit for bit.
pub(crate) fn max_radius(container: &Container, pos: &[[f64; 2]], s: &[f64]) -> f64 {
    let frame = container.frame();
    let walls = container.walls();
    let s_max = s.iter().cloned().fold(1.0, f64::max);
    let mut r = container.inradius() / s_max;
    for (i, p) in pos.iter().enumerate() {
        for w in &walls {
            r = r.min((w.normal[0] * p[0] + w.normal[1] * p[1] - w.offset) / s[i]);
        }
        if let Some(rc) = container.circle_radius() {
            r = r.min((rc - (p[0] * p[0] + p[1] * p[1]).sqrt()) / s[i]);
        }
    }
    let sum_s2: f64 = s.iter().map(|x| x * x).sum();
    let bound = (container.area() / (PI * sum_s2)).sqrt().min(container.inradius() / s_max);
    let mut cutoff = 2.0 * s_max * bound * CUT_SLACK;
    loop {
        let grid = CellGrid::new(frame, cutoff, SEARCH_CELLS_PER_AXIS);
        let (cells, members) = grid.members(pos);
        let mut found = r;
        for (i, p) in pos.iter().enumerate() {
            grid.around(cells[i] as usize, |cell, _| {
                for &j in members.get(cell).iter().filter(|&&j| (j as usize) < i) {
                    let j = j as usize;
                    let d = frame.min_image([pos[j][0] - p[0], pos[j][1] - p[1]]);
                    found = found.min((d[0] * d[0] + d[1] * d[1]).sqrt() / (s[i] + s[j]));
                }
            });
        }
        // Pairs left out are at least `cutoff` apart; with fewer than
        // three cells along each direction, none is left out.
        let all_pairs = grid.dims().iter().all(|&m| m < 3);
        if all_pairs || 2.0 * s_max * found * CUT_SLACK <= cutoff {
            return found;
        }
        cutoff *= 2.0;
    }
}

/// Margin of the pair cut of [`max_radius`] over the distances it must
/// reach, for the round-off of cell numbers and distances.
const CUT_SLACK: f64 = 1.0 + 1e-6;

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

    /// The minimum over every pair and wall, as `max_radius` was before it
    /// took its pairs from a cell grid.
    fn max_radius_brute_force(container: &Container, pos: &[[f64; 2]], s: &[f64]) -> f64 {
        let frame = container.frame();
        let mut r = container.inradius() / s.iter().cloned().fold(1.0, f64::max);
        for (i, p) in pos.iter().enumerate() {
            for w in &container.walls() {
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

    #[test]
    fn max_radius_from_the_cell_grid_is_the_minimum_over_all_pairs_bit_for_bit() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let containers = [
            Container::Torus { aspect: 1.0 },
            Container::Torus { aspect: 0.3 },
            Container::Strip { aspect: 0.5 },
            Container::Hexagon,
            Container::Square,
            Container::Circle,
            Container::Triangle,
        ];
        for c in containers {
            for n in [1usize, 2, 7, 300] {
                let mut pos = Vec::new();
                while pos.len() < n {
                    if let Some(p) = c.sample(rng.random::<f64>(), rng.random::<f64>()) {
                        pos.push(c.frame().wrap(p));
                    }
                }
                // Equal disks, one enlarged, and a hexagonal arrangement
                // (many pairs at the same distance).
                let mut sizes = vec![1.0; n];
                assert_eq!(max_radius(&c, &pos, &sizes), max_radius_brute_force(&c, &pos, &sizes), "{c} {n}");
                sizes[0] = 4.0;
                assert_eq!(max_radius(&c, &pos, &sizes), max_radius_brute_force(&c, &pos, &sizes), "{c} {n}");
            }
        }
        for (c, pos) in [
            (Container::Torus { aspect: 1.0 }, hex_rows(&Container::Torus { aspect: 1.0 }, 20, 17)),
            (Container::Square, hex_rows(&Container::Square, 9, 10)),
            (Container::Hexagon, hexagon_lattice(6)),
        ] {
            let sizes = vec![1.0; pos.len()];
            assert_eq!(max_radius(&c, &pos, &sizes), max_radius_brute_force(&c, &pos, &sizes), "{c}");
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
