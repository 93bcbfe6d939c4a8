//! `densest check [NAME ...] [--quick] [--cases FILE]`: runs the reference
//! cases (`tests/check.toml` and the records' `tests/check_records.toml`,
//! compiled in) and compares each best density (over the case's basis
//! sizes, searched as `densest run` does) with its tabulated value from the
//! project's copy of the seed tables, or with the record it must reach.
//!
//! The built-in cases run the built-in copies of their run files, so an
//! installed binary checks itself anywhere. Cases from another file
//! (`--cases`, or `DENSEST_CHECK_CASES`) name run files relative to the
//! working directory, falling back to the built-in copies.

use crate::basis_sizes;
use crate::billiards_seeds;
use crate::data;
use crate::input::billiards_file;
use crate::input::run_file::plan;
use crate::reference;
use crate::seeds::{self, Bar};
use anyhow::{Context, Result, anyhow, bail};
use clap::Args;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `densest check`.
#[derive(Args, Debug)]
pub struct CheckArgs {
    /// Case names to run (default: all, or the quick ones with --quick).
    names: Vec<String>,
    /// Only the quick subset that CI runs.
    #[arg(long)]
    quick: bool,
    /// A case file to use instead of the built-in cases (also: DENSEST_CHECK_CASES).
    #[arg(long, value_name = "FILE")]
    cases: Option<PathBuf>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    name: String,
    /// The run file or shape file of an ASC case.
    #[serde(default)]
    run: Option<PathBuf>,
    /// Shape parameters set on the file's (`set = { k = 0.3 }`).
    #[serde(default)]
    set: std::collections::BTreeMap<String, f64>,
    /// Basis sizes as `--basis` takes them (default: the file's).
    #[serde(default)]
    basis: Option<String>,
    /// Seed-table entry the density is compared with; a record case of a
    /// shape nobody tabulated has none and compares with its floor.
    #[serde(default)]
    reference: Option<String>,
    /// A billiards case: `densest billiards` with its default search,
    /// compared with the best-known table (tests/billiards_best_known.toml).
    #[serde(default)]
    billiards: Option<BilliardsCase>,
    seeds: u64,
    tolerance: f64,
    #[serde(default)]
    kind: Kind,
    #[serde(default)]
    quick: bool,
    /// For `at_least`: the density to reach, when it is above the
    /// tabulated value (a record this code found; default: the tabulated value).
    #[serde(default)]
    floor: Option<f64>,
}

/// The container and disk count of a billiards case.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BilliardsCase {
    container: String,
    n: usize,
}

#[derive(Debug, Deserialize, Default, Clone, Copy, PartialEq)]
#[serde(rename_all = "snake_case")]
enum Kind {
    /// The reference is the optimum: found must be within the tolerance.
    #[default]
    Optimum,
    /// The reference is a value to reach (a published unconverged run).
    AtLeast,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Cases {
    #[serde(default)]
    case: Vec<Case>,
}

impl Case {
    /// An ASC case's plan: its file with its parameters, sizes and seeds.
    fn plan(&self, builtin: bool) -> Result<crate::input::run_file::RunPlan> {
        let Some(run) = &self.run else {
            bail!("case {}: give `run` (an ASC case) or `billiards`", self.name);
        };
        let sets: Vec<String> = self.set.iter().map(|(k, v)| format!("{k}={v}")).collect();
        plan(&resolve(run, builtin), &sets, self.basis.as_deref(), Some(self.seeds))
            .map_err(|e| anyhow!("case {}: {e:#}", self.name))
    }

