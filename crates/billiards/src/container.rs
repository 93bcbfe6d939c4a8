//! Containers: the periodic cells and the hard-walled regions of the paper.
//!
//! Every container is described to the simulation by a *frame* (an origin
//! and a basis whose parallelogram covers the region, periodic or not along
//! each basis vector) plus a list of hard walls: flat walls (half-planes) and
//! at most one circular wall. Sizes follow the density conventions of the
//! design notes: the unit square, the unit-radius circle, the unit-side
//! equilateral triangle, a periodic rectangle of width 1, and a periodic
//! regular hexagon of unit side.

use std::f64::consts::PI;
use std::fmt;

/// Square root of 3, used throughout the triangle and hexagon geometry.
pub(crate) const SQRT3: f64 = 1.732_050_807_568_877_2;

/// The region the disks are packed in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Container {
    /// Periodic rectangle `[0,1) × [0,aspect)` (a torus). `aspect` is height over width.
    Torus {
        /// Height over width of the periodic cell.
        aspect: f64,
    },
    /// Strip cut from a cylinder: periodic in x over width 1, hard walls at
    /// `y = 0` and `y = aspect`.
    Strip {
        /// Height over width of the strip.
        aspect: f64,
    },
    /// Regular hexagon of unit side whose three pairs of opposite sides are
    /// glued without change of orientation: the torus of the triangular
    /// lattice spanned by `√3·(1, 0)` and `√3·(1/2, √3/2)`. The hexagon has
    /// two vertical sides and is centred on the origin.
    Hexagon,
    /// Hard-walled unit square `[0,1]²`.
    Square,
    /// Hard circular wall of unit radius centred on the origin.
    Circle,
    /// Hard-walled equilateral triangle of unit side with vertices `(0,0)`,
    /// `(1,0)`, `(1/2, √3/2)`.
    Triangle,
}

/// A flat hard wall: the allowed side is `normal · x ≥ offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wall {
    /// Unit normal pointing into the container.
    pub normal: [f64; 2],
    /// Offset: points on the wall satisfy `normal · x = offset`.
    pub offset: f64,
}

/// The parallelogram that carries the cell grid, and which of its two
/// directions are periodic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Corner of the parallelogram.
    pub origin: [f64; 2],
    /// Its two edge vectors (for a periodic direction: the lattice vector).
    pub basis: [[f64; 2]; 2],
    /// Whether each direction is periodic.
    pub periodic: [bool; 2],
}

impl Frame {
    /// Determinant of the basis (the parallelogram's area).
    pub fn det(&self) -> f64 {
        let [a, b] = self.basis;
        a[0] * b[1] - a[1] * b[0]
    }

    /// Inverse basis as rows: `frac_k = inv[k] · (x − origin)`.
    pub fn inverse(&self) -> [[f64; 2]; 2] {
        let [a, b] = self.basis;
        let d = self.det();
        [[b[1] / d, -b[0] / d], [-a[1] / d, a[0] / d]]
    }

    /// Width of the parallelogram across direction `k` (the distance between
    /// its two sides parallel to the other basis vector).
    pub fn width(&self, k: usize) -> f64 {
        let o = self.basis[1 - k];
        self.det().abs() / (o[0] * o[0] + o[1] * o[1]).sqrt()
    }

    /// Whether the two basis vectors are orthogonal (then minimum images are
    /// found by rounding each fractional coordinate).
    pub fn orthogonal(&self) -> bool {
        let [a, b] = self.basis;
        (a[0] * b[0] + a[1] * b[1]).abs() <= 1e-15 * (a[0].abs() + a[1].abs()) * (b[0].abs() + b[1].abs())
    }

