//! `overlaps` against an independent oracle.
//!
//! The oracle never calls the predicate's code. It reads each shape's exact
//! boundary (segments, arcs, spikes) and brackets it between two polygons:
//!
//! - an INNER polygon inside the exact shape: convex (counter-clockwise) arcs
//!   replaced by inscribed chords, concave (clockwise) arcs by tangent lines,
//!   which for a dent lie inside the shape;
//! - an OUTER polygon containing the exact shape: convex arcs replaced by
//!   tangent lines, concave arcs by chords.
//!
//! Segments and spikes are kept exact in both. Every approximating vertex is
//! pushed a further `ETA` to its side, so rounding in the construction cannot
//! move a polygon across the exact boundary. At a cusp (two dents meeting
//! tangentially, curved triangles with k <= -1/sqrt3) the inner polygon cuts
//! the tip off and keeps the cut-off tangent segment as an "axis" inside the
//! shape. geo's DE-9IM `relate` then decides:
//!
//! - OVERLAP if the inner polygons' interiors meet, or a spike's or axis's
//!   interior meets the other inner polygon's interior or the other shape's
//!   spike or axis;
//! - APART if neither the outer polygons' interiors nor any spike meets them;
//! - UNDECIDED otherwise (the pose lies in the tolerance band).
//!
//! Cheap certificates on the same polygons come first and only ever settle a
//! pose one way when it is provably so: a point deep inside one inner polygon
//! strictly inside the other (geo's point-in-polygon), or a line with every
//! outer vertex (and spike end) of one shape strictly on one side and every
//! one of the other's on the other side (a polygon lies in the convex hull of
//! its vertices). Only what they leave open goes to `relate`.
//!
//! An undecided pose is retried after bisecting the arc pieces whose bands
//! meet the other shape's, until every such piece brackets its arc within
//! `BAND_TARGET` of the larger circumradius (1e-10); the band is then far
//! below the 1e-7..1e-6 near-contact offsets. The refinement only chooses
//! which pieces to split; a verdict is sound at every level.
//!
//! The oracle reads touching as not overlapping through geo's exact
//! orientation tests; the predicate's own `CONTACT_TOLERANCE` (1e-12) is far
//! below every tested separation (random poses land that close to contact with
//! probability ~1e-12; near-contact poses sit 1e-7 to 1e-6 from it).
//!
//! The CI tests run 2e4 uniform poses and 125 near-contact directions (500
//! poses) per pair; `cargo test -p densest-shapes --test oracle -- --ignored`
//! runs 1e5 uniform poses and 1500 directions (6000 poses) per pair.

use densest_shapes::families::{self, INV_SQRT3};
use densest_shapes::{Edge, Pose, Shape, Vec2, overlaps};
use geo::coordinate_position::CoordPos;
use geo::{Area, Coord, CoordinatePosition, Validation};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

mod oracle_common;

use oracle_common::{Approx, Oracle, Part, Verdict, approx, bracket, inverse, unit};

/// Largest fraction of near-contact poses the oracle may leave undecided.
const MAX_UNDECIDED_NEAR: f64 = 0.01;

/// A named shape of the test set.
struct Named {
    name: &'static str,
    shape: Shape,
}

fn named(name: &'static str, shape: Shape) -> Named {
    Named { name, shape }
}

fn regular_polygons() -> Vec<Named> {
    vec![
        named("pentagon", families::regular_polygon(5).unwrap()),
        named("octagon", families::regular_polygon(8).unwrap()),
    ]
}

fn fat_crosses() -> Vec<Named> {
    vec![
        named("cross w=0.1", families::fat_cross(0.1).unwrap()),
        named("cross w=0.3", families::fat_cross(0.3).unwrap()),
        named("cross w=0.6", families::fat_cross(0.6).unwrap()),
    ]
}

fn curved_triangles() -> Vec<Named> {
    vec![
        named("ctri k=0.3", families::curved_triangle(0.3).unwrap()),
        named("ctri k=1/sqrt3", families::curved_triangle(INV_SQRT3).unwrap()),
        named("ctri k=1", families::curved_triangle(1.0).unwrap()),
        named("ctri k=0", families::curved_triangle(0.0).unwrap()),
        named("ctri k=-0.3", families::curved_triangle(-0.3).unwrap()),
        named("ctri k=-1/sqrt3", families::curved_triangle(-INV_SQRT3).unwrap()),
        named("ctri k=-1", families::curved_triangle(-1.0).unwrap()),
        named("ctri k=-5", families::curved_triangle(-5.0).unwrap()),
    ]
}

