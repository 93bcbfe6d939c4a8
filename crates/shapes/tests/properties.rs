//! Exact properties of the families against their closed forms.

use densest_shapes::families::{self, INV_SQRT3, area};
use densest_shapes::{Edge, Shape, Vec2};
use std::f64::consts::PI;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// The boundary as a very fine polygon (20000 points per arc), an
/// independent route to area and centroid that agrees to the polygonisation
/// error only (it catches sign and term mistakes, not rounding).
fn fine_polygon(s: &Shape) -> Vec<Vec2> {
    let mut pts: Vec<Vec2> = Vec::new();
    for e in s.boundary() {
        match e {
            Edge::Segment(g) => pts.push(g.from),
            Edge::Arc(a) => {
                let u = a.from - a.center;
                let start = u.y.atan2(u.x);
                for i in 0..20000 {
                    let t = start + a.sweep * i as f64 / 20000.0;
                    pts.push(a.center + a.radius * Vec2::new(t.cos(), t.sin()));
                }
            }
            Edge::Spike(_) => {}
        }
    }
    pts
}

/// Shoelace area and centroid of a closed polygon.
fn area_and_centroid(pts: &[Vec2]) -> (f64, Vec2) {
    let n = pts.len();
    let (mut a, mut c) = (0.0, Vec2::zeros());
    for i in 0..n {
        let (p, q) = (pts[i], pts[(i + 1) % n]);
        let w = p.x * q.y - q.x * p.y;
        a += 0.5 * w;
        c += w * (p + q) / 6.0;
    }
    (a, c / a)
}

#[test]
fn regular_polygon_areas() {
    for n in 3..=24 {
        let s = families::regular_polygon(n).unwrap();
        assert!(rel(s.area(), area::regular_polygon(n)) < 1e-12, "n={n}");
        assert!((s.circumradius() - 1.0).abs() < 1e-12);
        assert!(rel(s.inradius(), (PI / n as f64).cos()) < 1e-12);
        assert!(rel(s.perimeter(), 2.0 * n as f64 * (PI / n as f64).sin()) < 1e-12);
        assert!(s.is_convex());
        assert_eq!(s.is_centrally_symmetric(), n % 2 == 0, "n={n}");
    }
    assert!(families::regular_polygon(2).is_err());
}

#[test]
fn fat_cross_areas() {
    for i in 1..=1000 {
        let w = i as f64 / 1000.0;
        let s = families::fat_cross(w).unwrap();
        assert!(rel(s.area(), area::fat_cross(w)) < 1e-12, "w={w}");
        assert!(s.is_centrally_symmetric());
        assert_eq!(s.is_convex(), w == 1.0);
    }
    let near_one = families::fat_cross(1.0 - 1e-8).unwrap();
    assert!(rel(near_one.area(), area::fat_cross(1.0 - 1e-8)) < 1e-12);
    // Closer to one, the notches' edges (1e-9) are shorter than the
    // circumradius over MAX_SCALE_SPREAD.
    let e = families::fat_cross(1.0 - 1e-9).unwrap_err();
    assert!(matches!(e, densest_shapes::ShapeError::ScaleSpread { .. }), "{e:?}");
    for bad in [0.0, -0.1, 1.0001, f64::NAN] {
        assert!(families::fat_cross(bad).is_err(), "w={bad}");
    }
}

