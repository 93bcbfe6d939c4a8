//! Searches the double lattices of a shape directly, independently of the
//! ASC moves: one body and its point reflection (the body turned by π) per
//! cell, over every lattice and offset.
//!
//! `cargo run --release -p densest-asc --example double_lattice -- SHAPE PARAM [OPTIONS]`
//!
//! SHAPE PARAM is a family and its parameter: `regular_polygon n=5`,
//! `fat_cross w=0.55`, `curved_triangle k=0.7`, `curved_triangle
//! k_prime=0.27` (the concave and spiked ones of AJT's Fig. 17), `moon
//! k=0.5`.
//!
//! The body stays at angle 0; a double lattice is then five numbers: the
//! direction `α` of the first basis vector (of length 1), the second basis
//! vector `(b1, b2)` in the frame of the first, and the fractional offset
//! `(f1, f2)` of the turned body. For given numbers the cell is scaled down
//! by bisection to the smallest scale at which the exact overlap test still
//! finds the packing free, which gives φ. Each start draws the five
//! numbers at random, climbs φ with Nelder–Mead, and hands the packing to
//! [`polish`], which takes it to its jammed optimum with both bodies free
//! (so it may leave the double lattices if that gains).
//!
//! Options: `--starts M` (400), `--seed S` (1; start `i` draws from seed
//! `S + i`, so results do not depend on the thread count), `--evals E`
//! (Nelder–Mead evaluations per start, 800), `--record PHI` (compare with
//! a known φ), `--polygons N1,N2,…` (after the search, the polygons of
//! about N edges with their vertices on the boundary, each arc cut into
//! chords of equal angle, polished from the best packing found: how a
//! polygon-based value compares with the exact one), `--tabulated
//! M1,M2,…` (after the search, the double lattice optimised against the
//! radial functions of `K − K` and `K + K` sampled exactly at `M` equally
//! spaced angles and joined by chords, as a tabulating method would, from
//! the best packing found and from the first starts).
//!
//! Prints the distinct optima (φ to 1e-9) with how many starts reached
//! each, best first, and the structure of the best.

use densest_asc::{Neighbourhood, Packing, Polish, StructureTolerances, polish, structure};
use densest_shapes::edge::cross;
use densest_shapes::{Edge, Pose, Segment, Shape, Vec2, families, overlaps};
use nalgebra::Matrix2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::f64::consts::PI;
use std::time::Instant;

/// Relative width at which the scale bisection stops.
const SCALE_TOLERANCE: f64 = 1e-13;
/// Linear programs per polish (5 × the search's: a start ends farther from
/// its optimum than a searched packing).
const POLISH_ITERATIONS: usize = 2000;
/// Optima closer than this in φ count as one.
const SAME_PHI: f64 = 1e-9;

/// What to search, from the command line.
struct Options {
    shape: Shape,
    shape_name: String,
    starts: u64,
    seed: u64,
    evals: usize,
    record: Option<f64>,
    polygons: Vec<usize>,
    tabulated: Vec<usize>,
}

fn main() {
    let opts = match parse(std::env::args().skip(1).collect()) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("double_lattice: {e}");
            std::process::exit(2);
        }
    };
    let clock = Instant::now();
    let mut found: Vec<(u64, f64, f64, Packing)> = (0..opts.starts)
        .into_par_iter()
        .map(|i| {
            let mut rng = ChaCha8Rng::seed_from_u64(opts.seed + i);
            let (climbed, packing) = one_start(&opts, &mut rng);
            let settings = Polish { max_iterations: POLISH_ITERATIONS, ..Polish::default() };
            let polished = polish(&opts.shape, &packing, &settings, |_| true).packing;
            (i, climbed, polished.density(opts.shape.area()), polished)
        })
        .collect();
    found.sort_by(|p, q| q.2.total_cmp(&p.2).then(p.0.cmp(&q.0)));
    println!(
        "{}: {} starts, {} Nelder–Mead evaluations each, {:.1} s",
        opts.shape_name,
        opts.starts,
        opts.evals,
        clock.elapsed().as_secs_f64()
    );
    let mut optima: Vec<(f64, usize, u64)> = Vec::new();
    for &(i, _, phi, _) in &found {
        match optima.last_mut() {
            Some(last) if last.0 - phi < SAME_PHI => last.1 += 1,
            _ => optima.push((phi, 1, opts.seed + i)),
        }
    }
    println!("{:>16} {:>7} {:>6}", "phi (polished)", "starts", "seed");
    for (phi, count, seed) in optima.iter().take(12) {
        println!("{phi:>16.12} {count:>7} {seed:>6}");
    }
    let (i, climbed, phi, best) = &found[0];
    let s = structure(&opts.shape, best, &StructureTolerances::default());
    println!(
        "best: φ = {phi:.12} (seed {}, {climbed:.9} before polishing), primitive basis {}, {}, certified {}",
        opts.seed + i,
        s.primitive_basis,
        s.group.name(),
        s.certified
    );
    if let Some(record) = opts.record {
        println!("best − record = {:+.3e}", phi - record);
    }
    for &edges in &opts.polygons {
        polygon_value(&opts.shape, best, edges);
    }
    for &samples in &opts.tabulated {
        tabulated_value(&opts, best, samples);
    }
}

