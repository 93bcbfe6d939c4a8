//! φ(X) along a family of bodies on one lattice: the densest packing at
//! one aspect ratio, the local extrema of a sampled curve, and their
//! refinement by golden-section search.

use crate::body::{Body2, Ellipse, Rectangle, ShapeBody};
use crate::error::LatticeError;
use crate::lattice::{Lattice2, Lattice3, LatticeKind};
use crate::plane::plane_packing;
use crate::spheroid::spheroid_packing;

/// The body a curve packs: an ellipse or rectangle of aspect ratio X, a
/// spheroid of aspect ratio X, or a fixed shape (X is then unused).
#[derive(Clone, Debug)]
pub enum CurveBody {
    /// Ellipse with semi-axes X and 1.
    Ellipse,
    /// Rectangle with sides X and 1.
    Rectangle,
    /// Spheroid with symmetry semi-axis X and the others 1.
    Spheroid,
    /// A convex, centrally symmetric shape.
    Shape(Box<ShapeBody>),
}

impl CurveBody {
    /// 2 for the plane bodies, 3 for the spheroid.
    pub fn dim(&self) -> usize {
        if matches!(self, CurveBody::Spheroid) { 3 } else { 2 }
    }

    /// Whether the body depends on the aspect ratio.
    pub fn has_aspect(&self) -> bool {
        !matches!(self, CurveBody::Shape(_))
    }
}

/// A plane or a space lattice.
#[derive(Clone, Debug)]
pub enum AnyLattice {
    /// Square or hexagonal.
    Plane(Lattice2),
    /// Simple, body-centred or face-centred cubic.
    Space(Lattice3),
}

impl AnyLattice {
    /// The lattice of a kind.
    pub fn of_kind(kind: LatticeKind) -> AnyLattice {
        match kind {
            LatticeKind::Square => AnyLattice::Plane(Lattice2::square()),
            LatticeKind::Hexagonal => AnyLattice::Plane(Lattice2::hexagonal()),
            LatticeKind::SimpleCubic => AnyLattice::Space(Lattice3::simple_cubic()),
            LatticeKind::BodyCentredCubic => AnyLattice::Space(Lattice3::body_centred_cubic()),
            LatticeKind::FaceCentredCubic => AnyLattice::Space(Lattice3::face_centred_cubic()),
        }
    }
}

/// The optimal orientation of the body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Orientation {
    /// Angle ω of the body's long (x) axis to the lattice x axis, radians in [0, π).
    Angle(f64),
    /// Unit vector along the spheroid's symmetry axis.
    Axis([f64; 3]),
}

/// The densest packing at one aspect ratio.
#[derive(Clone, Debug)]
pub struct CurvePoint {
    /// Aspect ratio X.
    pub aspect: f64,
    /// Packing fraction.
    pub phi: f64,
    /// Largest scale of the body that the lattice admits.
    pub scale: f64,
    /// The optimal orientation.
    pub orientation: Orientation,
    /// Lattice vectors of the contacts (2 or 3 coordinates each).
    pub contacts: Vec<Vec<f64>>,
}

impl CurvePoint {
    /// The orientation as one number for plots and tables: ω in degrees,
    /// or the polar angle of the axis from the lattice z axis in degrees.
    pub fn orientation_deg(&self) -> f64 {
        match self.orientation {
            Orientation::Angle(w) => w.to_degrees(),
            Orientation::Axis(a) => a[2].clamp(-1.0, 1.0).acos().to_degrees(),
        }
    }
}

/// The densest packing of `body` at aspect ratio `x` on `lattice`.
pub fn curve_point(body: &CurveBody, lattice: &AnyLattice, x: f64) -> Result<CurvePoint, LatticeError> {
    fn plane<B: Body2>(b: &B, l: &Lattice2, x: f64) -> CurvePoint {
        let p = plane_packing(b, l);
        CurvePoint {
            aspect: x,
            phi: p.phi,
            scale: p.scale,
            orientation: Orientation::Angle(p.omega),
            contacts: p.contacts.iter().map(|v| vec![v.x + 0.0, v.y + 0.0]).collect(),
        }
    }
    Ok(match (body, lattice) {
        (CurveBody::Ellipse, AnyLattice::Plane(l)) => plane(&Ellipse::with_aspect(x)?, l, x),
        (CurveBody::Rectangle, AnyLattice::Plane(l)) => plane(&Rectangle::with_aspect(x)?, l, x),
        (CurveBody::Shape(b), AnyLattice::Plane(l)) => plane(b.as_ref(), l, x),
        (CurveBody::Spheroid, AnyLattice::Space(l)) => {
            let p = spheroid_packing(x, l);
            CurvePoint {
                aspect: x,
                phi: p.phi,
                scale: p.scale,
                orientation: Orientation::Axis([p.axis.x, p.axis.y, p.axis.z]),
                contacts: p.contacts.iter().map(|v| vec![v.x + 0.0, v.y + 0.0, v.z + 0.0]).collect(),
            }
        }
        (body, AnyLattice::Plane(_)) => {
            return Err(LatticeError::DimensionMismatch {
                body: body.dim(),
                lattice: "plane",
                lattice_dim: 2,
            });
        }
        (body, AnyLattice::Space(_)) => {
            return Err(LatticeError::DimensionMismatch {
                body: body.dim(),
                lattice: "space",
                lattice_dim: 3,
            });
        }
    })
}

