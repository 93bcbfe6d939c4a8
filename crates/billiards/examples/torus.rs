//! One packing on the square torus, printed as a summary line:
//! `cargo run --release -p densest-billiards --example torus -- N E SEED`.
use densest_billiards::{Container, Params, Progress, pack};
use rand::SeedableRng;
use std::time::Instant;

struct Verbose;
impl densest_billiards::Observer for Verbose {
    fn progress(&mut self, p: &Progress) -> bool {
        if std::env::var_os("VERBOSE").is_some() {
            eprintln!("{} collisions, phi {:.12}, growth {:.2e}", p.collisions, p.phi, p.rel_growth);
        }
        true
    }
}

fn main() {
    let mut a = std::env::args().skip(1);
    let n: usize = a.next().map_or(2000, |s| s.parse().expect("N"));
    let rate: f64 = a.next().map_or(1.0, |s| s.parse().expect("E"));
    let seed: u64 = a.next().map_or(0, |s| s.parse().expect("SEED"));
    let params = Params { rate, ..Params::new(Container::Torus { aspect: 1.0 }, n) };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let t = Instant::now();
    let p = pack(&params, &mut rng, &mut Verbose).expect("valid");
    println!(
        "n {n} E {rate} seed {seed}: phi {:.12} (dynamics {:.12}) contacts {} rattlers {} collisions {} polished {} {:?} {:.2} s",
        p.phi,
        p.phi_dynamics,
        p.contacts.len(),
        p.rattlers.len(),
        p.collisions,
        p.polished,
        p.stop,
        t.elapsed().as_secs_f64()
    );
}
