//! Time to build a regular polygon `Shape` of each given number of sides
//! (wall clock, one build each): `cargo run --release -p densest-shapes
//! --example build_time -- 2000 10000`.

use densest_shapes::families::regular_polygon;
use std::time::Instant;

fn main() {
    for arg in std::env::args().skip(1) {
        let Ok(sides) = arg.parse::<usize>() else {
            eprintln!("not a number of sides: {arg}");
            std::process::exit(2);
        };
        let start = Instant::now();
        match regular_polygon(sides) {
            Ok(shape) => println!(
                "{sides} sides: {:.3} s (inradius {})",
                start.elapsed().as_secs_f64(),
                shape.inradius()
            ),
            Err(e) => println!("{sides} sides: {e}"),
        }
    }
}
