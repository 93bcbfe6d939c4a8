//! Every refused input of the issue gets its error, and the message names
//! the field (and the vertex, for vertex lists).

use densest_solids::{Ellipsoid, Polyhedron, SolidError, Sphere, Spherocylinder, Superball};

const CUBE: [[f64; 3]; 8] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [1.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
    [1.0, 0.0, 1.0],
    [0.0, 1.0, 1.0],
    [1.0, 1.0, 1.0],
];

fn refused(vertices: &[[f64; 3]]) -> (SolidError, String) {
    let e = Polyhedron::from_vertices(vertices).unwrap_err();
    let message = e.to_string();
    assert!(message.starts_with("vertices:"), "{message}");
    (e, message)
}

#[test]
fn fewer_than_four_vertices() {
    let (e, _) = refused(&CUBE[..3]);
    assert_eq!(e, SolidError::TooFewVertices(3));
}

#[test]
fn all_coplanar() {
    let (e, _) = refused(&CUBE[..4]);
    assert_eq!(e, SolidError::Coplanar(4));
    let line = [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0], [3.0, 3.0, 3.0]];
    assert_eq!(refused(&line).0, SolidError::Coplanar(4));
}

#[test]
fn nan_and_infinite_coordinates() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut v = CUBE;
        v[5][1] = bad;
        let (e, message) = refused(&v);
        assert_eq!(e, SolidError::NonFinite { vertex: 6 });
        assert!(message.contains("vertex 6"), "{message}");
    }
}

#[test]
fn duplicate_points() {
    let mut v = CUBE.to_vec();
    v.push([1.0, 1.0, 1.0 + 1e-14]);
    let (e, message) = refused(&v);
    assert_eq!(e, SolidError::Duplicate { first: 8, second: 9 });
    assert!(message.contains("vertex 9") && message.contains("vertex 8"), "{message}");
}

#[test]
fn points_not_on_corners_of_the_hull() {
    // Inside, in a face, on an edge: each reported by its number.
    for (point, what) in [([0.5, 0.4, 0.3], "inside"), ([0.5, 0.5, 1.0], "face"), ([0.5, 1.0, 1.0], "edge")] {
        let mut v = CUBE.to_vec();
        v.insert(2, point);
        let (e, message) = refused(&v);
        assert_eq!(e, SolidError::NotACorner(3), "{what}");
        assert!(message.contains("vertex 3"), "{message}");
    }
}

#[test]
fn superball_exponent_out_of_range() {
    for p in [0.0, -1.0, 0.49, f64::INFINITY, f64::NAN] {
        let message = Superball::new(p).unwrap_err().to_string();
        assert!(message.starts_with("p:"), "{message}");
    }
    assert!(Superball::new(0.5).is_ok());
}

#[test]
fn zero_or_negative_axes() {
    for (a, b, c, field) in [(0.0, 1.0, 1.0, "a:"), (1.0, -2.0, 1.0, "b:"), (1.0, 1.0, f64::NAN, "c:")] {
        let message = Ellipsoid::new(a, b, c).unwrap_err().to_string();
        assert!(message.starts_with(field), "{message}");
    }
    assert!(Sphere::new(0.0).unwrap_err().to_string().starts_with("radius:"));
}

#[test]
fn negative_aspect() {
    for aspect in [-0.1, f64::NAN, f64::INFINITY] {
        let message = Spherocylinder::new(aspect).unwrap_err().to_string();
        assert!(message.starts_with("aspect:"), "{message}");
    }
    assert!(Spherocylinder::new(0.0).is_ok());
}

#[test]
fn a_valid_hull_keeps_its_scale_and_moves_its_centroid() {
    let p = Polyhedron::from_vertices(&CUBE).unwrap();
    assert_eq!([p.vertices().len(), p.edges().len(), p.faces().len()], [8, 12, 6]);
    assert!((p.volume() - 1.0).abs() < 1e-15 && (p.surface_area() - 6.0).abs() < 1e-14);
    assert!((p.circumradius() - 0.75f64.sqrt()).abs() < 1e-15);
    assert!((p.inradius() - 0.5).abs() < 1e-15);
    assert!(p.vertices().iter().sum::<densest_solids::Vec3>().norm() < 1e-15);
}
