//! Initial packings: dilute random ones, or a given one.

use crate::packing::{Neighbourhood, Packing};
use densest_shapes::{Shape, Vec2};
use nalgebra::Matrix2;
use rand::Rng;

/// A random, overlap-free packing of `n` particles in a square cell of
/// density about `phi` (lower if particles must be spread further).
/// Particles are dropped one at a time at random positions and angles; the
/// cell grows if one cannot be placed.
pub fn random_start<R: Rng>(shape: &Shape, n: usize, phi: f64, rng: &mut R) -> Packing {
    let radius = shape.circumradius();
    // A cell side of at least 2R keeps a particle clear of its own images.
    let mut side = (n as f64 * shape.area() / phi).sqrt().max(2.0 * radius * 1.01);
    loop {
        let lattice = Matrix2::new(side, 0.0, 0.0, side);
        let mut packing = Packing { lattice, frac: Vec::with_capacity(n), angle: Vec::with_capacity(n) };
        let mut placed_all = true;
        for _ in 0..n {
            let mut placed = false;
            for _ in 0..1000 {
                let f = Vec2::new(rng.random::<f64>(), rng.random::<f64>());
                let a = rng.random::<f64>() * std::f64::consts::TAU;
                packing.frac.push(f);
                packing.angle.push(a);
                let near = Neighbourhood::new(&packing, radius);
                let i = packing.len() - 1;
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