fn moons() -> Vec<Named> {
    vec![
        named("moon k=0.5", families::moon(0.5).unwrap()),
        named("moon k=0", families::moon(0.0).unwrap()),
        named("moon k=-0.5", families::moon(-0.5).unwrap()),
        named("moon k=-0.9", families::moon(-0.9).unwrap()),
    ]
}

/// Every unordered pair of a family, each shape with itself included.
fn within(shapes: Vec<Named>) -> Vec<(Named, Named)> {
    let mut out = Vec::new();
    for i in 0..shapes.len() {
        for j in i..shapes.len() {
            let a = &shapes[i];
            let b = &shapes[j];
            out.push((named(a.name, a.shape.clone()), named(b.name, b.shape.clone())));
        }
    }
    out
}

/// Pairs across families: representatives (octagon, cross w=0.3, the convex
/// and the spiked curved triangle, the crescent k=-0.5), each with every
/// representative of another family.
fn across() -> Vec<(Named, Named)> {
    let reps: Vec<(u8, fn() -> Named)> = vec![
        (0, || named("octagon", families::regular_polygon(8).unwrap())),
        (1, || named("cross w=0.3", families::fat_cross(0.3).unwrap())),
        (2, || named("ctri k=0.3", families::curved_triangle(0.3).unwrap())),
        (2, || named("ctri k=-1", families::curved_triangle(-1.0).unwrap())),
        (3, || named("moon k=-0.5", families::moon(-0.5).unwrap())),
    ];
    let mut out = Vec::new();
    for i in 0..reps.len() {
        for j in i + 1..reps.len() {
            if reps[i].0 != reps[j].0 {
                out.push((reps[i].1(), reps[j].1()));
            }
        }
    }
    out
}

/// Counts for one pair.
#[derive(Clone, Debug, Default)]
struct Tally {
    uniform: usize,
    uniform_overlap: usize,
    uniform_undecided: usize,
    near: usize,
    near_overlap: usize,
    near_undecided: usize,
    near_skipped_dirs: usize,
    disagreements: usize,
    examples: Vec<String>,
    uniform_secs: f64,
    near_secs: f64,
}

/// Compares both argument orders with the oracle at one pose.
fn compare(
    a: &Named,
    b: &Named,
    oracle: &Oracle,
    pose: (f64, f64, f64),
    near_contact: bool,
    tally: &mut Tally,
) {
    let p = Pose::new(pose.0, pose.1, pose.2);
    let v = oracle.verdict(&p);
    let ab = overlaps(&a.shape, &b.shape, &p);
    let ba = overlaps(&b.shape, &a.shape, &inverse(&p));
    let (count, overlapping, undecided) = if near_contact {
        (&mut tally.near, &mut tally.near_overlap, &mut tally.near_undecided)
    } else {
        (&mut tally.uniform, &mut tally.uniform_overlap, &mut tally.uniform_undecided)
    };
    *count += 1;
    match v {
        Verdict::Undecided => *undecided += 1,
        Verdict::Overlap | Verdict::Apart => {
            let truth = v == Verdict::Overlap;
            *overlapping += truth as usize;
            if ab != truth || ba != truth {
                tally.disagreements += 1;
                if tally.examples.len() < 8 {
                    tally.examples.push(format!(
                        "{} vs {}: Pose::new({:?}, {:?}, {:?}) oracle {:?}, overlaps(a,b)={ab}, overlaps(b,a,inv)={ba}{}",
                        a.name,
                        b.name,
                        pose.0,
                        pose.1,
                        pose.2,
                        v,
                        if near_contact { " (near contact)" } else { "" }
                    ));
                }
            }
        }
    }
}

/// Offsets (relative to the touching distance) of the near-contact poses,
/// each taken on both sides.
const NEAR_OFFSETS: [f64; 2] = [1e-6, 1e-7];