    /// The periodic image of the displacement `d` of smallest length
    /// (identity in non-periodic directions).
    pub fn min_image(&self, d: [f64; 2]) -> [f64; 2] {
        if !self.periodic[0] && !self.periodic[1] {
            return d;
        }
        let inv = self.inverse();
        let mut best = d;
        for k in 0..2 {
            if self.periodic[k] {
                let f = inv[k][0] * best[0] + inv[k][1] * best[1];
                let m = f.round();
                best[0] -= m * self.basis[k][0];
                best[1] -= m * self.basis[k][1];
            }
        }
        if self.orthogonal() {
            return best;
        }
        let base = best;
        let mut best_len = base[0] * base[0] + base[1] * base[1];
        let r0: &[i32] = if self.periodic[0] { &[-1, 0, 1] } else { &[0] };
        let r1: &[i32] = if self.periodic[1] { &[-1, 0, 1] } else { &[0] };
        for &p in r0 {
            for &q in r1 {
                let c = [
                    base[0] + p as f64 * self.basis[0][0] + q as f64 * self.basis[1][0],
                    base[1] + p as f64 * self.basis[0][1] + q as f64 * self.basis[1][1],
                ];
                let l = c[0] * c[0] + c[1] * c[1];
                if l < best_len {
                    best_len = l;
                    best = c;
                }
            }
        }
        best
    }

    /// Maps a point into the parallelogram along the periodic directions.
    pub fn wrap(&self, x: [f64; 2]) -> [f64; 2] {
        let inv = self.inverse();
        let mut p = x;
        for k in 0..2 {
            if self.periodic[k] {
                let f = inv[k][0] * (p[0] - self.origin[0]) + inv[k][1] * (p[1] - self.origin[1]);
                let m = f.floor();
                p[0] -= m * self.basis[k][0];
                p[1] -= m * self.basis[k][1];
            }
        }
        p
    }
}

impl Container {
    /// Short lower-case name, as on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Container::Torus { .. } => "torus",
            Container::Strip { .. } => "strip",
            Container::Hexagon => "hexagon",
            Container::Square => "square",
            Container::Circle => "circle",
            Container::Triangle => "triangle",
        }
    }

    /// Area of the container (for periodic ones, of the periodic cell).
    pub fn area(&self) -> f64 {
        match *self {
            Container::Torus { aspect } | Container::Strip { aspect } => aspect,
            Container::Hexagon => 1.5 * SQRT3,
            Container::Square => 1.0,
            Container::Circle => PI,
            Container::Triangle => SQRT3 / 4.0,
        }
    }

    /// Whether the container has periodic directions.
    pub fn is_periodic(&self) -> bool {
        matches!(self, Container::Torus { .. } | Container::Strip { .. } | Container::Hexagon)
    }

    /// The frame that carries the cell grid.
    pub fn frame(&self) -> Frame {
        match *self {
            Container::Torus { aspect } => {
                Frame { origin: [0.0, 0.0], basis: [[1.0, 0.0], [0.0, aspect]], periodic: [true, true] }
            }
            Container::Strip { aspect } => {
                Frame { origin: [0.0, 0.0], basis: [[1.0, 0.0], [0.0, aspect]], periodic: [true, false] }
            }
            Container::Hexagon => Frame {
                origin: [0.0, 0.0],
                basis: [[SQRT3, 0.0], [SQRT3 / 2.0, 1.5]],
                periodic: [true, true],
            },
            Container::Square => {
                Frame { origin: [0.0, 0.0], basis: [[1.0, 0.0], [0.0, 1.0]], periodic: [false, false] }
            }
            Container::Circle => {
                Frame { origin: [-1.0, -1.0], basis: [[2.0, 0.0], [0.0, 2.0]], periodic: [false, false] }
            }
            Container::Triangle => Frame {
                origin: [0.0, 0.0],
                basis: [[1.0, 0.0], [0.0, SQRT3 / 2.0]],
                periodic: [false, false],
            },
        }
    }

    /// The flat hard walls.
    pub fn walls(&self) -> Vec<Wall> {
        match *self {
            Container::Torus { .. } | Container::Hexagon | Container::Circle => Vec::new(),
            Container::Strip { aspect } => {
                vec![Wall { normal: [0.0, 1.0], offset: 0.0 }, Wall { normal: [0.0, -1.0], offset: -aspect }]
            }
            Container::Square => vec![
                Wall { normal: [1.0, 0.0], offset: 0.0 },
                Wall { normal: [-1.0, 0.0], offset: -1.0 },
                Wall { normal: [0.0, 1.0], offset: 0.0 },
                Wall { normal: [0.0, -1.0], offset: -1.0 },
            ],
            Container::Triangle => vec![
                Wall { normal: [0.0, 1.0], offset: 0.0 },
                Wall { normal: [SQRT3 / 2.0, -0.5], offset: 0.0 },
                Wall { normal: [-SQRT3 / 2.0, -0.5], offset: -SQRT3 / 2.0 },
            ],
        }
    }

    /// Radius of the circular wall (centred on the origin), if any.
    pub fn circle_radius(&self) -> Option<f64> {
        match self {
            Container::Circle => Some(1.0),
            _ => None,
        }
    }

    /// Radius of the largest disk the container holds (infinite for a torus).
    pub fn inradius(&self) -> f64 {
        match *self {
            Container::Torus { .. } | Container::Hexagon => f64::INFINITY,
            Container::Strip { aspect } => aspect / 2.0,
            Container::Square => 0.5,
            Container::Circle => 1.0,
            Container::Triangle => SQRT3 / 6.0,
        }
    }

    /// Whether the point lies inside the container, at least `margin` from
    /// every hard wall (periodic containers contain every point).
    pub fn contains(&self, p: [f64; 2], margin: f64) -> bool {
        let walls_ok =
            self.walls().iter().all(|w| w.normal[0] * p[0] + w.normal[1] * p[1] - w.offset >= margin);
        let circle_ok =
            self.circle_radius().is_none_or(|rc| (p[0] * p[0] + p[1] * p[1]).sqrt() <= rc - margin);
        walls_ok && circle_ok
    }

    /// A point of the container, `(u, v)` uniform in `[0,1)²` mapped onto
    /// the frame; `None` when it falls outside a hard wall (reject and draw
    /// again).
    pub fn sample(&self, u: f64, v: f64) -> Option<[f64; 2]> {
        let f = self.frame();
        let p = [
            f.origin[0] + u * f.basis[0][0] + v * f.basis[1][0],
            f.origin[1] + u * f.basis[0][1] + v * f.basis[1][1],
        ];
        self.contains(p, 0.0).then_some(p)
    }

    /// The same periodic point moved into the hexagon centred on the origin
    /// (for pictures); other containers return the point unchanged.
    pub fn canonical(&self, p: [f64; 2]) -> [f64; 2] {
        match self {
            Container::Hexagon => self.frame().min_image(p),
            _ => p,
        }
    }
}

