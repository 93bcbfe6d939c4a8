//! Regression tests for inputs that used to give results that are not
//! numbers, never return, or exhaust memory: each ends in a named error or
//! a finite result.

use densest_billiards::{
    BilliardsError, Container, MAX_DISKS, MAX_RATE, MIN_RATE, Params, Simulation, Start, StopReason, pack,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn rng() -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(0)
}

/// The name of the parameter an error refuses, if it is a parameter error.
fn refused(e: BilliardsError) -> &'static str {
    match e {
        BilliardsError::InvalidParameter { name, .. } => name,
        other => panic!("not a parameter error: {other}"),
    }
}

#[test]
fn zero_max_collisions_is_a_named_error_not_phi_inf() {
    let params = Params { max_collisions: 0, ..Params::new(Container::Torus { aspect: 1.0 }, 100) };
    assert_eq!(refused(pack(&params, &mut rng(), &mut ()).unwrap_err()), "max_collisions");
}

#[test]
fn one_collision_gives_a_finite_packing() {
    let params = Params { max_collisions: 1, ..Params::new(Container::Torus { aspect: 1.0 }, 100) };
    let p = pack(&params, &mut rng(), &mut ()).unwrap();
    assert_eq!(p.stop, StopReason::CollisionLimit);
    assert!(p.phi.is_finite() && p.phi > 0.0, "phi {}", p.phi);
    assert!(p.disks.iter().all(|d| d.r.is_finite() && d.r > 0.0));
}

#[test]
fn a_simulation_finished_before_any_growth_has_density_zero() {
    let params = Params::new(Container::Square, 20);
    let mut sim = Simulation::new(&params, &mut rng()).unwrap();
    let p = sim.finish(StopReason::Observer);
    assert_eq!(p.phi, 0.0);
    assert_eq!(p.disks.len(), 20);
    assert!(p.disks.iter().all(|d| d.r == 0.0 && d.x.is_finite() && d.y.is_finite()));
    assert!(p.contacts.is_empty());
    assert_eq!(p.rattlers.len(), 20);
}

#[test]
fn rates_outside_the_documented_range_are_refused() {
    for rate in [1e308, 1e200, MAX_RATE * 1.01, MIN_RATE / 2.0, 0.0, -1.0, f64::NAN, f64::INFINITY] {
        let params = Params { rate, ..Params::new(Container::Torus { aspect: 1.0 }, 100) };
        let e = Simulation::new(&params, &mut rng()).unwrap_err();
        assert_eq!(refused(e), "rate", "rate {rate}");
    }
}

#[test]
fn the_fastest_accepted_rate_runs_to_a_finite_packing() {
    let params = Params { rate: MAX_RATE, ..Params::new(Container::Torus { aspect: 1.0 }, 60) };
    let p = pack(&params, &mut rng(), &mut ()).unwrap();
    assert_eq!(p.stop, StopReason::Jammed);
    assert!(p.phi.is_finite() && p.phi > 0.7 && p.phi < 0.91, "phi {}", p.phi);
}

#[test]
fn every_parameter_error_names_its_parameter() {
    let base = Params::new(Container::Square, 30);
    let cases: Vec<(Params, &str)> = vec![
        (Params { n: 0, ..base.clone() }, "n"),
        (Params { n: MAX_DISKS + 1, ..base.clone() }, "n"),
        (Params { stop_growth: -1.0, ..base.clone() }, "stop"),
        (Params { stop_growth: f64::NAN, ..base.clone() }, "stop"),
        (Params { enlarge: 11.0, ..base.clone() }, "enlarge"),
        (Params { enlarge: f64::NAN, ..base.clone() }, "enlarge"),
        (Params { container: Container::Torus { aspect: 0.0 }, ..base.clone() }, "aspect"),
        (Params { container: Container::Strip { aspect: 1e4 }, ..base.clone() }, "aspect"),
        (
            Params {
                start: Start::Positions { positions: vec![[0.5, 0.5]; 30], shrink: 0.0 },
                ..base.clone()
            },
            "shrink",
        ),
        (
            Params {
                start: Start::Positions { positions: vec![[0.5, 0.5]; 30], shrink: 2.0 },
                ..base.clone()
            },
            "shrink",
        ),
    ];
    for (params, name) in cases {
        assert_eq!(params.validate().map_err(refused), Err(name), "{params:?}");
        assert_eq!(refused(Simulation::new(&params, &mut rng()).unwrap_err()), name);
    }
    assert_eq!(base.validate(), Ok(()));
}

#[test]
fn too_many_disks_are_refused_before_anything_is_allocated() {
    // Refused by the documented limit at once (allocating 1e7 disks' state
    // and drawing their positions would take seconds and gigabytes).
    let params = Params::new(Container::Torus { aspect: 1.0 }, MAX_DISKS + 1);
    let start = std::time::Instant::now();
    assert_eq!(refused(Simulation::new(&params, &mut rng()).unwrap_err()), "n");
    assert!(start.elapsed().as_secs_f64() < 1.0);
}

#[test]
fn a_given_start_of_300_000_disks_is_set_up_in_linear_time() {
    // Regression: the starting radius of given centres was the minimum over
    // all pairs, about 142 s for 100,000 disks (hours for this many); from
    // the cell grid it is a second or two. The bound is far from both.
    let container = Container::Torus { aspect: 1.0 };
    let positions = densest_billiards::start::hex_rows(&container, 500, 600);
    let params =
        Params { start: Start::Positions { positions, shrink: 0.9 }, ..Params::new(container, 300_000) };
    let start = std::time::Instant::now();
    let mut sim = Simulation::new(&params, &mut rng()).unwrap();
    sim.step(1).unwrap();
    assert_eq!(sim.collisions(), 1);
    let elapsed = start.elapsed().as_secs_f64();
    assert!(elapsed < 60.0, "set-up and first collision took {elapsed:.1} s");
}