fn check_pair(a: &Named, b: &Named, n_uniform: usize, n_dirs: usize, seed: u64) -> Tally {
    let oracle = Oracle::new(&a.shape, &b.shape);
    let reach = a.shape.circumradius() + b.shape.circumradius();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut tally = Tally::default();
    let clock = std::time::Instant::now();
    for _ in 0..n_uniform {
        let r = reach * rng.random::<f64>().sqrt();
        let phi = TAU * rng.random::<f64>();
        let theta = TAU * rng.random::<f64>();
        compare(a, b, &oracle, (r * phi.cos(), r * phi.sin(), theta), false, &mut tally);
    }
    tally.uniform_secs = clock.elapsed().as_secs_f64();
    let clock = std::time::Instant::now();
    for _ in 0..n_dirs {
        let phi = TAU * rng.random::<f64>();
        let theta = TAU * rng.random::<f64>();
        let (ux, uy) = (phi.cos(), phi.sin());
        let hits = |t: f64| overlaps(&a.shape, &b.shape, &Pose::new(t * ux, t * uy, theta));
        // Outermost contact along the ray: scan inward, then bisect.
        let steps = 64;
        let mut hi = reach;
        let mut lo = None;
        for k in 1..=steps {
            let t = reach * (1.0 - k as f64 / steps as f64);
            if hits(t) {
                lo = Some(t);
                break;
            }
            hi = t;
        }
        let Some(mut lo) = lo else {
            tally.near_skipped_dirs += 1;
            continue;
        };
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if hits(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let t_star = 0.5 * (lo + hi);
        for d in NEAR_OFFSETS {
            for t in [t_star * (1.0 - d), t_star * (1.0 + d)] {
                compare(a, b, &oracle, (t * ux, t * uy, theta), true, &mut tally);
            }
        }
    }
    tally.near_secs = clock.elapsed().as_secs_f64();
    tally
}

/// Runs every pair on all cores, prints a table and asserts agreement.
fn check_pairs(label: &str, pairs: Vec<(Named, Named)>, n_uniform: usize, n_dirs: usize) {
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<(usize, Tally)>> = Mutex::new(Vec::new());
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(pairs.len());
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some((a, b)) = pairs.get(i) else { break };
                    let seed = 0x0dd5_eed0 ^ ((i as u64 + 1) << 20) ^ label.len() as u64;
                    let t = check_pair(a, b, n_uniform, n_dirs, seed);
                    results.lock().unwrap().push((i, t));
                }
            });
        }
    });
    let mut results = results.into_inner().unwrap();
    results.sort_by_key(|r| r.0);
    println!("oracle check `{label}`: {} pairs, both argument orders each", pairs.len());
    println!(
        "{:<34} {:>8} {:>8} {:>6} {:>7} {:>7} {:>6} {:>5} {:>6}",
        "pair", "uniform", "overlap", "undec", "near", "overlap", "undec", "skip", "disagr"
    );
    let mut total = Tally::default();
    for (i, t) in &results {
        let (a, b) = &pairs[*i];
        println!(
            "{:<34} {:>8} {:>8} {:>6} {:>7} {:>7} {:>6} {:>5} {:>6}",
            format!("{} / {}", a.name, b.name),
            t.uniform,
            t.uniform_overlap,
            t.uniform_undecided,
            t.near,
            t.near_overlap,
            t.near_undecided,
            t.near_skipped_dirs,
            t.disagreements
        );
        for e in &t.examples {
            println!("    DISAGREEMENT {e}");
        }
        total.uniform += t.uniform;
        total.uniform_undecided += t.uniform_undecided;
        total.near += t.near;
        total.near_undecided += t.near_undecided;
        total.disagreements += t.disagreements;
        total.uniform_secs += t.uniform_secs;
        total.near_secs += t.near_secs;
    }
    println!(
        "total: {} uniform ({} undecided), {} near-contact ({} undecided), {} disagreements; \
         thread time {:.1} s uniform, {:.1} s near contact",
        total.uniform,
        total.uniform_undecided,
        total.near,
        total.near_undecided,
        total.disagreements,
        total.uniform_secs,
        total.near_secs
    );
    for (i, t) in &results {
        let (a, b) = &pairs[*i];
        assert_eq!(t.uniform, n_uniform);
        assert!(
            t.uniform_undecided * 1000 <= t.uniform,
            "{} / {}: too many undecided uniform poses",
            a.name,
            b.name
        );
        assert!(
            t.near as f64 >= 0.5 * (4 * n_dirs) as f64,
            "{} / {}: too few near-contact poses ({})",
            a.name,
            b.name,
            t.near
        );
        assert!(
            t.near_undecided as f64 <= MAX_UNDECIDED_NEAR * t.near as f64,
            "{} / {}: {} of {} near-contact poses undecided",
            a.name,
            b.name,
            t.near_undecided,
            t.near
        );
        // Near-contact poses straddle a contact: both verdicts must occur.
        assert!(
            t.near_overlap > 0 && t.near_overlap < t.near,
            "{} / {}: one-sided near poses",
            a.name,
            b.name
        );
    }
    assert_eq!(total.disagreements, 0, "the predicate disagrees with the oracle");
}

