//! Instruction counts per `overlaps` call, for A/B decisions on a shared
//! (noisy) machine: wall-clock time there is unreliable, callgrind's counts
//! are not.
//!
//! - `counts gen DIR` writes the uniform, near-contact (1e-6) and tight
//!   (1e-11 of the touching distance) pose sets of every family pair of the
//!   `overlap` bench to `DIR`, so that both sides of an A/B comparison see
//!   the same poses;
//! - `counts run DIR PAIR KIND WHO` runs one set once through `overlaps`
//!   (`WHO = densest`) or parry (`WHO = parry`, a polygon or the cross with
//!   itself) inside a function that callgrind collects alone:
//!   `valgrind --tool=callgrind --toggle-collect='*run_batch*' counts run DIR 1 near densest`;
//! - `counts time DIR PAIR KIND [PASSES [parry]]` prints the fastest pass in
//!   ns per call (of `overlaps`, or of parry);
//! - `counts decide DIR` prints every decision on every set, both argument
//!   orders, for diffing two builds.
//!
//! `crates/shapes/benches/counts.sh DIR` runs every set under callgrind and
//! prints the instructions per call.

mod common;

use common::{BATCH, Raw, near_poses, near_poses_at, pairs, parry_shape, shapes, uniform_poses};
use densest_shapes::{Pose, Shape, overlaps};
use parry2d_f64::na::{Isometry2, Vector2};
use parry2d_f64::query::intersection_test;
use parry2d_f64::shape::SharedShape;
use std::hint::black_box;
use std::path::Path;

fn file(dir: &Path, pair: usize, kind: &str) -> std::path::PathBuf {
    dir.join(format!("{pair}_{kind}.txt"))
}

fn generate(dir: &Path) {
    std::fs::create_dir_all(dir).unwrap();
    let shapes = shapes();
    for (n, (i, j)) in pairs().into_iter().enumerate() {
        let (a, b) = (&shapes[i].1, &shapes[j].1);
        let sets = [
            ("uniform", uniform_poses(a, b, 1000 + n as u64)),
            ("near", near_poses(a, b, 2000 + n as u64)),
            // 1e-11 of the touching distance: ten times the contact
            // tolerance, for `decide` only.
            ("tight", near_poses_at(a, b, 3000 + n as u64, 1e-11)),
        ];
        for (kind, raw) in sets {
            let text: String = raw.iter().map(|(x, y, t)| format!("{x:e} {y:e} {t:e}\n")).collect();
            std::fs::write(file(dir, n, kind), text).unwrap();
        }
        let name =
            if i == j { shapes[i].0.to_string() } else { format!("{} | {}", shapes[i].0, shapes[j].0) };
        println!("{n}\t{name}");
    }
}

fn read(dir: &Path, pair: usize, kind: &str) -> Vec<Raw> {
    let text = std::fs::read_to_string(file(dir, pair, kind)).unwrap();
    text.lines()
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|s| s.parse().unwrap()).collect();
            (v[0], v[1], v[2])
        })
        .collect()
}

/// The pose of `a` seen from `b`.
fn inverse(p: &Pose) -> Pose {
    let (c, s) = (p.cos, p.sin);
    let o = p.offset;
    Pose { offset: densest_shapes::Vec2::new(-(c * o.x + s * o.y), s * o.x - c * o.y), cos: c, sin: -s }
}

#[inline(never)]
fn run_batch_densest(a: &Shape, b: &Shape, poses: &[Pose]) -> usize {
    poses.iter().filter(|p| overlaps(a, b, black_box(p))).count()
}

#[inline(never)]
fn run_batch_parry(shape: &SharedShape, isos: &[Isometry2<f64>]) -> usize {
    let id = Isometry2::identity();
    isos.iter()
        .filter(|iso| intersection_test(&id, shape.as_ref(), black_box(iso), shape.as_ref()).unwrap())
        .count()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    match args.first().map(String::as_str) {
        Some("gen") => generate(Path::new(&args[1])),
        Some("run") => {
            let dir = Path::new(&args[1]);
            let pair: usize = args[2].parse().unwrap();
            let kind = &args[3];
            let raw = read(dir, pair, kind);
            assert_eq!(raw.len(), BATCH);
            let shapes = shapes();
            let (i, j) = pairs()[pair];
            let hits = if args[4] == "parry" {
                // As in the overlap bench: parry only on a shape with itself.
                let Some(shape) = parry_shape(shapes[i].0, &shapes[i].1).filter(|_| i == j) else { return };
                let isos: Vec<Isometry2<f64>> =
                    raw.iter().map(|&(x, y, t)| Isometry2::new(Vector2::new(x, y), t)).collect();
                run_batch_parry(&shape, &isos)
            } else {
                let poses: Vec<Pose> = raw.iter().map(|&(x, y, t)| Pose::new(x, y, t)).collect();
                run_batch_densest(&shapes[i].1, &shapes[j].1, &poses)
            };
            println!("{hits}");
        }
        Some("time") => {
            // The fastest of many passes over one set, in ns per call: on a
            // shared machine the minimum is the least disturbed estimate.
            let dir = Path::new(&args[1]);
            let pair: usize = args[2].parse().unwrap();
            let passes: usize = args.get(4).map_or(300, |s| s.parse().unwrap());
            let raw = read(dir, pair, &args[3]);
            let shapes = shapes();
            let (i, j) = pairs()[pair];
            let poses: Vec<Pose> = raw.iter().map(|&(x, y, t)| Pose::new(x, y, t)).collect();
            let isos: Vec<Isometry2<f64>> =
                raw.iter().map(|&(x, y, t)| Isometry2::new(Vector2::new(x, y), t)).collect();
            let parry = args.get(5).is_some_and(|w| w == "parry");
            let shape = parry_shape(shapes[i].0, &shapes[i].1).filter(|_| i == j);
            if parry && shape.is_none() {
                return;
            }
            let mut best = f64::INFINITY;
            for _ in 0..passes {
                let start = std::time::Instant::now();
                match (&shape, parry) {
                    (Some(shape), true) => black_box(run_batch_parry(shape, &isos)),
                    _ => black_box(run_batch_densest(&shapes[i].1, &shapes[j].1, &poses)),
                };
                best = best.min(start.elapsed().as_secs_f64() * 1e9 / poses.len() as f64);
            }
            println!("{best:.1}");
        }
        Some("decide") => {
            // Every decision of `overlaps` on every stored pose, one line
            // per set: for checking that a change keeps them all.
            let dir = Path::new(&args[1]);
            let shapes = shapes();
            for (n, (i, j)) in pairs().into_iter().enumerate() {
                for kind in ["uniform", "near", "tight"] {
                    let bits: String = read(dir, n, kind)
                        .iter()
                        .map(|&(x, y, t)| {
                            let p = Pose::new(x, y, t);
                            let ab = overlaps(&shapes[i].1, &shapes[j].1, &p);
                            let ba = overlaps(&shapes[j].1, &shapes[i].1, &inverse(&p));
                            char::from(b'0' + ab as u8 + 2 * ba as u8)
                        })
                        .collect();
                    println!("{n} {kind} {bits}");
                }
            }
        }
        _ => eprintln!(
            "usage: counts gen DIR | counts run DIR PAIR uniform|near densest|parry | counts decide DIR"
        ),
    }
}
