//! Shapes that used to give non-numbers, exhaust memory or never return:
//! each is refused with a named error or built correctly, quickly.

use densest_shapes::{
    Arc, Edge, MAX_EDGES, MAX_SCALE_SPREAD, MAX_SPIKES, Segment, Shape, ShapeError, Vec2, families,
};
use std::f64::consts::PI;

fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

fn polygon(vertices: &[Vec2]) -> Vec<Edge> {
    let n = vertices.len();
    (0..n).map(|i| Edge::Segment(Segment { from: vertices[i], to: vertices[(i + 1) % n] })).collect()
}

fn square() -> Vec<Edge> {
    polygon(&[v(-1.0, -1.0), v(1.0, -1.0), v(1.0, 1.0), v(-1.0, 1.0)])
}

#[test]
fn a_spike_to_1e300_is_refused_for_its_scale_spread() {
    let spike = Segment { from: v(1.0, 0.0), to: v(1e300, 0.0) };
    match Shape::new("spiked square", square(), vec![spike]) {
        Err(ShapeError::ScaleSpread { circumradius, smallest_edge, limit }) => {
            assert!(circumradius > 1e299 && smallest_edge == 2.0 && limit == MAX_SCALE_SPREAD);
        }
        other => panic!("{other:?}"),
    }
    let e = Shape::new("spiked square", square(), vec![spike]).unwrap_err();
    assert!(e.to_string().contains("circumradius / smallest edge"), "{e}");
    // Within the spread, a long spike is fine.
    let spike = Segment { from: v(1.0, 0.0), to: v(1e8, 0.0) };
    assert!(Shape::new("spiked square", square(), vec![spike]).is_ok());
}

/// The arc from `a` to `b` with DXF bulge `tan(θ/4)`, as a shape file gives it.
fn bulge_arc(a: Vec2, b: Vec2, bulge: f64) -> Edge {
    let sweep = 4.0 * bulge.atan();
    let chord = b - a;
    let len = chord.norm();
    let radius = len / (2.0 * (0.5 * sweep).sin().abs());
    let left = v(-chord.y, chord.x) / len;
    let center = 0.5 * (a + b) + left * (0.5 * len / (0.5 * sweep).tan());
    let mut arc = Arc::new(center, radius, a, b, sweep > 0.0);
    arc.sweep = sweep;
    Edge::Arc(arc)
}

#[test]
fn a_bulge_of_1e308_is_refused() {
    let mut edges = square();
    edges[0] = bulge_arc(v(-1.0, -1.0), v(1.0, -1.0), 1e308);
    let e = Shape::new("bulged square", edges, Vec::new()).unwrap_err();
    assert!(matches!(e, ShapeError::ScaleSpread { .. } | ShapeError::SelfIntersecting { .. }), "{e:?}");
}

#[test]
fn coordinates_too_large_for_the_area_are_refused() {
    let s = 1e200;
    let e = Shape::new("huge square", polygon(&[v(-s, -s), v(s, -s), v(s, s), v(-s, s)]), Vec::new())
        .unwrap_err();
    assert!(matches!(e, ShapeError::NonFiniteProperty { .. }), "{e:?}");
}

#[test]
fn regular_polygon_sides_are_limited() {
    assert!(families::regular_polygon(MAX_EDGES).is_ok());
    for sides in [MAX_EDGES + 1, 1_000_000_000] {
        let e = families::regular_polygon(sides).unwrap_err();
        assert!(matches!(e, ShapeError::ParameterOutOfRange { param: "sides", .. }), "{e:?}");
        assert!(e.to_string().contains("10000"), "{e}");
    }
}

#[test]
fn custom_edges_and_spikes_are_limited() {
    let n = MAX_EDGES + 1;
    let vertices: Vec<Vec2> = (0..n)
        .map(|i| v((2.0 * PI * i as f64 / n as f64).cos(), (2.0 * PI * i as f64 / n as f64).sin()))
        .collect();
    let e = Shape::new("many", polygon(&vertices), Vec::new()).unwrap_err();
    assert_eq!(e, ShapeError::TooManyEdges { count: n, limit: MAX_EDGES });
    let spikes = vec![Segment { from: v(1.0, 0.0), to: v(2.0, 0.0) }; MAX_SPIKES + 1];
    let e = Shape::new("many spikes", square(), spikes).unwrap_err();
    assert_eq!(e, ShapeError::TooManySpikes { count: MAX_SPIKES + 1, limit: MAX_SPIKES });
}

