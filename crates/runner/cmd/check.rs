//! `densest check [NAME ...] [--quick] [--cases FILE]`: runs the reference
//! cases (`tests/check.toml` and the records' `tests/check_records.toml`,
//! compiled in) and compares each best density (over the case's basis
//! sizes, searched as `densest run` does) with its tabulated value from the
//! project's copy of the seed tables, or with the record it must reach.
//!
//! A case names its run file relative to the case file's directory (or as
//! `(built-in)/runs/...`, a compiled-in copy). The built-in cases live in
//! `(built-in)/tests/`, so their run files are the built-in copies and an
//! installed binary checks itself anywhere; a case file given instead
//! (`--cases`, or `DENSEST_CHECK_CASES`) works from any working directory.
//! A case file with no case, a tolerance that is negative or not a number,
//! or a case naming both `run` and `billiards` (or neither) is refused.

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
    /// The case file's directory, against which `run` resolves.
    #[serde(skip)]
    dir: PathBuf,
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
    fn plan(&self) -> Result<crate::input::run_file::RunPlan> {
        let Some(run) = &self.run else {
            bail!("case {}: give `run` (an ASC case) or `billiards`", self.name);
        };
        let sets: Vec<String> = self.set.iter().map(|(k, v)| format!("{k}={v}")).collect();
        plan(&resolve(&self.dir, run), &sets, self.basis.as_deref(), Some(self.seeds))
            .map_err(|e| anyhow!("case {}: {e:#}", self.name))
    }

    /// Refuses what the case file's schema cannot: a tolerance that is
    /// negative or not a number, a non-finite floor, no seeds, and a case
    /// that is neither or both of an ASC case and a billiards case.
    fn validate(&self, file: &str) -> Result<()> {
        let name = &self.name;
        if !(self.tolerance >= 0.0 && self.tolerance.is_finite()) {
            bail!("{file}: case {name}: tolerance = {}: must be a finite number >= 0", self.tolerance);
        }
        if let Some(floor) = self.floor.filter(|f| !f.is_finite()) {
            bail!("{file}: case {name}: floor = {floor}: must be a finite number");
        }
        if self.seeds == 0 {
            bail!("{file}: case {name}: seeds = 0: must be at least 1");
        }
        match (&self.run, &self.billiards) {
            (Some(_), Some(_)) => {
                bail!("{file}: case {name}: gives both `run` and `billiards`; a case is one or the other")
            }
            (None, None) => bail!("{file}: case {name}: give `run` (an ASC case) or `billiards`"),
            _ => Ok(()),
        }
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

/// Parses and checks a case file named `name` (its path: its run files
/// resolve against its directory). A file with no case is an error, so a
/// wrong file cannot check nothing and pass.
fn parse_cases(name: &str, text: &str) -> Result<Vec<Case>> {
    let mut cases =
        toml::from_str::<Cases>(text).map_err(|e| anyhow!("{name}: {}", e.to_string().trim_end()))?.case;
    if cases.is_empty() {
        bail!("{name}: no cases (a case file lists them as [[case]] tables)");
    }
    let dir = Path::new(name).parent().map(Path::to_path_buf).unwrap_or_default();
    for case in &mut cases {
        case.validate(name)?;
        case.dir = dir.clone();
    }
    Ok(cases)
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
            bail!("no case named {wanted:?} in {name} ({})", known_names(&cases));
        }
    }
    let selected: Vec<&Case> = cases
        .iter()
        .filter(|c| if args.names.is_empty() { !args.quick || c.quick } else { args.names.contains(&c.name) })
        .collect();
    seeds::install_stop_handler();
    println!(
        "{:<30} {:>15} {:>15} {:>11} {:>9} {:>7}  result",
        "case", "found phi", "tabulated phi", "difference", "tolerance", "wall s"
    );
    let mut misses = 0;
    for case in selected {
        let t0 = Instant::now();
        let (found, tab) = match &case.billiards {
            Some(b) => billiards_case(b, case.seeds)?,
            None => asc_case(case)?,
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

/// The case names in a few words: every name of a short list; of a long
/// one (the built-in cases and records), the first few and the count.
fn known_names(cases: &[Case]) -> String {
    const SHOWN: usize = 12;
    let names: Vec<&str> = cases.iter().take(SHOWN).map(|c| c.name.as_str()).collect();
    if cases.len() <= SHOWN {
        format!("known: {}", names.join(", "))
    } else {
        format!("known: {}, … and {} more", names.join(", "), cases.len() - SHOWN)
    }
}

/// An ASC case's best density and the density it is compared with.
fn asc_case(case: &Case) -> Result<(f64, f64)> {
    let tab = case.compared()?;
    let plan = case.plan()?;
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

/// Where a case's run file is read: a path naming a built-in copy
/// (`(built-in)/...`) or an absolute path as given, else the path relative
/// to the case file's directory `dir` (for the built-in cases, a directory
/// among the built-in copies).
fn resolve(dir: &Path, p: &Path) -> PathBuf {
    if data::builtin(p).is_some() || p.is_absolute() { p.to_path_buf() } else { dir.join(p) }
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
            assert!(
                data::builtin(&resolve(&case.dir, case.run.as_ref().unwrap())).is_some(),
                "{}",
                case.name
            );
            case.plan().unwrap();
            assert!(case.compared().unwrap() > 0.0, "{}", case.name);
        }
    }

    /// A case file that would check nothing, or check with a meaningless
    /// tolerance or an ignored field, is an error naming the file and case.
    #[test]
    fn case_files_are_checked_before_any_case_runs() {
        let case = |extra: &str| format!("[[case]]\nname = \"c\"\nrun = \"r.toml\"\nseeds = 2\n{extra}\n");
        let error = |text: &str| parse_cases("dir/cases.toml", text).unwrap_err().to_string();
        assert_eq!(error(""), "dir/cases.toml: no cases (a case file lists them as [[case]] tables)");
        for (tolerance, shown) in [("-1e-9", "-0.000000001"), ("nan", "NaN"), ("-inf", "-inf")] {
            assert_eq!(
                error(&case(&format!("tolerance = {tolerance}"))),
                format!("dir/cases.toml: case c: tolerance = {shown}: must be a finite number >= 0")
            );
        }
        assert!(
            error(&case("tolerance = 0.0\nbilliards = { container = \"circle\", n = 3 }"))
                .contains("case c: gives both `run` and `billiards`")
        );
        let cases = parse_cases("dir/cases.toml", &case("tolerance = 0.0")).unwrap();
        assert_eq!(resolve(&cases[0].dir, cases[0].run.as_ref().unwrap()), Path::new("dir/r.toml"));
        let builtin = data::builtin_path("runs/pentagon_N2.toml");
        assert_eq!(resolve(Path::new("dir"), &builtin), builtin);
    }
}