const CI_UNIFORM: usize = 20_000;
const CI_DIRS: usize = 125;
const FULL_UNIFORM: usize = 100_000;
const FULL_DIRS: usize = 1500;

#[test]
fn regular_polygons_and_crosses_agree_with_oracle() {
    let mut pairs = within(regular_polygons());
    pairs.extend(within(fat_crosses()));
    check_pairs("polygons", pairs, CI_UNIFORM, CI_DIRS);
}

#[test]
fn curved_triangles_agree_with_oracle() {
    check_pairs("curved triangles", within(curved_triangles()), CI_UNIFORM, CI_DIRS);
}

#[test]
fn moons_and_mixed_pairs_agree_with_oracle() {
    let mut pairs = within(moons());
    pairs.extend(across());
    check_pairs("moons and mixed", pairs, CI_UNIFORM, CI_DIRS);
}

#[test]
#[ignore = "full run, about 4 minutes on 2 busy cores: cargo test -p densest-shapes --test oracle -- --ignored"]
fn full_oracle_run() {
    let mut pairs = within(regular_polygons());
    pairs.extend(within(fat_crosses()));
    pairs.extend(within(curved_triangles()));
    pairs.extend(within(moons()));
    pairs.extend(across());
    check_pairs("full", pairs, FULL_UNIFORM, FULL_DIRS);
}

// ---- the oracle's own checks -------------------------------------------

fn all_shapes() -> Vec<Named> {
    let mut v = regular_polygons();
    v.extend(fat_crosses());
    v.extend(curved_triangles());
    v.extend(moons());
    v
}

/// Points on the exact arcs, evenly spread along each. (Points on segments
/// would only test rounding: segments are kept exact.)
fn arc_samples(shape: &Shape, per_arc: usize) -> Vec<Vec2> {
    let mut out = Vec::new();
    for e in shape.boundary() {
        if let Edge::Arc(a) = e {
            let u0 = a.from - a.center;
            for i in 0..per_arc {
                let t = (i as f64 + 0.5) / per_arc as f64;
                out.push(a.center + a.radius * unit(u0.y.atan2(u0.x) + t * a.sweep));
            }
        }
    }
    out
}

/// Splits every arc piece `levels` times.
fn refined_everywhere(a: &Approx, levels: usize) -> Approx {
    let mut a = a.clone();
    for _ in 0..levels {
        a.parts = a
            .parts
            .iter()
            .flat_map(|p| match p {
                Part::Arc(q) => q.split().map(Part::Arc).to_vec(),
                Part::Straight(..) => vec![*p],
            })
            .collect();
    }
    a
}

/// Splits a random third of the arc pieces, six times over, as the
/// adaptive refinement does near a contact (unevenly).
fn refined_randomly(a: &Approx, rng: &mut ChaCha8Rng) -> Approx {
    let mut a = a.clone();
    for _ in 0..6 {
        a.parts = a
            .parts
            .iter()
            .flat_map(|p| match p {
                Part::Arc(q) if rng.random::<f64>() < 0.33 => q.split().map(Part::Arc).to_vec(),
                _ => vec![*p],
            })
            .collect();
    }
    a
}

