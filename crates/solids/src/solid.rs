//! The solids: one enum over the five kinds of convex body, each a plain
//! struct with a validating constructor, its closed-form properties and its
//! support function (the farthest point in a direction), on which the
//! general overlap solver runs.

use crate::Vec3;
use crate::error::SolidError;
use crate::polyhedron::Polyhedron;

/// A convex hard body, centroid at the origin.
#[derive(Clone, Debug, PartialEq)]
pub enum Solid {
    /// A convex polyhedron.
    Polyhedron(Polyhedron),
    /// A ball.
    Sphere(Sphere),
    /// A cylinder with hemispherical caps, axis along z.
    Spherocylinder(Spherocylinder),
    /// An ellipsoid with semi-axes along x, y, z.
    Ellipsoid(Ellipsoid),
    /// |x|^2p + |y|^2p + |z|^2p ≤ 1.
    Superball(Superball),
}

/// A ball of the given radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// The radius.
    pub radius: f64,
}

/// The points within `radius` of the segment from (0, 0, −half_length) to
/// (0, 0, half_length).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spherocylinder {
    /// The radius of the caps and the cylinder.
    pub radius: f64,
    /// Half the length of the cylinder (of the axis segment).
    pub half_length: f64,
}

/// The ellipsoid (x/a)² + (y/b)² + (z/c)² ≤ 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ellipsoid {
    /// The semi-axes a, b, c along x, y, z.
    pub semi_axes: Vec3,
}

/// The superball |x|^2p + |y|^2p + |z|^2p ≤ 1 (p = 1/2 the octahedron,
/// p = 1 the unit ball, p → ∞ the cube of edge 2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Superball {
    /// The exponent p ≥ 1/2.
    pub p: f64,
}

impl Sphere {
    /// A ball; the radius must be positive and finite.
    pub fn new(radius: f64) -> Result<Self, SolidError> {
        positive("radius", radius)?;
        Ok(Sphere { radius })
    }
}

impl Spherocylinder {
    /// The spherocylinder of unit radius whose cylinder length is
    /// 2·aspect (aspect = length / diameter); aspect 0 is the unit ball.
    pub fn new(aspect: f64) -> Result<Self, SolidError> {
        if !(aspect.is_finite() && aspect >= 0.0) {
            return Err(SolidError::Aspect(aspect));
        }
        Ok(Spherocylinder { radius: 1.0, half_length: aspect })
    }

    /// The point of the axis at height `t`, clamped to the segment.
    #[inline]
    pub(crate) fn axis_point(&self, t: f64) -> Vec3 {
        Vec3::new(0.0, 0.0, t.clamp(-self.half_length, self.half_length))
    }
}

impl Ellipsoid {
    /// The ellipsoid with semi-axes a, b, c, each positive and finite.
    pub fn new(a: f64, b: f64, c: f64) -> Result<Self, SolidError> {
        positive("a", a)?;
        positive("b", b)?;
        positive("c", c)?;
        Ok(Ellipsoid { semi_axes: Vec3::new(a, b, c) })
    }
}

impl Superball {
    /// The superball of exponent p, finite and at least 1/2 (below 1/2 it
    /// is not convex).
    pub fn new(p: f64) -> Result<Self, SolidError> {
        if !(p.is_finite() && p >= 0.5) {
            return Err(SolidError::SuperballExponent(p));
        }
        Ok(Superball { p })
    }

    /// 3^(1/2 − 1/2p): the distance of the corner (t, t, t) on the surface.
    fn corner_radius(&self) -> f64 {
        3f64.powf(0.5 - 0.5 / self.p)
    }
}

fn positive(field: &'static str, value: f64) -> Result<(), SolidError> {
    if value.is_finite() && value > 0.0 { Ok(()) } else { Err(SolidError::NotPositive { field, value }) }
}

impl Solid {
    /// The enclosed volume, in closed form.
    pub fn volume(&self) -> f64 {
        use std::f64::consts::PI;
        match self {
            Solid::Polyhedron(p) => p.volume(),
            Solid::Sphere(s) => 4.0 / 3.0 * PI * s.radius.powi(3),
            Solid::Spherocylinder(s) => PI * s.radius.powi(2) * (4.0 / 3.0 * s.radius + 2.0 * s.half_length),
            Solid::Ellipsoid(e) => 4.0 / 3.0 * PI * e.semi_axes.product(),
            Solid::Superball(s) => {
                // 8 Γ(1 + 1/2p)³ / Γ(1 + 3/2p), through log-Gamma for large 1/p.
                let g = |x: f64| libm::lgamma(x);
                let k = 0.5 / s.p;
                8.0 * (3.0 * g(1.0 + k) - g(1.0 + 3.0 * k)).exp()
            }
        }
    }

