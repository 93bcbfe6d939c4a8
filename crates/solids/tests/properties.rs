//! Exact properties of the named solids and the smooth bodies against
//! closed forms written here independently (in terms of the edge length),
//! V/E/F counts, equal edges, and the superball volume against quadrature.

use densest_solids::{Archimedean, Ellipsoid, Platonic, Polyhedron, Solid, Superball, families};

const PHI: f64 = 1.618_033_988_749_895;

/// (V, E, F, volume / a³, area / a², circumradius / a) of a solid of edge a.
struct Closed {
    counts: [usize; 3],
    volume: f64,
    area: f64,
    circumradius: f64,
}

fn closed(counts: [usize; 3], volume: f64, area: f64, circumradius: f64) -> Closed {
    Closed { counts, volume, area, circumradius }
}

fn tribonacci() -> f64 {
    // Newton on t³ − t² − t − 1 from 2.
    let mut t: f64 = 2.0;
    for _ in 0..60 {
        t -= (t * t * t - t * t - t - 1.0) / (3.0 * t * t - 2.0 * t - 1.0);
    }
    t
}

/// ξ, the real root of ξ³ − 2ξ = φ (the snub dodecahedron's constant).
fn xi() -> f64 {
    let mut x: f64 = 1.7;
    for _ in 0..60 {
        x -= (x * x * x - 2.0 * x - PHI) / (3.0 * x * x - 2.0);
    }
    x
}

fn platonic_closed(s: Platonic) -> Closed {
    let (r2, r3, r5) = (2f64.sqrt(), 3f64.sqrt(), 5f64.sqrt());
    match s {
        Platonic::Tetrahedron => closed([4, 6, 4], 1.0 / (6.0 * r2), r3, 6f64.sqrt() / 4.0),
        Platonic::Cube => closed([8, 12, 6], 1.0, 6.0, r3 / 2.0),
        Platonic::Octahedron => closed([6, 12, 8], r2 / 3.0, 2.0 * r3, 1.0 / r2),
        Platonic::Dodecahedron => closed(
            [20, 30, 12],
            (15.0 + 7.0 * r5) / 4.0,
            3.0 * (25.0 + 10.0 * r5).sqrt(),
            r3 * (1.0 + r5) / 4.0,
        ),
        Platonic::Icosahedron => {
            closed([12, 30, 20], 5.0 * (3.0 + r5) / 12.0, 5.0 * r3, (10.0 + 2.0 * r5).sqrt() / 4.0)
        }
    }
}

