//! The search over basis sizes that `densest run` and `densest check` do:
//! every seed at every size of the plan, in phases so that a size starts
//! from supercells of the best packings at its divisors.
//!
//! A size runs once every size of the plan that properly divides it is
//! done; the sizes of one phase run together through [`crate::seeds`]
//! (with `N = 1…6`: first 1, then 2, 3 and 5, then 4 and 6). Every seed at
//! `N` also quenches from [`supercell_starts`] of the best packing over the
//! seeds at each proper divisor of `N` in the plan, so its result is never
//! below theirs. A result depends only on its seed, its size and those
//! best packings, which depend only on theirs: not on the thread count.

use crate::input::run_file::RunPlan;
use crate::seeds::{self, AscTask, Bar, SeedResult, run_asc_tasks};
use densest_asc::{Packing, Structure, StructureTolerances, structure, supercell_starts};
use densest_shapes::Shape;

/// Number of searches the plan runs (seeds × sizes), for the progress bar.
pub fn task_count(plan: &RunPlan) -> u64 {
    plan.seeds * plan.sizes.len() as u64
}

/// The phases: each a list of sizes whose proper divisors among `sizes`
/// all belong to earlier phases.
pub fn phases(sizes: &[usize]) -> Vec<Vec<usize>> {
    let mut level = vec![0usize; sizes.len()];
    for (i, &n) in sizes.iter().enumerate() {
        // Sizes are ascending, so every divisor's level is already known.
        level[i] = (0..i).filter(|&j| n.is_multiple_of(sizes[j])).map(|j| level[j] + 1).max().unwrap_or(0);
    }
    let depth = level.iter().copied().max().map_or(0, |l| l + 1);
    (0..depth)
        .map(|l| sizes.iter().zip(&level).filter(|(_, lv)| **lv == l).map(|(n, _)| *n).collect())
        .collect()
}

/// Runs every seed at every size of the plan (from `start` if given, which
/// fixes one size), phase by phase; a stop request ends the search after
/// the phase it interrupts. Each finished size is logged on `bar` (a line
/// on a stderr that is not a terminal). Results are ordered by size, then seed.
pub fn search(plan: &RunPlan, start: Option<&Packing>, reference: Option<f64>, bar: &Bar) -> Vec<SeedResult> {
    let mut results: Vec<SeedResult> = Vec::new();
    for phase in phases(&plan.sizes) {
        if seeds::stop_requested() {
            break;
        }
        let bests: Vec<(usize, Packing)> =
            best_per_size(&results).into_iter().map(|r| (r.basis, r.outcome.best.clone())).collect();
        let tasks = phase
            .iter()
            .flat_map(|&n| {
                let starts = supercell_starts(&bests, n);
                (1..=plan.seeds).map(move |seed| AscTask { seed, basis: n, starts: starts.clone() })
            })
            .collect();
        let finished = run_asc_tasks(plan, start, tasks, reference, bar);
        if !seeds::stop_requested() {
            let done = results.iter().map(|r| r.basis).collect::<std::collections::BTreeSet<_>>().len();
            log_sizes(bar, &finished, done, plan.sizes.len());
        }
        results.extend(finished);
    }
    results.sort_by_key(|r| (r.basis, r.seed));
    results
}

/// Logs one line per size of a finished phase's `results`: its best
/// density and seed, and its seeds' CPU time; `done` sizes of `total`
/// were finished before.
fn log_sizes(bar: &Bar, results: &[SeedResult], done: usize, total: usize) {
    for (k, best) in best_per_size(results).into_iter().enumerate() {
        let at_n = results.iter().filter(|r| r.basis == best.basis);
        let cpu: f64 = at_n.clone().map(|r| r.elapsed.as_secs_f64()).sum();
        bar.log(&format!(
            "N = {} done ({} of {total} sizes): best φ = {:.12} (seed {} of {}), {cpu:.1} s CPU",
            best.basis,
            done + k + 1,
            best.outcome.phi,
            best.seed,
            at_n.count(),
        ));
    }
}

/// The best result at each size (over its seeds, lowest seed on ties),
/// ascending in size.
pub fn best_per_size(results: &[SeedResult]) -> Vec<&SeedResult> {
    let mut sizes: Vec<usize> = results.iter().map(|r| r.basis).collect();
    sizes.sort_unstable();
    sizes.dedup();
    sizes
        .into_iter()
        .map(|n| {
            let at_n: Vec<&SeedResult> = results.iter().filter(|r| r.basis == n).collect();
            at_n.iter()
                .copied()
                .reduce(|a, b| if b.outcome.phi > a.outcome.phi { b } else { a })
                .expect("a seed")
        })
        .collect()
}

/// How much denser a packing at a larger size must be to count as denser
/// than the best at a smaller one: the same packing seen in a supercell
/// differs from it by rounding in its polished contacts (~1e-15).
pub const SIZE_TIE: f64 = 1e-12;

/// The best result over every size and seed: the best of the smallest size,
/// replaced by a larger size's best only when that is denser by more than
/// [`SIZE_TIE`], so a packing found at several sizes is reported at the
/// smallest.
pub fn best_overall(results: &[SeedResult]) -> &SeedResult {
    best_per_size(results)
        .into_iter()
        .reduce(|a, b| if b.outcome.phi > a.outcome.phi + SIZE_TIE { b } else { a })
        .expect("at least one search")
}

/// The best search at one basis size, with its structure and the seeds'
/// time on a core.
pub struct SizeBest<'a> {
    /// The best seed's result at this size.
    pub best: &'a SeedResult,
    /// Structure of its packing.
    pub structure: Structure,
    /// CPU seconds of all seeds at this size (each seed's thread CPU time).
    pub seconds: f64,
}

/// One [`SizeBest`] per size searched, ascending in size.
pub fn size_bests<'a>(shape: &Shape, results: &'a [SeedResult]) -> Vec<SizeBest<'a>> {
    best_per_size(results)
        .into_iter()
        .map(|r| SizeBest {
            best: r,
            structure: structure(shape, &r.outcome.best, &StructureTolerances::default()),
            seconds: results.iter().filter(|s| s.basis == r.basis).map(|s| s.elapsed.as_secs_f64()).sum(),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_size_runs_after_all_its_divisors() {
        assert_eq!(phases(&[1, 2, 3, 4, 5, 6]), [vec![1], vec![2, 3, 5], vec![4, 6]]);
        assert_eq!(phases(&[1, 2, 4, 8]), [vec![1], vec![2], vec![4], vec![8]]);
        // A run file's one size runs alone.
        assert_eq!(phases(&[4]), [vec![4]]);
        assert_eq!(phases(&[3, 4]), [vec![3, 4]]);
        assert!(phases(&[]).is_empty());
    }
}