impl fmt::Display for Container {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Container::Torus { aspect } | Container::Strip { aspect } => {
                write!(f, "{} (aspect {aspect})", self.name())
            }
            _ => f.write_str(self.name()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_area_matches_container_area_for_periodic_cells() {
        for c in [Container::Torus { aspect: 0.7 }, Container::Strip { aspect: 0.3 }, Container::Hexagon] {
            assert!((c.frame().det() - c.area()).abs() < 1e-14, "{c}");
        }
    }

    #[test]
    fn triangle_walls_pass_through_the_vertices() {
        let v = [[0.0, 0.0], [1.0, 0.0], [0.5, SQRT3 / 2.0]];
        let walls = Container::Triangle.walls();
        for w in &walls {
            let on = v.iter().filter(|p| (w.normal[0] * p[0] + w.normal[1] * p[1] - w.offset).abs() < 1e-15);
            assert_eq!(on.count(), 2);
        }
        assert!(Container::Triangle.contains([0.5, 0.2], 0.0));
        assert!(!Container::Triangle.contains([0.1, 0.5], 0.0));
    }

    #[test]
    fn hexagon_min_image_lands_in_the_hexagon() {
        let c = Container::Hexagon;
        let f = c.frame();
        for k in 0..50 {
            let p = [0.37 * k as f64 - 4.0, 0.11 * k as f64 * k as f64 - 3.0];
            let q = c.canonical(p);
            // inside the hexagon of unit side with vertical sides: |x| ≤ √3/2 and
            // the other two pairs of sides likewise
            for ang in [0.0_f64, PI / 3.0, 2.0 * PI / 3.0] {
                let d = q[0] * ang.cos() + q[1] * ang.sin();
                assert!(d.abs() <= SQRT3 / 2.0 + 1e-12, "{p:?} -> {q:?}");
            }
            // and it is the same point modulo the lattice
            let w1 = f.wrap(p);
            let w2 = f.wrap(q);
            assert!((w1[0] - w2[0]).abs() < 1e-9 && (w1[1] - w2[1]).abs() < 1e-9);
        }
    }
}
