//! Measurement (ignored; run with `--ignored --nocapture`): the spiked and
//! concave curved triangles of Fig. 18 searched at N = 2 with the default
//! schedule, against the seed tables' independent double lattices, and how
//! much a longer polish of the result still gains.

use densest_asc::{
    Control, Observer, Phase, Polish, Progress, Schedule, StructureTolerances, polish, search_from_random,
    structure,
};
use densest_shapes::families;
use rand::SeedableRng;

#[test]
#[ignore = "a measurement of about a minute per shape"]
fn fig18_shapes_polish_to_the_tables() {
    for (k_prime, table) in [(0.05, 0.019176), (0.27, 0.45269), (0.45, 0.89651)] {
        let k = families::curved_triangle_k_from_k_prime(k_prime).unwrap();
        let shape = families::curved_triangle(k).unwrap();
        let area = shape.area();
        let schedule = Schedule::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut counter = PolishSteps(0);
        let out = search_from_random(&shape, 2, 0.3, &schedule, &mut rng, &mut counter);
        let longer = Polish { max_iterations: 20_000, ..Polish::default() };
        let again = polish(&shape, &out.best, &longer, |_| true);
        let phi = again.packing.density(area);
        let s = structure(&shape, &out.best, &StructureTolerances::default());
        println!(
            "k' = {k_prime}: {} polish steps kept in the search; {} (primitive {}), residual {:.2e}",
            counter.0, s.group, s.primitive_basis, s.residual
        );
        println!(
            "k' = {k_prime}: found {:.10} (table {table}, found - table {:+.3e}); polished on: {:.10} \
             ({:+.3e}, {} iterations, {} kept)",
            out.phi,
            out.phi - table,
            phi,
            phi - out.phi,
            again.iterations,
            again.accepted
        );
    }
}

/// Counts the polishing steps kept during a search.
struct PolishSteps(usize);

impl Observer for PolishSteps {
    fn cycle(&mut self, progress: &Progress) -> Control {
        if progress.phase == Phase::Polish {
            self.0 += 1;
        }
        Control::Continue
    }
}

/// The same counts for shapes the tables already match (ignored; run with
/// `--ignored --nocapture`): the pentagon and the moon k = 0.5 at N = 2.
#[test]
#[ignore = "a measurement of a few seconds"]
fn polish_steps_of_other_shapes() {
    for shape in [families::regular_polygon(5).unwrap(), families::moon(0.5).unwrap()] {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut counter = PolishSteps(0);
        let out = search_from_random(&shape, 2, 0.3, &Schedule::default(), &mut rng, &mut counter);
        println!("{}: found {:.12}, {} polish steps kept in the search", shape.label(), out.phi, counter.0);
    }
}