/// The radial function of a star body sampled at equally spaced angles,
/// read between the samples along the chord that joins them.
struct Tabulated {
    points: Vec<Vec2>,
}

impl Tabulated {
    /// Samples the contact distance of two copies of `shape`, the second
    /// turned by `turn`, along `samples` directions (bisection: the
    /// copies are taken to be free beyond their first contact).
    fn contact(shape: &Shape, turn: f64, samples: usize) -> Tabulated {
        let points = (0..samples)
            .map(|i| {
                let theta = 2.0 * PI * i as f64 / samples as f64;
                let u = Vec2::new(theta.cos(), theta.sin());
                let (mut lo, mut hi) = (0.0, 2.0 * shape.circumradius());
                for _ in 0..80 {
                    let mid = 0.5 * (lo + hi);
                    let at = u * mid;
                    if overlaps(shape, shape, &Pose::new(at.x, at.y, turn)) { lo = mid } else { hi = mid }
                }
                u * hi
            })
            .collect();
        Tabulated { points }
    }

    /// The radius of the tabulated body in the direction of `v`.
    fn radius(&self, v: Vec2) -> f64 {
        let n = self.points.len();
        let t = v.y.atan2(v.x).rem_euclid(2.0 * PI) / (2.0 * PI) * n as f64;
        let i = (t.floor() as usize).min(n - 1);
        let (p, q) = (self.points[i], self.points[(i + 1) % n]);
        let u = v / v.norm();
        cross(p, q) / cross(u, q - p)
    }
}

/// φ of the double lattice `x` against tabulated radial functions of
/// `K − K` (`same`) and `K + K` (`turned`).
fn tabulated_phi(area: f64, same: &Tabulated, turned: &Tabulated, x: &[f64; 5]) -> f64 {
    let (a, b, t) = basis(x);
    let det = cross(a, b).abs();
    if det < 1e-6 {
        return 0.0;
    }
    let mut scale: f64 = 0.0;
    for i in -6i32..=6 {
        for j in -6i32..=6 {
            let v = a * i as f64 + b * j as f64;
            if i != 0 || j != 0 {
                scale = scale.max(same.radius(v) / v.norm());
            }
            let w = v + t;
            scale = scale.max(turned.radius(w) / w.norm());
        }
    }
    2.0 * area / (scale * scale * det)
}

/// The double lattice of `packing` (two bodies turned by π from each
/// other) as the five numbers of [`double_lattice`], in the frame of body 0.
fn numbers_of(packing: &Packing) -> [f64; 5] {
    let (c, s) = (packing.angle[0].cos(), packing.angle[0].sin());
    let back = |v: Vec2| Vec2::new(c * v.x + s * v.y, -s * v.x + c * v.y);
    let a = back(packing.lattice.column(0).into_owned());
    let b = back(packing.lattice.column(1).into_owned());
    let f = packing.frac[1] - packing.frac[0];
    let along = a / a.norm();
    let (b1, b2) = (along.dot(&b) / a.norm(), cross(along, b) / a.norm());
    let alpha = a.y.atan2(a.x);
    if b2 < 0.0 { [alpha, -b1, -b2, f.x, -f.y] } else { [alpha, b1, b2, f.x, f.y] }
}

/// Optimises the double lattice against radial functions tabulated at
/// `samples` angles, from the best packing and from the first starts, and
/// prints the best φ found.
fn tabulated_value(opts: &Options, best: &Packing, samples: usize) {
    let same = Tabulated::contact(&opts.shape, 0.0, samples);
    let turned = Tabulated::contact(&opts.shape, PI, samples);
    let f = |x: &[f64; 5]| -tabulated_phi(opts.shape.area(), &same, &turned, x);
    let refine = |mut x: [f64; 5]| {
        for step in [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7] {
            x = nelder_mead(f, x, step, 2000);
        }
        -f(&x)
    };
    let from_best = refine(numbers_of(best));
    let from_starts = (0..opts.starts.min(64))
        .into_par_iter()
        .map(|i| {
            let mut rng = ChaCha8Rng::seed_from_u64(opts.seed + i);
            refine(random_numbers(&mut rng))
        })
        .reduce(|| 0.0, f64::max);
    println!(
        "tabulated at {samples} angles: φ = {from_best:.9} from the best packing, {from_starts:.9} from {} starts",
        opts.starts.min(64)
    );
}

