//! The structure of known packings: Table I of Atkinson, Jiao & Torquato
//! (2012) where the packing can be built by a short search, and lattices
//! seen through supercells.

use densest_asc::{
    Packing, PlaneGroup, Schedule, Silent, Stage, StartKind, Structure, StructureTolerances, random_start,
    search_from_random, structure, supercells,
};
use densest_shapes::{Shape, families};
use rand::SeedableRng;

/// A short search and the polish: a jammed packing of `n` particles.
fn jammed(shape: &Shape, n: usize, seed: u64) -> Packing {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let main = Stage { max_cycles: 1500, moves_per_particle: 50, ..Stage::default() };
    let schedule = Schedule { quenches: 1, main, fine_tune: None, ..Schedule::default() };
    search_from_random(shape, n, 0.2, &schedule, &mut rng, &mut Silent).best
}

fn of(shape: &Shape, packing: &Packing) -> Structure {
    structure(shape, packing, &StructureTolerances::default())
}

#[test]
fn pentagon_double_lattice_is_pmg_with_two_particles() {
    let pent = families::regular_polygon(5).unwrap();
    let p = jammed(&pent, 2, 1);
    assert!((p.density(pent.area()) - (5.0 - 5f64.sqrt()) / 3.0).abs() < 1e-12);
    let s = of(&pent, &p);
    // Table I: convex, not centrally symmetric, centrally symmetric basis, N = 2.
    assert_eq!((s.convex, s.centrally_symmetric_particle, s.centrally_symmetric_basis), (true, false, true));
    // Its group holds the 2-fold rotation of a double lattice, and more: the
    // lattice is rectangular, with a mirror along one side (through the
    // pentagons' own mirror axes) and a glide along the other.
    assert_eq!((s.basis, s.primitive_basis, s.group), (2, 2, PlaneGroup::Pmg));
    assert!(s.certified, "residual {}", s.residual);
    assert_eq!(s.rattlers, 0);
    assert!(s.contacts_per_particle >= 3.0, "{}", s.contacts_per_particle);
}

#[test]
fn octagon_lattice_in_a_four_particle_cell_has_primitive_basis_one() {
    let oct = families::regular_polygon(8).unwrap();
    let p = jammed(&oct, 1, 1);
    let exact = (4.0 + 4.0 * 2f64.sqrt()) / (5.0 + 4.0 * 2f64.sqrt());
    assert!((p.density(oct.area()) - exact).abs() < 1e-12);
    let one = of(&oct, &p);
    // Table I: convex, centrally symmetric particle and basis, N = 1.
    assert_eq!(
        (one.convex, one.centrally_symmetric_particle, one.centrally_symmetric_basis),
        (true, true, true)
    );
    assert!(one.certified, "residual {}", one.residual);
    for four in supercells(&p, 4) {
        let s = of(&oct, &four);
        assert_eq!((s.basis, s.primitive_basis, s.group), (4, 1, one.group));
        assert_eq!(s.contacts_per_particle, one.contacts_per_particle);
        assert!(s.certified, "residual {}", s.residual);
    }
}

#[test]
fn fat_cross_lattice_in_a_four_particle_cell_has_primitive_basis_one() {
    let cross = families::fat_cross(0.3).unwrap();
    let p = jammed(&cross, 1, 2);
    let s = of(&cross, &supercells(&p, 4)[3]);
    // Table I: concave, centrally symmetric particle and basis, N = 1.
    assert_eq!((s.convex, s.centrally_symmetric_particle, s.centrally_symmetric_basis), (false, true, true));
    assert_eq!((s.basis, s.primitive_basis), (4, 1));
    assert_eq!(s.group.rotation_order() % 2, 0, "{}", s.group);
}

#[test]
fn curved_triangle_double_lattice_is_p2() {
    // Table I: the curved triangles' 2-particle packings are double lattices.
    let tri = families::curved_triangle(0.3).unwrap();
    let p = jammed(&tri, 2, 2);
    let s = of(&tri, &p);
    assert_eq!((s.convex, s.centrally_symmetric_particle, s.centrally_symmetric_basis), (true, false, true));
    assert_eq!((s.primitive_basis, s.group), (2, PlaneGroup::P2));
}

#[test]
fn a_lattice_of_pentagons_has_no_two_fold_rotation() {
    let pent = families::regular_polygon(5).unwrap();
    let s = of(&pent, &jammed(&pent, 1, 3));
    assert_eq!(s.group.rotation_order(), 1, "{}", s.group);
    assert!(!s.centrally_symmetric_basis);
    assert!(s.certified, "residual {}", s.residual);
}

#[test]
fn a_search_stopped_short_of_the_polish_is_not_certified() {
    let pent = families::regular_polygon(5).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let main = Stage { max_cycles: 300, moves_per_particle: 50, ..Stage::default() };
    let schedule = Schedule { quenches: 1, main, fine_tune: None, polish: None, ..Schedule::default() };
    let out = search_from_random(&pent, 2, 0.2, &schedule, &mut rng, &mut Silent);
    let s = of(&pent, &out.best);
    assert!(!s.certified, "residual {}", s.residual);
}

#[test]
fn a_dilute_random_packing_is_not_jammed() {
    let pent = families::regular_polygon(5).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    let s = of(&pent, &random_start(&pent, 3, 0.1, &mut rng));
    assert_eq!((s.primitive_basis, s.group, s.rattlers), (3, PlaneGroup::P1, 3));
    assert_eq!(s.contacts_per_particle, 0.0);
    assert!(!s.certified && s.residual < -0.1, "residual {}", s.residual);
}

#[test]
fn moon_double_lattice_has_a_centrally_symmetric_basis() {
    // Table I: for moons the centrally symmetric basis depends on k; the
    // k = 0.5 optimum is a double lattice (Table IV, D1).
    let moon = families::moon(0.5).unwrap();
    // Quenched from inverted pairs with paired rotations: a double lattice.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let main = Stage { max_cycles: 1500, moves_per_particle: 50, paired_rotations: true, ..Stage::default() };
    let schedule = Schedule {
        quenches: 1,
        starts: StartKind::InvertedPairs,
        main,
        fine_tune: None,
        ..Schedule::default()
    };
    let p = search_from_random(&moon, 2, 0.2, &schedule, &mut rng, &mut Silent).best;
    // Table IV's D1 double lattice at k = 0.5 (the seed tables: 0.928675).
    assert!(p.density(moon.area()) > 0.9286, "{}", p.density(moon.area()));
    let s = of(&moon, &p);
    assert_eq!((s.centrally_symmetric_particle, s.centrally_symmetric_basis), (false, true));
    assert_eq!((s.primitive_basis, s.group.rotation_order()), (2, 2), "{}", s.group);
    assert!(s.certified, "residual {}", s.residual);
}
