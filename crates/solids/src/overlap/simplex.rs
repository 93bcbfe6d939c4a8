//! The point of a simplex (1 to 4 points) closest to the origin, and the
//! smallest sub-simplex that holds it (Ericson, Real-Time Collision
//! Detection, 2005, §5.1.5 and §5.1.6).

use crate::Vec3;

/// Up to four points of the Minkowski difference.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Simplex {
    pub points: [Vec3; 4],
    pub len: usize,
}

impl Simplex {
    /// The simplex of one point.
    pub fn new(p: Vec3) -> Self {
        Simplex { points: [p; 4], len: 1 }
    }

    /// Adds a point (the simplex has fewer than four).
    pub fn push(&mut self, p: Vec3) {
        self.points[self.len] = p;
        self.len += 1;
    }

    /// Reduces the simplex to the face nearest the origin and returns the
    /// nearest point; `None` when a tetrahedron holds the origin.
    pub fn reduce(&mut self) -> Option<Vec3> {
        let p = self.points;
        match self.len {
            1 => Some(p[0]),
            2 => Some(self.segment(p[0], p[1])),
            3 => Some(self.triangle(p[0], p[1], p[2])),
            _ => self.tetrahedron(),
        }
    }

    fn set(&mut self, points: &[Vec3]) {
        self.len = points.len();
        self.points[..points.len()].copy_from_slice(points);
    }

    fn segment(&mut self, a: Vec3, b: Vec3) -> Vec3 {
        let ab = b - a;
        let t = -a.dot(&ab);
        if t <= 0.0 {
            self.set(&[a]);
            return a;
        }
        let length = ab.norm_squared();
        if t >= length {
            self.set(&[b]);
            return b;
        }
        self.set(&[a, b]);
        a + ab * (t / length)
    }

    fn triangle(&mut self, a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
        let (ab, ac) = (b - a, c - a);
        let (d1, d2) = (-ab.dot(&a), -ac.dot(&a));
        if d1 <= 0.0 && d2 <= 0.0 {
            self.set(&[a]);
            return a;
        }
        let (d3, d4) = (-ab.dot(&b), -ac.dot(&b));
        if d3 >= 0.0 && d4 <= d3 {
            self.set(&[b]);
            return b;
        }
        let vc = d1 * d4 - d3 * d2;
        if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
            self.set(&[a, b]);
            return a + ab * (d1 / (d1 - d3));
        }
        let (d5, d6) = (-ab.dot(&c), -ac.dot(&c));
        if d6 >= 0.0 && d5 <= d6 {
            self.set(&[c]);
            return c;
        }
        let vb = d5 * d2 - d1 * d6;
        if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
            self.set(&[a, c]);
            return a + ac * (d2 / (d2 - d6));
        }
        let va = d3 * d6 - d5 * d4;
        if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
            self.set(&[b, c]);
            return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
        }
        let denominator = 1.0 / (va + vb + vc);
        self.set(&[a, b, c]);
        a + ab * (vb * denominator) + ac * (vc * denominator)
    }

    fn tetrahedron(&mut self) -> Option<Vec3> {
        let p = self.points;
        let faces = [[0, 1, 2, 3], [0, 2, 3, 1], [0, 3, 1, 2], [1, 3, 2, 0]];
        let mut best: Option<(f64, Vec3, Simplex)> = None;
        for [i, j, k, opposite] in faces {
            let normal = (p[j] - p[i]).cross(&(p[k] - p[i]));
            let origin_side = -normal.dot(&p[i]);
            let other_side = normal.dot(&(p[opposite] - p[i]));
            if origin_side * other_side < 0.0 {
                let mut face = Simplex::new(p[i]);
                face.set(&[p[i], p[j], p[k]]);
                let q = face.triangle(p[i], p[j], p[k]);
                let distance = q.norm_squared();
                if best.as_ref().is_none_or(|(d, _, _)| distance < *d) {
                    best = Some((distance, q, face));
                }
            }
        }
        let (_, q, face) = best?;
        *self = face;
        Some(q)
    }

    /// The smallest distance from the origin to a face plane of the
    /// tetrahedron (which holds the origin).
    pub fn inner_margin(&self) -> f64 {
        let p = self.points;
        let faces = [[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]];
        faces
            .iter()
            .map(|&[i, j, k]| {
                let normal = (p[j] - p[i]).cross(&(p[k] - p[i]));
                let length = normal.norm();
                if length == 0.0 { 0.0 } else { normal.dot(&p[i]).abs() / length }
            })
            .fold(f64::INFINITY, f64::min)
    }
}