#[test]
fn curved_triangle_areas_in_all_regimes() {
    let mut ks: Vec<f64> = (-400..=100).map(|i| i as f64 / 100.0).collect();
    ks.extend([INV_SQRT3, -INV_SQRT3, 1e-9, -1e-9, -INV_SQRT3 - 1e-9, -INV_SQRT3 + 1e-9, -1e3, -1e6]);
    for k in ks {
        let s = families::curved_triangle(k).unwrap_or_else(|e| panic!("k={k}: {e}"));
        assert!(
            rel(s.area(), area::curved_triangle(k)) < 1e-12,
            "k={k}: {} vs {}",
            s.area(),
            area::curved_triangle(k)
        );
        assert!(s.centroid_is_origin(), "k={k}");
        assert_eq!(s.is_convex(), k >= 0.0, "k={k}");
        assert!(!s.is_centrally_symmetric() || k == 1.0, "k={k}");
        // All three vertices at distance r0 = 1 (tips of spikes when spiked).
        assert!((s.circumradius() - 1.0).abs() < 1e-12 || k > INV_SQRT3, "k={k}");
    }
    // k = 1 is the unit circle.
    let circle = families::curved_triangle(1.0).unwrap();
    assert!(rel(circle.area(), PI) < 1e-12 && circle.is_centrally_symmetric());
    assert!(families::curved_triangle(1.01).is_err());
}

#[test]
fn concave_k_prime_matches_inradius() {
    for i in 1..=50 {
        let kp = i as f64 / 100.0;
        let k = families::curved_triangle_k_from_k_prime(kp).unwrap();
        let s = families::curved_triangle(k).unwrap();
        // The centroid is the triangle's centre by symmetry, so the inradius is k'·r0.
        assert!((s.inradius() - kp).abs() < 1e-12, "k'={kp}: inradius {}", s.inradius());
    }
}

#[test]
fn moon_areas() {
    let mut ks: Vec<f64> = (-99..=99).map(|i| i as f64 / 100.0).collect();
    ks.extend([1e-9, -1e-9, 0.999999, -0.999999]);
    for k in ks {
        let s = families::moon(k).unwrap();
        // A thin crescent's area is the difference of two O(1) areas, so near
        // k = −1 only ~1e-16/(1 − |k|) relative accuracy exists in f64.
        let bound = if k.abs() <= 0.99 { 1e-12 } else { 1e-9 };
        assert!(rel(s.area(), area::moon(k)) < bound, "k={k}");
        assert_eq!(s.is_convex(), k >= 0.0, "k={k}");
        assert!(!s.is_centrally_symmetric());
    }
    assert!(families::moon(1.0).is_err() && families::moon(-1.0).is_err());
}

#[test]
fn green_areas_agree_with_fine_polygons() {
    let shapes = [
        families::curved_triangle(0.3).unwrap(),
        families::curved_triangle(-0.4).unwrap(),
        families::curved_triangle(-2.0).unwrap(),
        families::moon(0.6).unwrap(),
        families::moon(-0.7).unwrap(),
    ];
    for s in &shapes {
        let (area, centroid) = area_and_centroid(&fine_polygon(s));
        assert!(rel(s.area(), area) < 1e-7, "{}", s.label());
        assert!(centroid.norm() < 1e-7, "{}: centroid {centroid:?}", s.label());
    }
}

#[test]
fn orientation_conventions() {
    // Vertex on +y for polygons and curved triangles; moon's half-circle towards +y.
    let pent = families::regular_polygon(5).unwrap();
    assert!(pent.boundary().iter().any(|e| (e.from() - Vec2::new(0.0, 1.0)).norm() < 1e-12));
    let tri = families::curved_triangle(0.5).unwrap();
    assert!(tri.boundary().iter().any(|e| (e.from() - Vec2::new(0.0, 1.0)).norm() < 1e-12));
    let moon = families::moon(0.0).unwrap();
    // Half-disk centroid is 4/(3π) above the chord, so the chord is at y = −4/(3π).
    assert!(moon.boundary().iter().any(|e| (e.from().y + 4.0 / (3.0 * PI)).abs() < 1e-12));
    assert!(moon.contains(Vec2::new(0.0, 0.5)) && !moon.contains(Vec2::new(0.0, -0.5)));
    let cross = families::fat_cross(0.2).unwrap();
    assert!(cross.contains(Vec2::new(0.95, 0.0)) && !cross.contains(Vec2::new(0.5, 0.5)));
}