fn archimedean_closed(s: Archimedean) -> Closed {
    let (r2, r3, r5) = (2f64.sqrt(), 3f64.sqrt(), 5f64.sqrt());
    let pentagon = (25.0 + 10.0 * r5).sqrt(); // 4 × the area of a unit pentagon
    match s {
        Archimedean::TruncatedTetrahedron => {
            closed([12, 18, 8], 23.0 * r2 / 12.0, 7.0 * r3, 22f64.sqrt() / 4.0)
        }
        Archimedean::Cuboctahedron => closed([12, 24, 14], 5.0 * r2 / 3.0, 6.0 + 2.0 * r3, 1.0),
        Archimedean::TruncatedCube => closed(
            [24, 36, 14],
            (21.0 + 14.0 * r2) / 3.0,
            2.0 * (6.0 + 6.0 * r2 + r3),
            (7.0 + 4.0 * r2).sqrt() / 2.0,
        ),
        Archimedean::TruncatedOctahedron => {
            closed([24, 36, 14], 8.0 * r2, 6.0 + 12.0 * r3, 10f64.sqrt() / 2.0)
        }
        Archimedean::Rhombicuboctahedron => {
            closed([24, 48, 26], (12.0 + 10.0 * r2) / 3.0, 18.0 + 2.0 * r3, (5.0 + 2.0 * r2).sqrt() / 2.0)
        }
        Archimedean::TruncatedCuboctahedron => {
            closed([48, 72, 26], 22.0 + 14.0 * r2, 12.0 * (2.0 + r2 + r3), (13.0 + 6.0 * r2).sqrt() / 2.0)
        }
        Archimedean::SnubCube => {
            let t = tribonacci();
            closed(
                [24, 60, 38],
                (3.0 * (t - 1.0).sqrt() + 4.0 * (t + 1.0).sqrt()) / (3.0 * (2.0 - t).sqrt()),
                6.0 + 8.0 * r3,
                ((3.0 - t) / (2.0 - t)).sqrt() / 2.0,
            )
        }
        Archimedean::Icosidodecahedron => {
            closed([30, 60, 32], (45.0 + 17.0 * r5) / 6.0, 5.0 * r3 + 3.0 * pentagon, PHI)
        }
        Archimedean::TruncatedDodecahedron => closed(
            [60, 90, 32],
            5.0 * (99.0 + 47.0 * r5) / 12.0,
            5.0 * (r3 + 6.0 * (5.0 + 2.0 * r5).sqrt()),
            (74.0 + 30.0 * r5).sqrt() / 4.0,
        ),
        Archimedean::TruncatedIcosahedron => closed(
            [60, 90, 32],
            (125.0 + 43.0 * r5) / 4.0,
            30.0 * r3 + 3.0 * pentagon,
            (58.0 + 18.0 * r5).sqrt() / 4.0,
        ),
        Archimedean::Rhombicosidodecahedron => closed(
            [60, 120, 62],
            (60.0 + 29.0 * r5) / 3.0,
            30.0 + 5.0 * r3 + 3.0 * pentagon,
            (11.0 + 4.0 * r5).sqrt() / 2.0,
        ),
        Archimedean::TruncatedIcosidodecahedron => closed(
            [120, 180, 62],
            95.0 + 50.0 * r5,
            30.0 * (1.0 + r3 + (5.0 + 2.0 * r5).sqrt()),
            (31.0 + 12.0 * r5).sqrt() / 2.0,
        ),
        Archimedean::SnubDodecahedron => {
            let x = xi();
            let x2 = x * x;
            closed(
                [60, 150, 92],
                (12.0 * x2 * (3.0 * PHI + 1.0) - x * (36.0 * PHI + 7.0) - (53.0 * PHI + 6.0))
                    / (6.0 * (3.0 - x2).sqrt().powi(3)),
                20.0 * r3 + 3.0 * pentagon,
                ((4.0 - x2) / (3.0 - x2)).sqrt() / 2.0,
            )
        }
    }
}

/// Checks counts, unit circumradius, equal edges, and volume and area at
/// `tolerance` relative.
fn check(name: &str, p: &Polyhedron, c: &Closed, tolerance: f64) {
    let counts = [p.vertices().len(), p.edges().len(), p.faces().len()];
    assert_eq!(counts, c.counts, "{name}: V, E, F");
    assert!((p.circumradius() - 1.0).abs() < 1e-15, "{name}: circumradius {}", p.circumradius());
    let lengths: Vec<f64> =
        p.edges().iter().map(|[u, v]| (p.vertices()[*u] - p.vertices()[*v]).norm()).collect();
    let edge = 1.0 / c.circumradius;
    for l in &lengths {
        assert!((l - edge).abs() < 1e-14, "{name}: edge {l} against {edge}");
    }
    let volume = c.volume * edge.powi(3);
    let area = c.area * edge.powi(2);
    let rel = |x: f64, y: f64| (x - y).abs() / y;
    assert!(rel(p.volume(), volume) < tolerance, "{name}: volume {} against {volume}", p.volume());
    assert!(rel(p.surface_area(), area) < tolerance, "{name}: area {} against {area}", p.surface_area());
}

#[test]
fn platonic_solids_match_their_closed_forms() {
    for s in Platonic::ALL {
        check(s.name(), &s.polyhedron(), &platonic_closed(s), 1e-14);
    }
}

#[test]
fn archimedean_solids_match_their_closed_forms() {
    for s in Archimedean::ALL {
        check(s.name(), &s.polyhedron(), &archimedean_closed(s), 1e-14);
    }
}

