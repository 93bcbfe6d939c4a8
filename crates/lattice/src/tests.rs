//! Checks against the paper's closed forms and its stated properties.

use crate::*;
use std::f64::consts::PI;

/// Distinct values `j² + k²` over coprime `(j, k)`, `j, k ≥ 0`, in order, up to `max`.
fn tiling_aspects(max: i64) -> Vec<i64> {
    fn gcd(a: i64, b: i64) -> i64 {
        if b == 0 { a } else { gcd(b, a % b) }
    }
    let mut v = Vec::new();
    for j in 0..=max {
        for k in 0..=max {
            if gcd(j, k) == 1 && j * j + k * k <= max {
                v.push(j * j + k * k);
            }
        }
    }
    v.sort();
    v.dedup();
    v
}

/// The paper's Eq. (1) for `X ≥ 1`: `max over coprime (j,k) of min(X/L, L/X)`, `L = j² + k²`.
fn eq1(x: f64) -> f64 {
    tiling_aspects(4 * (x as i64 + 2)).iter().map(|&l| (x / l as f64).min(l as f64 / x)).fold(0.0, f64::max)
}

fn rect(x: f64) -> PlanePacking {
    plane_packing(&Rectangle::with_aspect(x).unwrap(), &Lattice2::square())
}

fn ellipse(x: f64) -> PlanePacking {
    plane_packing(&Ellipse::with_aspect(x).unwrap(), &Lattice2::square())
}

#[test]
fn rectangles_follow_eq1_on_a_fine_grid() {
    let mut worst = 0.0f64;
    for i in 0..600 {
        let x = 1.0 + 0.05 * i as f64 + 0.0123;
        let got = rect(x).phi;
        worst = worst.max((got - eq1(x)).abs());
    }
    assert!(worst < 1e-12, "worst deviation from Eq. (1): {worst}");
}

#[test]
fn rectangles_tile_at_sums_of_two_squares_and_dip_at_geometric_means() {
    let ls = tiling_aspects(40);
    for w in ls.windows(2) {
        let (a, b) = (w[0] as f64, w[1] as f64);
        let tile = rect(a);
        assert!((tile.phi - 1.0).abs() < 1e-12, "X = {a}: {}", tile.phi);
        let xmin = (a * b).sqrt();
        let dip = rect(xmin).phi;
        assert!((dip - (a / b).sqrt()).abs() < 1e-12, "X_min = {xmin}: {dip}");
        // It is a minimum: both sides are higher.
        assert!(rect(xmin * 0.999).phi > dip && rect(xmin * 1.001).phi > dip);
    }
}

#[test]
fn rectangles_are_symmetric_under_inverting_the_aspect() {
    for &x in &[1.3, 2.5, 4.4, 7.77, 12.1] {
        assert!((rect(x).phi - rect(1.0 / x).phi).abs() < 1e-13, "{x}");
    }
}

/// `X_jk^max` from the geometry: the ellipse `a x² + 2b xy + c y² = 1`
/// through `±c1, ±c2, ±(c1 + c2)` with `c_i = (l_i, m_i)/2`, where
/// `(l1, m1) + (l2, m2) = (j, k)` is the unimodular split of `(j, k)` inside
/// the box `[0, j] × [0, k]`.
fn ellipse_max_aspect(j: i64, k: i64) -> f64 {
    let mut split = None;
    for l1 in 0..=j {
        for m1 in 0..=k {
            if (l1 * k - m1 * j).abs() == 1 {
                split = Some((l1, m1));
            }
        }
    }
    let (l1, m1) = split.expect("a unimodular split");
    let c1 = [0.5 * l1 as f64, 0.5 * m1 as f64];
    let c2 = [0.5 * (j - l1) as f64, 0.5 * (k - m1) as f64];
    let c3 = [c1[0] + c2[0], c1[1] + c2[1]];
    let rows: Vec<[f64; 3]> =
        [c1, c2, c3].iter().map(|c| [c[0] * c[0], 2.0 * c[0] * c[1], c[1] * c[1]]).collect();
    let m = nalgebra::Matrix3::from_fn(|r, s| rows[r][s]);
    let abc = m.lu().solve(&nalgebra::Vector3::new(1.0, 1.0, 1.0)).unwrap();
    let q = nalgebra::Matrix2::new(abc[0], abc[1], abc[1], abc[2]);
    let ev = q.symmetric_eigenvalues();
    assert!(ev.min() > 0.0);
    (ev.max() / ev.min()).sqrt()
}

#[test]
fn ellipses_reach_the_disk_density_at_every_x_max() {
    let mut seen = Vec::new();
    for j in 1..8i64 {
        for k in 1..=j {
            if j + k > 8 || (2..=k).any(|d| j % d == 0 && k % d == 0) {
                continue;
            }
            let x = ellipse_max_aspect(j, k);
            let p = ellipse(x);
            assert!((p.phi - PI / 12f64.sqrt()).abs() < 1e-12, "({j},{k}) X = {x}: {}", p.phi);
            assert_eq!(p.contacts.len(), 6, "({j},{k})");
            // A strict local maximum in X.
            assert!(ellipse(x * (1.0 - 1e-4)).phi < p.phi - 1e-9);
            assert!(ellipse(x * (1.0 + 1e-4)).phi < p.phi - 1e-9);
            seen.push(((j, k), x));
        }
    }
    let x = |jk| seen.iter().find(|s| s.0 == jk).unwrap().1;
    assert!((x((1, 1)) - 3f64.sqrt()).abs() < 1e-12);
    assert!((x((2, 1)) - (4.0 + 13f64.sqrt()) / 3f64.sqrt()).abs() < 1e-12);
    // The degeneracy the paper points out.
    assert!((x((5, 1)) - x((5, 2))).abs() < 1e-10);
    assert!((x((5, 1)) - 25.3639858643).abs() < 1e-9);
}