/// Polishes the packing of the `edges`-gon with its vertices on the shape's
/// boundary from `exact` (the cell scaled up until the polygons are free),
/// and prints its φ with the polygon's area and with the shape's.
fn polygon_value(shape: &Shape, exact: &Packing, edges: usize) {
    let turning: f64 =
        shape.boundary().iter().map(|e| if let Edge::Arc(a) = e { a.sweep.abs() } else { 0.0 }).sum();
    let mut chords = Vec::new();
    for e in shape.boundary() {
        match e {
            Edge::Arc(a) => {
                let pieces = ((edges as f64 * a.sweep.abs() / turning).round() as usize).max(1);
                let start = (a.from - a.center).y.atan2((a.from - a.center).x);
                let point = |j: usize| {
                    let t = start + a.sweep * j as f64 / pieces as f64;
                    a.center + a.radius * Vec2::new(t.cos(), t.sin())
                };
                chords
                    .extend((0..pieces).map(|j| Edge::Segment(Segment { from: point(j), to: point(j + 1) })));
            }
            other => chords.push(*other),
        }
    }
    let count = chords.len();
    let polygon = match Shape::new(format!("{count}-gon"), chords, shape.spikes().to_vec()) {
        Ok(p) => p,
        Err(e) => {
            println!("{count}-gon: {e}");
            return;
        }
    };
    let scaled = |s: f64| Packing { lattice: exact.lattice * s, ..exact.clone() };
    let free = |p: &Packing| !Neighbourhood::new(p, polygon.circumradius()).any_overlap(&polygon);
    let mut s = 1.0;
    while !free(&scaled(s)) {
        s *= 1.0 + 1e-4;
    }
    let settings = Polish { max_iterations: POLISH_ITERATIONS, ..Polish::default() };
    let p = polish(&polygon, &scaled(s), &settings, |_| true).packing;
    println!(
        "{count}-gon (vertices on the boundary, area {:+.3e} relative): φ = {:.9} with its area, {:.9} with the shape's",
        polygon.area() / shape.area() - 1.0,
        p.density(polygon.area()),
        p.density(shape.area())
    );
}

/// One start: random numbers, Nelder–Mead on φ, the packing it ends at.
fn one_start(opts: &Options, rng: &mut impl Rng) -> (f64, Packing) {
    let x0 = random_numbers(rng);
    let objective = |x: &[f64; 5]| -double_lattice(&opts.shape, x).0;
    let x = nelder_mead(objective, x0, 0.05, opts.evals);
    let (phi, packing) = double_lattice(&opts.shape, &x);
    (phi, packing)
}

/// Five random numbers of a double lattice.
fn random_numbers(rng: &mut impl Rng) -> [f64; 5] {
    [
        rng.random_range(0.0..PI),
        rng.random_range(-0.5..0.5),
        rng.random_range(0.5..2.5),
        rng.random_range(0.0..1.0),
        rng.random_range(0.0..1.0),
    ]
}

/// The basis vectors and the offset of the turned body of the double
/// lattice `x`, up to scale.
fn basis(x: &[f64; 5]) -> (Vec2, Vec2, Vec2) {
    let [alpha, b1, b2, f1, f2] = *x;
    let (c, s) = (alpha.cos(), alpha.sin());
    let a = Vec2::new(c, s);
    let b = Vec2::new(c * b1 - s * b2, s * b1 + c * b2);
    (a, b, a * f1 + b * f2)
}

/// The densest packing with the double lattice `x` up to scale, and its φ.
fn double_lattice(shape: &Shape, x: &[f64; 5]) -> (f64, Packing) {
    let (a, b, _) = basis(x);
    let unit = Matrix2::new(a.x, b.x, a.y, b.y);
    let frac = vec![Vec2::zeros(), Vec2::new(x[3].rem_euclid(1.0), x[4].rem_euclid(1.0))];
    let at = |scale: f64| Packing { lattice: unit * scale, frac: frac.clone(), angle: vec![0.0, PI] };
    let det = unit.determinant().abs();
    if det < 1e-6 {
        return (0.0, at(1.0));
    }
    let free = |scale: f64| !Neighbourhood::new(&at(scale), shape.circumradius()).any_overlap(shape);
    // φ = 1 bounds the scale below; far enough apart bounds it above.
    let mut lo = (2.0 * shape.area() / det).sqrt();
    let mut hi = lo.max(1.0);
    while !free(hi) {
        hi *= 2.0;
    }
    if free(lo) {
        hi = lo;
    }
    while hi - lo > SCALE_TOLERANCE * hi {
        let mid = 0.5 * (lo + hi);
        if free(mid) { hi = mid } else { lo = mid }
    }
    let packing = at(hi);
    (packing.density(shape.area()), packing)
}

