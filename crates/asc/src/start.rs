//! Initial packings: dilute random ones, or a given one.

use crate::packing::{Neighbourhood, Packing, SEARCH_TOLERANCE};
use crate::symmetry::PointGroup;
use densest_shapes::{Shape, Vec2};
use densest_space::wrap_unit;
use nalgebra::Matrix2;
use rand::Rng;
use std::f64::consts::{PI, TAU};

/// Tolerance (relative to the circumradius) of the shape's point group
/// for [`StartKind::Spread`].
const SYMMETRY_TOLERANCE: f64 = 1e-7;

/// How the random starts of the quenches are made.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum StartKind {
    /// Every particle at an independent random position and angle.
    #[default]
    Random,
    /// Random positions, particles in pairs `(0, 1), (2, 3), …` whose
    /// second is the first turned by π, so an even basis starts as a double
    /// lattice (a packing with points of inversion symmetry); an odd last
    /// particle is random. The quench rotates the pairs together
    /// ([`crate::Stage::paired_rotations`]).
    InvertedPairs,
    /// A quench of one particle per cell first (a lattice packing); then
    /// `N` copies of it side by side along one lattice vector (the two
    /// vectors in turn, from quench to quench), every second copy turned by
    /// π, the cell stretched along that vector only until nothing overlaps:
    /// rows of the lattice packing keep their contacts along the other
    /// vector, and neighbouring rows face opposite ways. The quench rotates
    /// the pairs together.
    InvertedLattice,
    /// Quenches alternate between `InvertedLattice` (first, third, …) and
    /// `Random` (second, fourth, …), so both kinds of structure are tried.
    Alternate,
    /// Random positions; particle `i` of `N` turned from particle 0 by
    /// `i · 2π / (k N)`, for a shape with `k`-fold rotational symmetry: the
    /// orientations are spread evenly over the shape's period `2π / k`.
    /// For odd `k` and even `N`, particles `i` and `i + N/2` differ by
    /// `π / k`, the same as by `π`, so the start holds inverted pairs
    /// (`N = 2` is [`StartKind::InvertedPairs`]); for a shape without
    /// rotational symmetry (`k = 1`) the turns are those of an `N`-fold
    /// rotation. The quench turns all particles together, keeping the
    /// spread.
    Spread,
}

impl StartKind {
    /// The kind the `q`-th start (from 0) of a seed uses.
    pub fn for_start(self, q: usize) -> StartKind {
        match self {
            StartKind::Alternate if q.is_multiple_of(2) => StartKind::InvertedLattice,
            StartKind::Alternate => StartKind::Random,
            other => other,
        }
    }
}

/// `n` copies of the one-particle (lattice) packing `single`, side by side
/// along lattice vector `axis` (0 or 1), every second copy turned by π; the
/// cell is stretched along `axis` only (by factors of 1.1) until no two
/// particles overlap. See [`StartKind::InvertedLattice`].
pub(crate) fn inverted_copies(shape: &Shape, single: &Packing, n: usize, axis: usize) -> Packing {
    assert!(single.len() == 1 && axis < 2 && n >= 1);
    let radius = shape.circumradius();
    let (f0, a0) = (single.frac[0], single.angle[0]);
    let mut stretch = 1.0;
    loop {
        let mut lattice = single.lattice;
        let column = lattice.column(axis) * (n as f64 * stretch);
        lattice.set_column(axis, &column);
        let mut packing = Packing { lattice, frac: Vec::with_capacity(n), angle: Vec::with_capacity(n) };
        for i in 0..n {
            let mut f = f0;
            f[axis] = (f0[axis] + i as f64) / n as f64;
            packing.frac.push(wrap_unit(f));
            let turn = if i % 2 == 1 { PI } else { 0.0 };
            packing.angle.push((a0 + turn).rem_euclid(TAU));
        }
        if stretch > 1e6 || !Neighbourhood::new(&packing, radius).any_overlap_within(shape, SEARCH_TOLERANCE)
        {
            return packing;
        }
        stretch *= 1.1;
    }
}

/// A random, overlap-free packing of `n` particles in a square cell of
/// density about `phi` (lower if particles must be spread further).
/// Particles are dropped one at a time at random positions and angles; the
/// cell grows if one cannot be placed.
pub fn random_start<R: Rng>(shape: &Shape, n: usize, phi: f64, rng: &mut R) -> Packing {
    random_start_with(shape, n, phi, StartKind::Random, rng)
}

