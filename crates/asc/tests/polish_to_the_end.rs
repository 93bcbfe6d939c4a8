//! Measurement (ignored; run with `--ignored --nocapture`): the spiked and
//! concave curved triangles of Fig. 18 searched at N = 2 with the default
//! schedule, against the seed tables' independent double lattices, and how
//! much a longer polish of the result still gains.

use densest_asc::{Polish, Schedule, Silent, polish, search_from_random};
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
        let out = search_from_random(&shape, 2, 0.3, &schedule, &mut rng, &mut Silent);
        let longer = Polish { max_iterations: 20_000, ..Polish::default() };
        let again = polish(&shape, &out.best, &longer, |_| true);
        let phi = again.packing.density(area);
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