/// Minimises `f` from `x0` by the Nelder–Mead simplex method (reflection 1,
/// expansion 2, contraction ½, shrink ½), with a first simplex of edge
/// `step`, for at most `evals` evaluations.
fn nelder_mead(f: impl Fn(&[f64; 5]) -> f64, x0: [f64; 5], step: f64, evals: usize) -> [f64; 5] {
    let mut simplex: Vec<([f64; 5], f64)> = vec![(x0, f(&x0))];
    for k in 0..5 {
        let mut x = x0;
        x[k] += step;
        simplex.push((x, f(&x)));
    }
    let mut used = 6;
    let along = |from: &[f64; 5], to: &[f64; 5], t: f64| -> [f64; 5] {
        std::array::from_fn(|k| from[k] + t * (to[k] - from[k]))
    };
    while used < evals {
        simplex.sort_by(|p, q| p.1.total_cmp(&q.1));
        let centroid: [f64; 5] =
            std::array::from_fn(|k| simplex[..5].iter().map(|p| p.0[k]).sum::<f64>() / 5.0);
        let worst = simplex[5];
        let reflected = along(&centroid, &worst.0, -1.0);
        let fr = f(&reflected);
        used += 1;
        if fr < simplex[0].1 {
            let expanded = along(&centroid, &worst.0, -2.0);
            let fe = f(&expanded);
            used += 1;
            simplex[5] = if fe < fr { (expanded, fe) } else { (reflected, fr) };
        } else if fr < simplex[4].1 {
            simplex[5] = (reflected, fr);
        } else {
            let contracted = if fr < worst.1 {
                along(&centroid, &reflected, 0.5)
            } else {
                along(&centroid, &worst.0, 0.5)
            };
            let fc = f(&contracted);
            used += 1;
            if fc < worst.1.min(fr) {
                simplex[5] = (contracted, fc);
            } else {
                let best = simplex[0].0;
                for p in simplex.iter_mut().skip(1) {
                    p.0 = along(&best, &p.0, 0.5);
                    p.1 = f(&p.0);
                }
                used += 5;
            }
        }
    }
    simplex.sort_by(|p, q| p.1.total_cmp(&q.1));
    simplex[0].0
}

fn parse(args: Vec<String>) -> Result<Options, String> {
    let mut it = args.into_iter();
    let family = it.next().ok_or("no shape given")?;
    let param = it.next().ok_or(format!("{family} needs a parameter (name=value)"))?;
    let (name, value) = param.split_once('=').ok_or(format!("{param}: expected name=value"))?;
    let number = |v: &str| v.parse::<f64>().map_err(|e| format!("{v}: {e}"));
    let shape = match (family.as_str(), name) {
        ("regular_polygon", "n") => {
            families::regular_polygon(value.parse().map_err(|e| format!("{value}: {e}"))?)
        }
        ("fat_cross", "w") => families::fat_cross(number(value)?),
        ("curved_triangle", "k") => families::curved_triangle(number(value)?),
        ("curved_triangle", "k_prime") => {
            families::curved_triangle_k_from_k_prime(number(value)?).and_then(families::curved_triangle)
        }
        ("moon", "k") => families::moon(number(value)?),
        _ => return Err(format!("unknown shape {family} {name}")),
    }
    .map_err(|e| e.to_string())?;
    let mut opts = Options {
        shape,
        shape_name: format!("{family} {param}"),
        starts: 400,
        seed: 1,
        evals: 800,
        record: None,
        polygons: Vec::new(),
        tabulated: Vec::new(),
    };
    while let Some(flag) = it.next() {
        let value = it.next().ok_or(format!("{flag} needs a value"))?;
        let bad = |e: &dyn std::fmt::Display| format!("{flag} {value}: {e}");
        match flag.as_str() {
            "--starts" => opts.starts = value.parse().map_err(|e| bad(&e))?,
            "--seed" => opts.seed = value.parse().map_err(|e| bad(&e))?,
            "--evals" => opts.evals = value.parse().map_err(|e| bad(&e))?,
            "--record" => opts.record = Some(value.parse().map_err(|e| bad(&e))?),
            "--tabulated" => {
                opts.tabulated =
                    value.split(',').map(|v| v.parse().map_err(|e| bad(&e))).collect::<Result<_, _>>()?
            }
            "--polygons" => {
                opts.polygons =
                    value.split(',').map(|v| v.parse().map_err(|e| bad(&e))).collect::<Result<_, _>>()?
            }
            _ => return Err(format!("unknown option {flag}")),
        }
    }
    if opts.starts == 0 || opts.evals < 6 {
        return Err("--starts must be at least 1 and --evals at least 6".into());
    }
    Ok(opts)
}