    /// The density the case compares with: the tabulated value, or for a
    /// record without one, its floor.
    fn compared(&self) -> Result<f64> {
        match &self.reference {
            Some(id) => reference::find(id)?
                .value()
                .ok_or_else(|| anyhow!("case {}: reference {id} has no numeric value", self.name)),
            None if self.kind == Kind::AtLeast => self
                .floor
                .ok_or_else(|| anyhow!("case {}: an at_least case needs a reference or a floor", self.name)),
            None => bail!("case {}: an optimum case needs a reference", self.name),
        }
    }
}

/// Parses a case file.
fn parse_cases(name: &str, text: &str) -> Result<Vec<Case>> {
    Ok(toml::from_str::<Cases>(text).map_err(|e| anyhow!("{name}: {e}"))?.case)
}

/// Slack above an optimum allowed for rounding of the tabulated value
/// (exact values are given to 12–15 digits).
const ROUNDING_SLACK: f64 = 1e-11;

/// Runs the selected cases; exits 1 if any misses.
pub fn run(args: CheckArgs) -> Result<ExitCode> {
    let (name, text, builtin) = match &args.cases {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("{}: cannot read the case file", path.display()))?;
            (path.display().to_string(), text, false)
        }
        None => data::check_cases()?,
    };
    let mut cases = parse_cases(&name, &text)?;
    if builtin {
        let (records_name, records) = data::record_cases();
        cases.extend(parse_cases(&records_name, &records)?);
    }
    for wanted in &args.names {
        if !cases.iter().any(|c| &c.name == wanted) {
            let known: Vec<&str> = cases.iter().map(|c| c.name.as_str()).collect();
            bail!("no case named {wanted:?} in {name} (known: {})", known.join(", "));
        }
    }
    let selected: Vec<&Case> = cases
        .iter()
        .filter(|c| if args.names.is_empty() { !args.quick || c.quick } else { args.names.contains(&c.name) })
        .collect();
    seeds::install_stop_handler();
    println!(
        "{:<30} {:>15} {:>15} {:>11} {:>9} {:>7}  result",
        "case", "found phi", "tabulated phi", "difference", "tolerance", "seconds"
    );
    let mut misses = 0;
    for case in selected {
        let t0 = Instant::now();
        let (found, tab) = match &case.billiards {
            Some(b) => billiards_case(b, case.seeds)?,
            None => asc_case(case, builtin)?,
        };
        let diff = found - tab;
        let ok = match case.kind {
            Kind::Optimum => diff.abs() <= case.tolerance || (diff > 0.0 && diff <= ROUNDING_SLACK),
            Kind::AtLeast => found - case.floor.unwrap_or(tab).max(tab) >= -case.tolerance,
        };
        let over = case.kind == Kind::Optimum && diff > case.tolerance.max(ROUNDING_SLACK);
        let stopped = seeds::stop_requested();
        if !ok && !stopped {
            misses += 1;
        }
        println!(
            "{:<30} {:>15.12} {:>15.12} {:>+11.3e} {:>9.1e} {:>7.1}  {}",
            case.name,
            found,
            tab,
            diff,
            case.tolerance,
            t0.elapsed().as_secs_f64(),
            if ok {
                "ok"
            } else if stopped {
                "interrupted"
            } else if over {
                "MISS (above the optimum: an overlap bug?)"
            } else {
                "MISS"
            }
        );
        if stopped {
            println!("interrupted: {} stopped early; the cases after it were not run", case.name);
            return Ok(seeds::stopped_exit_code());
        }
    }
    if misses > 0 {
        println!("{misses} case(s) missed");
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

/// An ASC case's best density and the density it is compared with.
fn asc_case(case: &Case, builtin: bool) -> Result<(f64, f64)> {
    let tab = case.compared()?;
    let plan = case.plan(builtin)?;
    let bar = Bar::new(basis_sizes::task_count(&plan), "searches");
    let results = basis_sizes::search(&plan, None, Some(tab), &bar);
    bar.finish();
    Ok((basis_sizes::best_overall(&results).outcome.phi, tab))
}

/// A billiards case's best density (the default search) and its best-known value.
fn billiards_case(case: &BilliardsCase, seeds: u64) -> Result<(f64, f64)> {
    let tab = best_known(&case.container, case.n)?;
    let mut options = billiards_file::Options::default();
    options.container = Some(case.container.clone());
    options.n = Some(case.n);
    options.seeds = Some(seeds);
    let plan = billiards_file::plan(None, &options, false)?;
    let bar = Bar::new(plan.seeds, "seeds");
    let found = billiards_seeds::best_phi(&plan, &bar);
    bar.finish();
    Ok((found?, tab))
}

/// The best-known density of `n` disks in `container` from the compiled-in table.
fn best_known(container: &str, n: usize) -> Result<f64> {
    let (name, text) = data::billiards_best_known();
    let table: toml::Table = toml::from_str(text).map_err(|e| anyhow!("{name}: {e}"))?;
    table
        .get(container)
        .and_then(|v| v.as_array())
        .and_then(|entries| {
            entries.iter().find(|e| e.get("n").and_then(|v| v.as_integer()) == Some(n as i64))
        })
        .and_then(|e| e.get("phi").and_then(|v| v.as_float()))
        .ok_or_else(|| anyhow!("{name}: no best-known density for {n} disks in the {container}"))
}

/// Where a case's run file is read: among the built-in copies for the
/// built-in cases; else the path as given, or its built-in copy when there
/// is no such file.
fn resolve(p: &Path, builtin: bool) -> PathBuf {
    let copy = data::builtin_path(&p.to_string_lossy());
    if builtin || (!p.exists() && data::builtin(&copy).is_some()) { copy } else { p.to_path_buf() }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every built-in case (the reference cases and the records) names a
    /// built-in run or shape file, a density to compare with, and a
    /// positive seed count.
    #[test]
    fn built_in_cases_run_from_built_in_files() {
        let (name, text, builtin) = data::check_cases().unwrap();
        assert!(builtin);
        let (records_name, records) = data::record_cases();
        let mut cases = parse_cases(&name, &text).unwrap();
        let reference_cases = cases.len();
        cases.extend(parse_cases(&records_name, &records).unwrap());
        assert!(cases.len() > reference_cases, "no record cases");
        assert!(cases.iter().any(|c| c.quick));
        for case in &cases {
            if let Some(b) = &case.billiards {
                assert!(case.run.is_none() && case.reference.is_none(), "{}", case.name);
                assert!(best_known(&b.container, b.n).is_ok(), "{}", case.name);
                continue;
            }
            assert!(data::builtin(&resolve(case.run.as_ref().unwrap(), true)).is_some(), "{}", case.name);
            case.plan(true).unwrap();
            assert!(case.compared().unwrap() > 0.0, "{}", case.name);
        }
    }
}