/// 10,000 sides used to never return (quadratic fans, symmetry and
/// simplicity checks); now they build, with the right properties.
#[test]
fn the_largest_regular_polygon_builds_with_its_properties() {
    let shape = families::regular_polygon(MAX_EDGES).unwrap();
    let n = MAX_EDGES as f64;
    assert!((shape.inradius() - (PI / n).cos()).abs() < 1e-12);
    assert!((shape.area() - 0.5 * n * (2.0 * PI / n).sin()).abs() < 1e-9);
    assert!(shape.is_convex() && shape.is_centrally_symmetric());
    // An odd count is not centrally symmetric.
    assert!(!families::regular_polygon(MAX_EDGES - 1).unwrap().is_centrally_symmetric());
}

#[test]
fn a_self_intersecting_polygon_is_still_found_by_the_sweep() {
    // A bow tie: edges 1 and 3 cross.
    let e = Shape::new("bow tie", polygon(&[v(0.0, 0.0), v(2.0, 2.0), v(2.0, 0.0), v(0.0, 2.0)]), Vec::new())
        .unwrap_err();
    assert_eq!(e, ShapeError::SelfIntersecting { a: 1, b: 3 });
    // A star polygon of many edges whose far edges cross.
    let n = 2001;
    let vertices: Vec<Vec2> = (0..n)
        .map(|i| {
            let a = 2.0 * PI * (1000 * i) as f64 / n as f64;
            v(a.cos(), a.sin())
        })
        .collect();
    let e = Shape::new("star", polygon(&vertices), Vec::new()).unwrap_err();
    assert!(matches!(e, ShapeError::SelfIntersecting { a: 1, .. }), "{e:?}");
}

/// k = −0.9999999999999999 is inside the moon's range but its crescent is
/// 1e-8 thick: the run on it never returned. It is refused as too thin;
/// k = −0.999999 still builds.
#[test]
fn a_moon_thinner_than_rounding_is_refused() {
    let e = families::moon(-0.9999999999999999).unwrap_err();
    assert!(matches!(e, ShapeError::AreaLostToRounding { .. }), "{e:?}");
    assert!(e.to_string().contains("too thin"), "{e}");
    assert!(families::moon(-0.999999).is_ok());
}

#[test]
fn the_area_check_does_not_depend_on_the_origin() {
    let far = 1e7;
    let vertices =
        [v(far - 1.0, far - 1.0), v(far + 1.0, far - 1.0), v(far + 1.0, far + 1.0), v(far - 1.0, far + 1.0)];
    assert!(Shape::new("far square", polygon(&vertices), Vec::new()).is_ok());
}

/// An arc through the angle ±π (the left side of its circle) made the
/// point-in-shape test miss the inside, and the inradius came out 0.
#[test]
fn an_arc_through_pi_has_its_inradius() {
    let (top, bottom) = (v(0.0, 1.0), v(0.0, -1.0));
    let right = Arc::new(Vec2::zeros(), 1.0, bottom, top, true);
    let left = Arc::new(Vec2::zeros(), 1.0, top, bottom, true);
    let disk = Shape::new("disk", vec![Edge::Arc(right), Edge::Arc(left)], Vec::new()).unwrap();
    assert!(disk.contains(Vec2::zeros()));
    assert!((disk.inradius() - 1.0).abs() < 1e-12, "{}", disk.inradius());
    // The left half-disk, centred on its centroid at x = −4/(3π).
    let closing = Edge::Segment(Segment { from: bottom, to: top });
    let half = Shape::new("left half-disk", vec![Edge::Arc(left), closing], Vec::new()).unwrap();
    assert!((half.inradius() - 4.0 / (3.0 * PI)).abs() < 1e-12, "{}", half.inradius());
}