/// [`random_start`] with the orientations drawn as `kind` says
/// (`InvertedPairs` or `Spread`; every other kind counts as `Random` here).
pub(crate) fn random_start_with<R: Rng>(
    shape: &Shape,
    n: usize,
    phi: f64,
    kind: StartKind,
    rng: &mut R,
) -> Packing {
    let radius = shape.circumradius();
    let spread = match kind {
        StartKind::Spread => TAU / (PointGroup::of(shape, SYMMETRY_TOLERANCE).rotations * n) as f64,
        _ => 0.0,
    };
    // A cell side of at least 2R keeps a particle clear of its own images.
    let mut side = (n as f64 * shape.area() / phi).sqrt().max(2.0 * radius * 1.01);
    loop {
        let lattice = Matrix2::new(side, 0.0, 0.0, side);
        let mut packing = Packing { lattice, frac: Vec::with_capacity(n), angle: Vec::with_capacity(n) };
        let mut placed_all = true;
        for i in 0..n {
            let inverted = kind == StartKind::InvertedPairs && i % 2 == 1;
            let mut placed = false;
            for _ in 0..1000 {
                let f = Vec2::new(rng.random::<f64>(), rng.random::<f64>());
                let a = if inverted {
                    (packing.angle[i - 1] + PI).rem_euclid(TAU)
                } else if kind == StartKind::Spread && i > 0 {
                    (packing.angle[0] + i as f64 * spread).rem_euclid(TAU)
                } else {
                    rng.random::<f64>() * TAU
                };
                packing.frac.push(f);
                packing.angle.push(a);
                let near = Neighbourhood::new(&packing, radius);
                let p = near.position(i);
                let (c, s) = near.rotation(i);
                if !near.particle_overlaps(shape, i, p, c, s) {
                    placed = true;
                    break;
                }
                packing.frac.pop();
                packing.angle.pop();
            }
            if !placed {
                placed_all = false;
                break;
            }
        }
        if placed_all {
            return packing;
        }
        side *= 1.2;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use densest_shapes::families;
    use rand::SeedableRng;

    #[test]
    fn inverted_copies_are_overlap_free_and_face_opposite_ways() {
        let crescent = families::moon(-0.8).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let single = random_start(&crescent, 1, 0.5, &mut rng);
        for axis in 0..2 {
            let p = inverted_copies(&crescent, &single, 4, axis);
            assert_eq!(p.len(), 4);
            assert!(!Neighbourhood::new(&p, crescent.circumradius()).any_overlap(&crescent));
            for i in [1, 3] {
                let turn = (p.angle[i] - p.angle[i - 1]).rem_euclid(std::f64::consts::TAU);
                assert!((turn - std::f64::consts::PI).abs() < 1e-12, "pair {i}: {turn}");
            }
            // The vector the copies do not lie along is kept.
            let other = 1 - axis;
            assert_eq!(p.lattice.column(other), single.lattice.column(other));
        }
    }

    #[test]
    fn inverted_pairs_start_turned_by_pi() {
        let crescent = families::moon(-0.8).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let p = random_start_with(&crescent, 3, 0.2, StartKind::InvertedPairs, &mut rng);
        let turn = (p.angle[1] - p.angle[0]).rem_euclid(std::f64::consts::TAU);
        assert!((turn - std::f64::consts::PI).abs() < 1e-12);
        assert!(!Neighbourhood::new(&p, crescent.circumradius()).any_overlap(&crescent));
        assert_eq!(StartKind::Alternate.for_start(0), StartKind::InvertedLattice);
        assert_eq!(StartKind::Alternate.for_start(1), StartKind::Random);
    }

    #[test]
    fn spread_starts_turn_by_the_period_over_n() {
        // (shape, rotation order k): turns of 2π / (k N) from particle 0.
        let cases = [(families::curved_triangle(0.3).unwrap(), 3), (families::moon(-0.5).unwrap(), 1)];
        for (shape, k) in cases {
            for n in [2, 3, 4] {
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
                let p = random_start_with(&shape, n, 0.2, StartKind::Spread, &mut rng);
                assert!(!Neighbourhood::new(&p, shape.circumradius()).any_overlap(&shape));
                for i in 1..n {
                    let turn = (p.angle[i] - p.angle[0]).rem_euclid(TAU);
                    let want = i as f64 * TAU / (k * n) as f64;
                    assert!((turn - want).abs() < 1e-12, "{} N={n} i={i}: {turn} vs {want}", shape.label());
                }
            }
        }
        // For a 3-fold shape, N = 2 turns by π/3, which is π modulo its period.
        let turn = TAU / 6.0;
        assert!(((PI - turn) % (TAU / 3.0)).abs() < 1e-12);
    }
}