#[test]
fn names_round_trip_and_unknown_names_are_refused() {
    for s in Platonic::ALL {
        assert_eq!(Platonic::from_name(s.name()), Ok(s));
    }
    for s in Archimedean::ALL {
        assert_eq!(Archimedean::from_name(s.name()), Ok(s));
    }
    let e = Platonic::from_name("cubeoctahedron").unwrap_err().to_string();
    assert!(e.starts_with("solid:") && e.contains("cubeoctahedron"), "{e}");
}

#[test]
fn central_symmetry_and_inradius() {
    assert!(!Platonic::Tetrahedron.polyhedron().is_centrally_symmetric());
    assert!(!Archimedean::TruncatedTetrahedron.polyhedron().is_centrally_symmetric());
    assert!(!Archimedean::SnubCube.polyhedron().is_centrally_symmetric());
    assert!(Platonic::Cube.polyhedron().is_centrally_symmetric());
    assert!(Archimedean::TruncatedIcosahedron.polyhedron().is_centrally_symmetric());
    // Unit circumradius: the tetrahedron's inradius is 1/3, the cube's 1/√3.
    assert!((Platonic::Tetrahedron.polyhedron().inradius() - 1.0 / 3.0).abs() < 1e-15);
    assert!((Platonic::Cube.polyhedron().inradius() - 1.0 / 3f64.sqrt()).abs() < 1e-15);
}

/// Whether two vertex sets are equal up to a uniform scale (after both are
/// scaled to unit circumradius), as sets.
fn same_vertices(p: &Polyhedron, q: &Polyhedron) -> bool {
    p.vertices().len() == q.vertices().len()
        && p.vertices().iter().all(|v| q.vertices().iter().any(|w| (v - w).norm() < 1e-12))
}

#[test]
fn truncated_tetrahedron_family_ends_and_middle() {
    let t = |x: f64| families::truncated_tetrahedron(x).unwrap();
    assert!(same_vertices(&t(0.0), &Platonic::Tetrahedron.polyhedron()));
    assert!(same_vertices(&t(1.0 / 3.0), &Archimedean::TruncatedTetrahedron.polyhedron()));
    // t = 1/2: the octahedron, turned (its vertices are the tetrahedron's
    // edge midpoints, along the axes).
    let half = t(0.5);
    assert_eq!([half.vertices().len(), half.faces().len()], [6, 8]);
    assert!(same_vertices(&half, &Platonic::Octahedron.polyhedron()));
    let quarter = t(0.25);
    assert_eq!([quarter.vertices().len(), quarter.edges().len(), quarter.faces().len()], [12, 18, 8]);
    for bad in [-0.1, 0.51, f64::NAN] {
        let e = families::truncated_tetrahedron(bad).unwrap_err().to_string();
        assert!(e.starts_with("t:"), "{e}");
    }
}

/// ∫₀¹ f by tanh-sinh quadrature (exact to ~1e-15 for the endpoint
/// singularities of the superball integrands).
fn tanh_sinh(f: impl Fn(f64) -> f64) -> f64 {
    use std::f64::consts::FRAC_PI_2;
    let h = 1.0 / 64.0;
    let mut sum = 0.0;
    for k in -400..=400 {
        let t = k as f64 * h;
        let u = FRAC_PI_2 * t.sinh();
        let weight = FRAC_PI_2 * t.cosh() / u.cosh().powi(2);
        // x = (1 + tanh u)/2, with 1 − x computed without cancellation.
        let x = 1.0 / (1.0 + (-2.0 * u).exp());
        let one_minus = 1.0 / (1.0 + (2.0 * u).exp());
        if x > 0.0 && one_minus > 0.0 && weight > 0.0 {
            sum += 0.5 * weight * f(x.min(1.0 - one_minus).max(x));
        }
    }
    sum * h
}

