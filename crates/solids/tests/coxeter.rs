//! The 18 named solids against coxeter's (the Glotzer group's shape
//! library, PyPI `coxeter` 0.11.0): its vertex lists, kept in
//! `tests/data/coxeter_solids.txt` with the script that wrote them, are
//! hulled here and compared up to similarity, both at unit circumradius:
//! V, E, F, volume, surface area and the sorted spectrum of all vertex
//! distances.

use densest_solids::{Archimedean, Platonic, Polyhedron};

/// coxeter's vertices of each solid, by our name.
fn coxeter_solids() -> Vec<(String, Vec<[f64; 3]>)> {
    let text = include_str!("data/coxeter_solids.txt");
    text.lines()
        .filter(|line| !line.starts_with('#') && !line.trim().is_empty())
        .map(|line| {
            let (name, list) = line.split_once(": vertices = ").expect("a `name: vertices = [...]` line");
            let numbers: Vec<f64> = list
                .split(['[', ']', ','])
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .map(|s| s.parse().expect("a number"))
                .collect();
            assert_eq!(numbers.len() % 3, 0, "{name}: coordinates in threes");
            (name.to_string(), numbers.chunks(3).map(|c| [c[0], c[1], c[2]]).collect())
        })
        .collect()
}

/// Every vertex distance divided by the circumradius, sorted.
fn spectrum(p: &Polyhedron) -> Vec<f64> {
    let v = p.vertices();
    let mut d: Vec<f64> = (0..v.len())
        .flat_map(|i| (i + 1..v.len()).map(move |j| (v[i] - v[j]).norm() / p.circumradius()))
        .collect();
    d.sort_by(f64::total_cmp);
    d
}

#[test]
fn the_named_solids_are_coxeters_up_to_similarity() {
    let ours: Vec<(&str, Polyhedron)> = Platonic::ALL
        .iter()
        .map(|s| (s.name(), s.polyhedron()))
        .chain(Archimedean::ALL.iter().map(|s| (s.name(), s.polyhedron())))
        .collect();
    let theirs = coxeter_solids();
    assert_eq!(theirs.len(), 18, "18 solids in the data file");
    for (name, vertices) in &theirs {
        let (_, mine) =
            ours.iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("no solid named {name}"));
        let other = Polyhedron::from_vertices(vertices).unwrap_or_else(|e| panic!("{name}: {e}"));
        let counts = |p: &Polyhedron| [p.vertices().len(), p.edges().len(), p.faces().len()];
        assert_eq!(counts(mine), counts(&other), "{name}: V, E, F");
        let r = other.circumradius();
        let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
        assert!(
            rel(mine.volume() / mine.circumradius().powi(3), other.volume() / r.powi(3)) < 1e-13,
            "{name}: volume"
        );
        assert!(
            rel(mine.surface_area() / mine.circumradius().powi(2), other.surface_area() / r.powi(2)) < 1e-13,
            "{name}: area"
        );
        let worst =
            spectrum(mine).iter().zip(spectrum(&other)).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-13, "{name}: distance spectra differ by {worst:e}");
    }
}