#[test]
fn ellipses_are_symmetric_and_tend_to_the_disk_density() {
    for &x in &[1.2, 2.0, 3.1, 5.9, 13.7] {
        assert!((ellipse(x).phi - ellipse(1.0 / x).phi).abs() < 1e-13, "{x}");
    }
    // The worst density over a window [X, 1.5 X] rises towards π/√12.
    let hex = PI / 12f64.sqrt();
    let worst = |x0: f64| (0..60).map(|i| ellipse(x0 * (1.0 + i as f64 / 120.0)).phi).fold(1.0, f64::min);
    let gaps: Vec<f64> = [3.0, 12.0, 48.0, 192.0].iter().map(|&x| hex - worst(x)).collect();
    for w in gaps.windows(2) {
        assert!(w[1] < w[0], "gaps {gaps:?}");
    }
    assert!(gaps[3] < 0.02, "gaps {gaps:?}");
    assert!(gaps.iter().all(|&g| g >= -1e-13));
}

#[test]
fn shape_body_rectangle_agrees_with_the_closed_form_body() {
    use densest_shapes::{Edge, Segment, Shape, Vec2};
    for &x in &[1.0, 1.9, 3.3, 6.2] {
        let (hx, hy) = (0.5 * x, 0.5);
        let p = [Vec2::new(-hx, -hy), Vec2::new(hx, -hy), Vec2::new(hx, hy), Vec2::new(-hx, hy)];
        let edges = (0..4).map(|i| Edge::Segment(Segment { from: p[i], to: p[(i + 1) % 4] })).collect();
        let shape = Shape::new("rect", edges, vec![]).unwrap();
        let body = ShapeBody::new(&shape).unwrap();
        for lat in [Lattice2::square(), Lattice2::hexagonal()] {
            let a = plane_packing(&body, &lat).phi;
            let b = plane_packing(&Rectangle::with_aspect(x).unwrap(), &lat).phi;
            assert!((a - b).abs() < 1e-12, "{x}: {a} vs {b}");
        }
    }
}

fn sc(x: f64) -> SpacePacking {
    spheroid_packing(x, &Lattice3::simple_cubic())
}

#[test]
fn spheroids_on_sc_at_the_special_points() {
    let one = sc(1.0);
    assert!((one.phi - PI / 6.0).abs() < 1e-13);
    assert_eq!(one.contacts.len(), 6);
    let half = sc(0.5);
    assert!((half.phi - PI / 18f64.sqrt()).abs() < 1e-12, "{}", half.phi);
    assert_eq!(half.contacts.len(), 12);
    let axis = nalgebra::Vector3::new(1.0, 1.0, 1.0).normalize();
    assert!((half.axis - axis).norm() < 1e-9, "{:?}", half.axis);
    let two = sc(2.0);
    assert!((two.phi - PI * 3f64.sqrt() / 8.0).abs() < 1e-12, "{}", two.phi);
    assert_eq!(two.contacts.len(), 8);
    assert!((two.axis - axis).norm() < 1e-9, "{:?}", two.axis);
}

#[test]
fn spheroids_on_sc_never_fall_below_spheres_and_peak_only_at_one_half() {
    let n = 240;
    let mut min = f64::INFINITY;
    for i in 0..n {
        let x = 10f64.powf(-2.0 + 4.0 * (i as f64 + 0.37) / n as f64);
        let p = sc(x);
        min = min.min(p.phi - PI / 6.0);
        assert!(p.phi < PI / 18f64.sqrt() - 1e-6, "X = {x}: {}", p.phi);
        assert!(p.contacts.len() >= 6, "X = {x}: {} contacts", p.contacts.len());
    }
    assert!(min >= -1e-13, "{min}");
}

#[test]
fn spheroid_optimum_beats_every_sampled_direction() {
    let lat = Lattice3::simple_cubic();
    for &x in &[0.13, 0.7, 1.6, 3.7, 11.0] {
        let best = spheroid_packing(x, &lat);
        let again = spheroid_packing_at(x, &lat, best.axis);
        assert!((again.phi - best.phi).abs() < 1e-14 * best.phi);
        // Golden-spiral directions over the sphere.
        let m = 3000;
        for i in 0..m {
            let z = 1.0 - (2.0 * i as f64 + 1.0) / m as f64;
            let r = (1.0 - z * z).sqrt();
            let a = i as f64 * PI * (3.0 - 5f64.sqrt());
            let n = nalgebra::Vector3::new(r * a.cos(), r * a.sin(), z);
            assert!(spheroid_packing_at(x, &lat, n).phi <= best.phi * (1.0 + 1e-13), "X = {x}");
        }
    }
}

#[test]
#[ignore = "timing: the full Fig. 4 sweep (run with --ignored --nocapture)"]
fn fig4_timing() {
    let t = std::time::Instant::now();
    let n = 2000;
    let mut worst = (0.0, 0.0);
    for i in 0..n {
        let x = 10f64.powf(-2.0 + 4.0 * i as f64 / (n - 1) as f64);
        let t1 = std::time::Instant::now();
        let _ = sc(x);
        let dt = t1.elapsed().as_secs_f64();
        if dt > worst.1 {
            worst = (x, dt);
        }
    }
    println!(
        "2000 points: {:.2} s serial, slowest X = {} ({:.3} s)",
        t.elapsed().as_secs_f64(),
        worst.0,
        worst.1
    );
}