#[test]
fn superball_volume_matches_quadrature() {
    // V/8 = ∫₀¹(1 − u^2p)^(1/2p) du · ∫₀¹(1 − x^2p)^(1/p) dx, from the
    // substitution y = u·(1 − x^2p)^(1/2p) in the octant integral.
    for p in [0.5, 0.7, 1.0, 1.5, 2.3, 4.0, 10.0] {
        let q = 2.0 * p;
        let inner = tanh_sinh(|u: f64| (1.0 - u.powf(q)).max(0.0).powf(1.0 / q));
        let outer = tanh_sinh(|x: f64| (1.0 - x.powf(q)).max(0.0).powf(2.0 / q));
        let numerical = 8.0 * inner * outer;
        let exact = Solid::Superball(Superball::new(p).unwrap()).volume();
        assert!((exact - numerical).abs() < 1e-10 * exact, "p = {p}: {exact} against {numerical}");
    }
    // p = 1 is the unit ball, p = 1/2 the octahedron |x|+|y|+|z| ≤ 1.
    let ball = Solid::Superball(Superball::new(1.0).unwrap()).volume();
    assert!((ball - 4.0 / 3.0 * std::f64::consts::PI).abs() < 1e-14);
    let octahedron = Solid::Superball(Superball::new(0.5).unwrap()).volume();
    assert!((octahedron - 4.0 / 3.0).abs() < 1e-14);
}

/// Ellipsoid areas against independent values: the sphere (4πr²), the
/// prolate and oblate spheroids' closed forms to 1e-14, and a triaxial
/// ellipsoid against a quadrature of the area element (Simpson in
/// u = cos θ, the periodic trapezoid rule in φ) to 1e-10.
#[test]
fn ellipsoid_areas_match_independent_values() {
    use std::f64::consts::PI;
    let rel = |x: f64, y: f64| (x - y).abs() / y;
    let area =
        |a: f64, b: f64, c: f64| Solid::Ellipsoid(Ellipsoid::new(a, b, c).unwrap()).surface_area().unwrap();
    for r in [0.5, 1.0, 3.0] {
        assert!(rel(area(r, r, r), 4.0 * PI * r * r) < 1e-15, "sphere of radius {r}");
    }
    for (a, c) in [(1.0f64, 2.0f64), (0.3, 1.0), (1.0, 10.0)] {
        // Prolate, a = b < c: 2πa²(1 + c/(a e) · asin e), e² = 1 − a²/c².
        let e = (1.0 - (a / c) * (a / c)).sqrt();
        let want = 2.0 * PI * a * a * (1.0 + c / (a * e) * e.asin());
        for got in [area(a, a, c), area(c, a, a), area(a, c, a)] {
            assert!(rel(got, want) < 1e-14, "prolate {a}, {c}: {got} against {want}");
        }
    }
    for (a, c) in [(2.0f64, 1.0f64), (1.0, 0.3), (10.0, 1.0)] {
        // Oblate, a = b > c: 2πa²(1 + (1 − e²)/e · atanh e), e² = 1 − c²/a².
        let e = (1.0 - (c / a) * (c / a)).sqrt();
        let want = 2.0 * PI * a * a * (1.0 + (1.0 - e * e) / e * e.atanh());
        for got in [area(a, a, c), area(c, a, a), area(a, c, a)] {
            assert!(rel(got, want) < 1e-14, "oblate {a}, {c}: {got} against {want}");
        }
    }
    let (a, b, c) = (1.0, 0.5, 2.0);
    let element = |u: f64, phi: f64| {
        let s2 = 1.0 - u * u;
        (b * b * c * c * s2 * phi.cos().powi(2)
            + a * a * c * c * s2 * phi.sin().powi(2)
            + a * a * b * b * u * u)
            .sqrt()
    };
    let (nu, nphi) = (4000, 256);
    let h = 2.0 / nu as f64;
    let mut quadrature = 0.0;
    for j in 0..nphi {
        let phi = 2.0 * PI * j as f64 / nphi as f64;
        let mut simpson = element(-1.0, phi) + element(1.0, phi);
        for i in 1..nu {
            simpson += if i % 2 == 1 { 4.0 } else { 2.0 } * element(-1.0 + i as f64 * h, phi);
        }
        quadrature += simpson * h / 3.0 * 2.0 * PI / nphi as f64;
    }
    assert!(rel(area(a, b, c), quadrature) < 1e-10, "triaxial: {} against {quadrature}", area(a, b, c));
    assert_eq!(Solid::Superball(Superball::new(1.5).unwrap()).surface_area(), None);
}