/// The local extrema of a sampled curve `phis` at `xs`, each as `(is_max,
/// lo, hi)`: the interval between its neighbours, to refine.
pub fn extremum_brackets(xs: &[f64], phis: &[f64]) -> Vec<(bool, f64, f64)> {
    let mut brackets = Vec::new();
    for i in 1..phis.len().saturating_sub(1) {
        let (a, b, c) = (phis[i - 1], phis[i], phis[i + 1]);
        if b > a && b >= c {
            brackets.push((true, xs[i - 1], xs[i + 1]));
        } else if b < a && b <= c {
            brackets.push((false, xs[i - 1], xs[i + 1]));
        }
    }
    brackets
}

/// Golden-section search for the maximum (`is_max`) or minimum of φ in
/// `[lo, hi]`, in log X when `log`.
pub fn refine_extremum(
    body: &CurveBody,
    lattice: &AnyLattice,
    lo: f64,
    hi: f64,
    is_max: bool,
    log: bool,
) -> Result<CurvePoint, LatticeError> {
    let (to, from) =
        (move |x: f64| if log { x.ln() } else { x }, move |y: f64| if log { y.exp() } else { y });
    let score = |p: &CurvePoint| if is_max { p.phi } else { -p.phi };
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (to(lo), to(hi));
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let mut pc = curve_point(body, lattice, from(c))?;
    let mut pd = curve_point(body, lattice, from(d))?;
    for _ in 0..60 {
        if (b - a).abs() <= 1e-9 * (1.0 + a.abs()) {
            break;
        }
        if score(&pc) >= score(&pd) {
            b = d;
            d = c;
            pd = pc;
            c = b - g * (b - a);
            pc = curve_point(body, lattice, from(c))?;
        } else {
            a = c;
            c = d;
            pc = pd;
            d = a + g * (b - a);
            pd = curve_point(body, lattice, from(d))?;
        }
    }
    Ok(if score(&pc) >= score(&pd) { pc } else { pd })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ellipse_curve_has_its_known_points_and_a_refined_maximum() {
        let square = AnyLattice::of_kind(LatticeKind::Square);
        // A disk on the square lattice: π/4.
        let disk = curve_point(&CurveBody::Ellipse, &square, 1.0).unwrap();
        assert!((disk.phi - std::f64::consts::FRAC_PI_4).abs() < 1e-9, "{}", disk.phi);
        // Ellipses on the square lattice reach the hexagonal density π/√12 at
        // a maximum between X = 1.5 and 2.
        let xs: Vec<f64> = (0..11).map(|i| 1.0 + 0.1 * i as f64).collect();
        let phis: Vec<f64> =
            xs.iter().map(|&x| curve_point(&CurveBody::Ellipse, &square, x).unwrap().phi).collect();
        let maxima: Vec<_> = extremum_brackets(&xs, &phis).into_iter().filter(|b| b.0).collect();
        assert_eq!(maxima.len(), 1, "{phis:?}");
        let (_, lo, hi) = maxima[0];
        let top = refine_extremum(&CurveBody::Ellipse, &square, lo, hi, true, false).unwrap();
        assert!((top.phi - std::f64::consts::PI / 12f64.sqrt()).abs() < 1e-9, "{}", top.phi);
        assert!((top.aspect - 3f64.sqrt()).abs() < 1e-6, "{}", top.aspect);
        // A plane body on a space lattice is refused.
        let sc = AnyLattice::of_kind(LatticeKind::SimpleCubic);
        assert!(matches!(
            curve_point(&CurveBody::Ellipse, &sc, 2.0),
            Err(LatticeError::DimensionMismatch { .. })
        ));
    }
}
