//! The billiards search that `densest billiards` and `densest check` share:
//! every seed of a plan in parallel through [`crate::seeds`] (seed `k` at
//! its rung of the rate ladder when the plan climbs it, each with its
//! restarts), with progress, and the best result.

use crate::input::billiards_file::Plan;
use crate::seeds::{self, Bar, run_items};
use anyhow::{Context, Result};
use densest::formats::billiards_json::{SeedResult, grain_stats};
use densest_billiards::{Observer, Params, Progress, RateMeter, ladder_rate, search};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

/// A seed's observer: the progress bar's message, the effective-rate meter
/// and, with `verbose`, a line per window on stderr.
struct Reporter<'a> {
    seed: u64,
    verbose: bool,
    meter: RateMeter,
    bar: &'a Bar,
    /// The seed's runs: the random start is run 1, each restart the next.
    run: usize,
    /// Runs of the seed's search (1 + restarts).
    runs: usize,
    /// Collisions at the last report (fewer at a report: a new run).
    last_collisions: u64,
}

impl Observer for Reporter<'_> {
    fn progress(&mut self, p: &Progress) -> bool {
        if seeds::stop_requested() {
            return false;
        }
        if p.collisions < self.last_collisions {
            self.run += 1;
        }
        self.last_collisions = p.collisions;
        self.bar.message(format!(
            "seed {} run {}/{}: φ {:.9}, {} collisions",
            self.seed, self.run, self.runs, p.phi, p.collisions
        ));
        let rate = self.meter.window(p);
        if self.verbose {
            let (e, heat) = rate.unwrap_or((f64::NAN, f64::NAN));
            eprintln!(
                "seed {} run {}: {} collisions, phi {:.12}, growth {:.2e}, t {:.4}, Z {:.3e}, E_eff {:.3e}, heating {:.3}",
                self.seed, self.run, p.collisions, p.phi, p.rel_growth, p.time, p.pressure, e, heat
            );
        }
        true
    }
}

/// Every seed's search, in parallel; seeds stopped by a signal before they
/// started are left out.
pub fn seed_results(plan: &Plan, verbose: bool, bar: &Bar) -> Result<Vec<SeedResult>> {
    let seed_list: Vec<u64> = (0..plan.seeds).map(|k| plan.first_seed + k).collect();
    let results = run_items(&seed_list, bar, |&seed| -> Result<SeedResult> {
        let t = Instant::now();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let meter = RateMeter::new(plan.params.container, plan.params.n);
        let runs = if plan.params.enlarge > 0.0 { 1 } else { 1 + plan.restarts.count };
        let mut rep = Reporter { seed, verbose, meter, bar, run: 1, runs, last_collisions: 0 };
        let params = seed_params(plan, seed);
        let found =
            search(&params, plan.restarts, &mut rng, &mut rep).with_context(|| format!("seed {seed}"))?;
        let elapsed_s = t.elapsed().as_secs_f64();
        let (effective_rate, heating) = rep.meter.summary();
        let packing = found.best;
        bar.log(&format!("seed {seed} done: φ = {:.12}, {elapsed_s:.1} s wall", packing.phi));
        let grains = grain_stats(&packing.grains());
        Ok(SeedResult {
            seed,
            rate: params.rate,
            packing,
            run_phis: found.run_phis,
            elapsed_s,
            grains,
            effective_rate,
            heating,
        })
    });
    results.into_iter().flatten().collect()
}

/// The parameters of seed `seed`'s search: the plan's, at the seed's
/// rung of the rate ladder if the plan climbs it.
pub fn seed_params(plan: &Plan, seed: u64) -> Params {
    let mut params = plan.params.clone();
    if plan.ladder {
        params.rate = ladder_rate(seed);
    }
    params
}

/// The densest seed's result (the lowest seed among equals).
pub fn best_of(results: &[SeedResult]) -> Result<&SeedResult> {
    results
        .iter()
        .max_by(|a, b| a.packing.phi.total_cmp(&b.packing.phi).then(b.seed.cmp(&a.seed)))
        .context("no seed finished")
}

/// The best density of `plan`'s seeds, for `densest check`.
pub fn best_phi(plan: &Plan, bar: &Bar) -> Result<f64> {
    Ok(best_of(&seed_results(plan, false, bar)?)?.packing.phi)
}