/// Bracket polygons (first level, three levels everywhere, uneven random
/// levels) are valid, have areas on either side of the exact area within
/// band times perimeter, and sit on the right side of points on and near
/// the exact arcs.
#[test]
fn oracle_polygons_bracket_the_exact_boundary() {
    for s in all_shapes() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for levels in [0, 3, 100] {
            let a = if levels == 100 {
                refined_randomly(&approx(&s.shape), &mut rng)
            } else {
                refined_everywhere(&approx(&s.shape), levels)
            };
            let b = bracket(&a);
            assert!(
                b.inner.is_valid(),
                "{} level {levels}: inner polygon invalid: {:?}",
                s.name,
                b.inner.validation_errors()
            );
            assert!(b.outer.is_valid(), "{} level {levels}: outer polygon invalid", s.name);
            let (ai, ao, exact) = (b.inner.unsigned_area(), b.outer.unsigned_area(), s.shape.area());
            assert!(ai < exact || a.parts.iter().all(|p| matches!(p, Part::Straight(..))), "{}", s.name);
            assert!(
                ai <= exact * (1.0 + 1e-14) && exact <= ao * (1.0 + 1e-14),
                "{}: {ai} {exact} {ao}",
                s.name
            );
            let band =
                a.parts.iter().map(|p| if let Part::Arc(q) = p { q.band() } else { 0.0 }).fold(0.0, f64::max);
            assert!(ao - ai <= 1.01 * band * s.shape.perimeter() + 1e-13, "{}: band too wide", s.name);
            for p in arc_samples(&s.shape, 97) {
                let c = Coord { x: p.x, y: p.y };
                assert_ne!(
                    b.outer.coordinate_position(&c),
                    CoordPos::Outside,
                    "{}: {p:?} outside outer",
                    s.name
                );
                assert_ne!(
                    b.inner.coordinate_position(&c),
                    CoordPos::Inside,
                    "{}: {p:?} inside inner",
                    s.name
                );
            }
            // Points a little more than the band off the arcs: inside ones
            // must be inside the inner polygon, outside ones outside the outer.
            let delta = 2.0 * band;
            for e in s.shape.boundary() {
                let Edge::Arc(arc) = e else { continue };
                let u0 = arc.from - arc.center;
                for i in 0..50 {
                    let u = unit(u0.y.atan2(u0.x) + (i as f64 + 0.5) / 50.0 * arc.sweep);
                    let towards_centre = arc.center + (arc.radius - delta) * u;
                    let away = arc.center + (arc.radius + delta) * u;
                    let (inside, outside) =
                        if arc.ccw { (towards_centre, away) } else { (away, towards_centre) };
                    let clear = |q: Vec2| s.shape.boundary_distance(q) > 0.99 * delta;
                    if clear(inside) && s.shape.contains(inside) {
                        let c = Coord { x: inside.x, y: inside.y };
                        assert_eq!(
                            b.inner.coordinate_position(&c),
                            CoordPos::Inside,
                            "{}: {inside:?}",
                            s.name
                        );
                    }
                    if clear(outside) && !s.shape.contains(outside) {
                        let c = Coord { x: outside.x, y: outside.y };
                        assert_eq!(
                            b.outer.coordinate_position(&c),
                            CoordPos::Outside,
                            "{}: {outside:?}",
                            s.name
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn oracle_decides_known_contacts() {
    let square = families::fat_cross(1.0).unwrap();
    let disk = families::curved_triangle(1.0).unwrap();
    let spiked = families::curved_triangle(-5.0).unwrap();
    let o_sq = Oracle::new(&square, &square);
    assert_eq!(o_sq.verdict(&Pose::new(2.0 + 1e-9, 0.3, 0.0)), Verdict::Apart);
    assert_eq!(o_sq.verdict(&Pose::new(2.0 - 1e-9, 0.3, 0.0)), Verdict::Overlap);
    assert_eq!(o_sq.verdict(&Pose::new(2.0, 0.3, 0.0)), Verdict::Apart, "touching faces");
    // Two unit disks (three arcs each) at distance 2 (1 ± 1e-7).
    let o_d = Oracle::new(&disk, &disk);
    assert!((disk.circumradius() - 1.0).abs() < 1e-12);
    for angle in [0.0f64, 0.7, 2.0] {
        let (c, s) = (angle.cos(), angle.sin());
        let d = 2.0 * (1.0 + 1e-7);
        assert_eq!(o_d.verdict(&Pose::new(d * c, d * s, 0.3)), Verdict::Apart);
        let d = 2.0 * (1.0 - 1e-7);
        assert_eq!(o_d.verdict(&Pose::new(d * c, d * s, 0.3)), Verdict::Overlap);
    }
    // The spiked triangle's spike along +y reaching 0.1 into the square's
    // bottom face is an overlap though the arcs are far away; the square
    // 1e-9 above the tip is apart.
    let tip = spiked.spikes()[0].to;
    let o_sp = Oracle::new(&spiked, &square);
    assert_eq!(o_sp.verdict(&Pose::new(tip.x, tip.y + 0.9, 0.0)), Verdict::Overlap);
    assert_eq!(o_sp.verdict(&Pose::new(tip.x, tip.y + 1.0 + 1e-9, 0.0)), Verdict::Apart);
    // The cusp of the k = -1/sqrt3 triangle (vertex on +y) 1e-7 into the
    // square's face: the horn there is ~1e-14 wide, so only the cusp axis
    // decides it.
    let cusped = families::curved_triangle(-INV_SQRT3).unwrap();
    let top = cusped.boundary()[0].from();
    let o_c = Oracle::new(&cusped, &square);
    assert_eq!(o_c.verdict(&Pose::new(top.x + 0.3, top.y + 1.0 - 1e-7, 0.0)), Verdict::Overlap);
    assert_eq!(o_c.verdict(&Pose::new(top.x + 0.3, top.y + 1.0 + 1e-7, 0.0)), Verdict::Apart);
}