    /// The surface area in closed form, where this crate has one: for
    /// ellipsoids 4π·abc·R_G(a⁻², b⁻², c⁻²) (DLMF 19.33.1) with Carlson's
    /// R_G to full precision; `None` for superballs, whose area is an
    /// integral with no closed form this crate evaluates (polygonising it
    /// would not be exact).
    pub fn surface_area(&self) -> Option<f64> {
        use std::f64::consts::PI;
        match self {
            Solid::Polyhedron(p) => Some(p.surface_area()),
            Solid::Sphere(s) => Some(4.0 * PI * s.radius.powi(2)),
            Solid::Spherocylinder(s) => {
                Some(4.0 * PI * s.radius.powi(2) + 4.0 * PI * s.radius * s.half_length)
            }
            Solid::Ellipsoid(e) => {
                let [a, b, c] = [e.semi_axes.x, e.semi_axes.y, e.semi_axes.z];
                Some(4.0 * PI * a * b * c * crate::carlson::rg(a.powi(-2), b.powi(-2), c.powi(-2)))
            }
            Solid::Superball(_) => None,
        }
    }

    /// The largest distance of a surface point from the centroid.
    pub fn circumradius(&self) -> f64 {
        match self {
            Solid::Polyhedron(p) => p.circumradius(),
            Solid::Sphere(s) => s.radius,
            Solid::Spherocylinder(s) => s.radius + s.half_length,
            Solid::Ellipsoid(e) => e.semi_axes.max(),
            Solid::Superball(s) => s.corner_radius().max(1.0),
        }
    }

    /// The radius of the largest ball about the centroid inside the solid.
    pub fn inradius(&self) -> f64 {
        match self {
            Solid::Polyhedron(p) => p.inradius(),
            Solid::Sphere(s) => s.radius,
            Solid::Spherocylinder(s) => s.radius,
            Solid::Ellipsoid(e) => e.semi_axes.min(),
            Solid::Superball(s) => s.corner_radius().min(1.0),
        }
    }

    /// Whether −x is in the solid for every x in it.
    pub fn is_centrally_symmetric(&self) -> bool {
        match self {
            Solid::Polyhedron(p) => p.is_centrally_symmetric(),
            _ => true,
        }
    }

    /// A point of the solid farthest along `n` (body frame; `n` need not be
    /// a unit vector, but must not be zero).
    #[inline]
    pub fn support_point(&self, n: &Vec3) -> Vec3 {
        match self {
            Solid::Polyhedron(p) => p.support_point(n),
            Solid::Sphere(s) => n * (s.radius / n.norm()),
            Solid::Spherocylinder(s) => {
                let end = if n.z >= 0.0 { s.half_length } else { -s.half_length };
                s.axis_point(end) + n * (s.radius / n.norm())
            }
            Solid::Ellipsoid(e) => {
                let scaled = e.semi_axes.component_mul(&e.semi_axes).component_mul(n);
                scaled / n.dot(&scaled).sqrt()
            }
            Solid::Superball(s) => superball_support(s.p, n),
        }
    }
}

/// The support point of the superball of exponent p: with the dual exponent
/// q = 2p/(2p − 1), x_i = sign(n_i) (|n_i| / ‖n‖_q)^(q−1). Computed on n
/// scaled by its largest component, so that large q neither overflows nor
/// underflows to a wrong point; p = 1/2 (q = ∞) is the octahedron's vertex.
fn superball_support(p: f64, n: &Vec3) -> Vec3 {
    let m = n.amax();
    let u = n / m;
    if p == 0.5 {
        let k = u.iamax();
        let mut x = Vec3::zeros();
        x[k] = u[k].signum();
        return x;
    }
    let q = 2.0 * p / (2.0 * p - 1.0);
    let powers = u.map(|c| c.abs().powf(q));
    let norm = powers.sum().powf(1.0 / q);
    u.map(|c| c.signum() * (c.abs() / norm).powf(q - 1.0))
}
