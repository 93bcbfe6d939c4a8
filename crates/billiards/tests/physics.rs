//! Physics checks of the packer on the paper's small cases (a few seconds in
//! all), plus the full targets behind `--ignored`.

use densest_billiards::{Container, Params, Start, pack, start};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn best_of(params: &Params, seeds: u64) -> f64 {
    (0..seeds)
        .map(|s| pack(params, &mut ChaCha8Rng::seed_from_u64(s), &mut ()).expect("runs").phi)
        .fold(0.0, f64::max)
}

#[test]
fn ten_disks_in_the_square_reach_the_known_optimum() {
    // About a third of the seeds end at the optimum (the others at 0.686032).
    let params = Params { rate: 0.01, ..Params::new(Container::Square, 10) };
    let phi = best_of(&params, 8);
    assert!((phi - 0.690035785264).abs() < 1e-9, "{phi}");
}

#[test]
fn sixteen_disks_in_the_triangle_have_33_contacts_at_the_optimum() {
    let params = Params { rate: 0.01, ..Params::new(Container::Triangle, 16) };
    let best = (0..4)
        .map(|s| pack(&params, &mut ChaCha8Rng::seed_from_u64(s), &mut ()).expect("runs"))
        .max_by(|a, b| a.phi.total_cmp(&b.phi))
        .expect("four runs");
    assert!((best.phi - 0.718174807623).abs() < 1e-9, "{}", best.phi);
    assert_eq!(best.contacts.len(), 33);
    assert!(best.polished);
}

#[test]
fn perfect_hexagonal_start_in_the_periodic_hexagon_stays_perfect() {
    let positions = start::hexagon_lattice(4);
    let params = Params {
        rate: 0.01,
        start: Start::Positions { positions, shrink: 0.99 },
        ..Params::new(Container::Hexagon, 48)
    };
    let p = pack(&params, &mut ChaCha8Rng::seed_from_u64(0), &mut ()).expect("runs");
    let hex = std::f64::consts::PI / 12f64.sqrt();
    assert!((p.phi - hex).abs() < 1e-9, "{}", p.phi);
    // Every disk has six neighbours: 48 · 6 / 2 contacts.
    assert_eq!(p.contacts.len(), 144);
    assert!(p.rattlers.is_empty());
}

#[test]
fn packings_never_overlap_and_respect_the_walls() {
    for c in [Container::Circle, Container::Strip { aspect: 0.5 }, Container::Torus { aspect: 0.8 }] {
        let params = Params { rate: 0.1, ..Params::new(c, 30) };
        let p = pack(&params, &mut ChaCha8Rng::seed_from_u64(5), &mut ()).expect("runs");
        let frame = c.frame();
        for (i, a) in p.disks.iter().enumerate() {
            assert!(c.contains([a.x, a.y], a.r * (1.0 - 1e-12)) || c.is_periodic(), "{c}: disk {i} leaves");
            for b in &p.disks[..i] {
                let d = frame.min_image([b.x - a.x, b.y - a.y]);
                let dist = (d[0] * d[0] + d[1] * d[1]).sqrt();
                assert!(dist >= (a.r + b.r) * (1.0 - 1e-12), "{c}: overlap {dist} < {}", a.r + b.r);
            }
        }
        assert!(p.phi > 0.6, "{c}: {}", p.phi);
    }
}

#[test]
fn same_seed_same_packing() {
    let params = Params { rate: 0.1, ..Params::new(Container::Torus { aspect: 1.0 }, 40) };
    let a = pack(&params, &mut ChaCha8Rng::seed_from_u64(9), &mut ()).expect("runs");
    let b = pack(&params, &mut ChaCha8Rng::seed_from_u64(9), &mut ()).expect("runs");
    assert_eq!(a, b);
}

#[test]
#[ignore = "the issue's full target: about 10 s per case on one core"]
fn issue_targets_best_of_eight_seeds() {
    for (c, n, target) in [
        (Container::Square, 10, 0.690035785264),
        (Container::Triangle, 16, 0.718174807623),
        (Container::Torus { aspect: 1.0 }, 56, 0.898059591),
    ] {
        let phi = best_of(&Params::new(c, n), 8);
        assert!((phi - target).abs() <= 1e-6, "{c}, {n} disks: {phi} vs {target}");
    }
}
