//! The pairs of placed shapes within reach of each other, found in time
//! linear in the number of particles: the particles are sorted into a grid
//! of bins over the (reduced) cell, each bin at least a reach across, so a
//! particle meets only the particles of its own and the eight neighbouring
//! bins. A cell too small for a grid of three bins each way (every small
//! packing a search writes) goes through [`Neighbourhood::for_each_pair`],
//! which also visits the periodic images; in a grid of three or more bins
//! each way no particle reaches its own images, and any other particle
//! through at most one image, the nearest.

use densest_asc::{Neighbourhood, Packing};
use densest_shapes::{Pose, Vec2};

/// Calls `f(pose)` for every pair of placed shapes whose centroids are
/// closer than two circumradii (each unordered pair of images once, a
/// particle's own images once per `±n`), with `pose` placing one in the
/// other's frame.
pub fn for_each_pair(packing: &Packing, circumradius: f64, mut f: impl FnMut(Pose)) {
    let mut reduced = packing.clone();
    reduced.wrap();
    reduced.reduce();
    let reach = 2.0 * circumradius;
    let (a, b): (Vec2, Vec2) = (reduced.lattice.column(0).into(), reduced.lattice.column(1).into());
    let area = reduced.lattice.determinant().abs();
    // Bins along each fractional coordinate: the cell's height across the
    // other vector, in reaches.
    let bins = |across: Vec2| (area / across.norm() / reach).floor().min(1e6) as usize;
    let (m1, m2) = (bins(b), bins(a));
    if m1 < 3 || m2 < 3 {
        Neighbourhood::new(packing, circumradius).for_each_pair(|_, _, pose| f(pose));
        return;
    }
    let bin_of = |x: f64, m: usize| ((x * m as f64) as usize).min(m - 1);
    let mut grid: Vec<Vec<usize>> = vec![Vec::new(); m1 * m2];
    for (i, p) in reduced.frac.iter().enumerate() {
        grid[bin_of(p.x, m1) * m2 + bin_of(p.y, m2)].push(i);
    }
    let rotation: Vec<(f64, f64)> = reduced.angle.iter().map(|t| (t.cos(), t.sin())).collect();
    let reach2 = reach * reach;
    for (i, p) in reduced.frac.iter().enumerate() {
        let (b1, b2) = (bin_of(p.x, m1), bin_of(p.y, m2));
        for d1 in [m1 - 1, 0, 1] {
            for d2 in [m2 - 1, 0, 1] {
                for &j in &grid[(b1 + d1) % m1 * m2 + (b2 + d2) % m2] {
                    if j <= i {
                        continue;
                    }
                    let mut df = reduced.frac[j] - p;
                    df.x -= df.x.round();
                    df.y -= df.y.round();
                    let d = reduced.lattice * df;
                    if d.norm_squared() < reach2 {
                        let ((ci, si), (cj, sj)) = (rotation[i], rotation[j]);
                        f(Pose::relative(Vec2::zeros(), ci, si, d, cj, sj));
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use densest_asc::supercells;
    use nalgebra::Matrix2;

    /// The pairs as offsets and turns, sorted, for comparing two visits.
    fn sorted(mut poses: Vec<Pose>) -> Vec<[f64; 4]> {
        let mut out: Vec<[f64; 4]> = poses
            .drain(..)
            .map(|p| {
                // Unordered: take the pair from the side with the positive
                // offset's first non-zero coordinate.
                let q = if p.offset.x > 1e-9 || (p.offset.x.abs() <= 1e-9 && p.offset.y > 0.0) {
                    p
                } else {
                    p.inverse()
                };
                [q.offset.x, q.offset.y, q.cos, q.sin]
            })
            .collect();
        out.sort_by(|u, v| u.partial_cmp(v).unwrap());
        out
    }

    #[test]
    fn the_grid_finds_the_pairs_of_the_image_search() {
        // A skewed two-particle cell, as a 6 × 5 supercell (a grid of bins)
        // and as itself (the image search): the same pairs per particle.
        let lattice = Matrix2::new(2.1, 0.4, 0.3, 2.6);
        let one =
            Packing { lattice, frac: vec![Vec2::new(0.1, 0.2), Vec2::new(0.6, 0.7)], angle: vec![0.3, 1.1] };
        let big = supercells(&one, 30).into_iter().max_by(|p, q| {
            let h = |p: &Packing| p.lattice.column(0).norm().min(p.lattice.column(1).norm());
            h(p).total_cmp(&h(q))
        });
        let big = big.unwrap();
        let (mut grid, mut images) = (Vec::new(), Vec::new());
        for_each_pair(&big, 1.0, |pose| grid.push(pose));
        Neighbourhood::new(&big, 1.0).for_each_pair(|_, _, pose| images.push(pose));
        assert!(grid.len() > 30, "{} pairs", grid.len());
        let (g, i) = (sorted(grid), sorted(images));
        assert_eq!(g.len(), i.len());
        for (u, v) in g.iter().zip(&i) {
            assert!(u.iter().zip(v).all(|(x, y)| (x - y).abs() < 1e-9), "{u:?} {v:?}");
        }
    }
}
