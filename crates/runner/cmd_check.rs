//! `densest check [NAME ...] [--quick]`: runs the reference cases of
//! `tests/check.toml` and compares each best density with its tabulated
//! value from the project's copy of the seed tables.

use crate::cmd_run::{best_of, install_interrupt_handler, plan, run_seeds, seed_bar};
use crate::reference;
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
    /// The case file.
    #[arg(long, default_value = "tests/check.toml")]
    cases: PathBuf,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    name: String,
    run: PathBuf,
    reference: String,
    seeds: u64,
    tolerance: f64,
    #[serde(default)]
    kind: Kind,
    #[serde(default)]
    quick: bool,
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
    case: Vec<Case>,
}

/// Slack above an optimum allowed for rounding of the tabulated value
/// (exact values are given to 12–15 digits).
const ROUNDING_SLACK: f64 = 1e-11;

/// Runs the selected cases; exits 1 if any misses.
pub fn run(args: CheckArgs) -> Result<ExitCode> {
    let name = args.cases.display().to_string();
    let text =
        std::fs::read_to_string(&args.cases).with_context(|| format!("{name}: cannot read the case file"))?;
    let cases: Cases = toml::from_str(&text).map_err(|e| anyhow!("{name}: {e}"))?;
    for wanted in &args.names {
        if !cases.case.iter().any(|c| &c.name == wanted) {
            let known: Vec<&str> = cases.case.iter().map(|c| c.name.as_str()).collect();
            bail!("no case named {wanted:?} in {name} (known: {})", known.join(", "));
        }
    }
    let selected: Vec<&Case> = cases
        .case
        .iter()
        .filter(|c| if args.names.is_empty() { !args.quick || c.quick } else { args.names.contains(&c.name) })
        .collect();
    install_interrupt_handler();
    println!(
        "{:<26} {:>15} {:>15} {:>11} {:>9} {:>7}  result",
        "case", "found phi", "tabulated phi", "difference", "tolerance", "seconds"
    );
    let mut misses = 0;
    for case in selected {
        let entry = reference::find(&case.reference)?;
        let tab =
            entry.value().ok_or_else(|| anyhow!("reference {} has no numeric value", case.reference))?;
        let plan = plan(&resolve(&case.run), &[], None, Some(case.seeds))?;
        let t0 = Instant::now();
        let bar = seed_bar(plan.seeds);
        let results = run_seeds(&plan, None, Some(tab), &bar);
        bar.finish_and_clear();
        let found = best_of(&results).outcome.phi;
        let diff = found - tab;
        let ok = match case.kind {
            Kind::Optimum => diff.abs() <= case.tolerance || (diff > 0.0 && diff <= ROUNDING_SLACK),
            Kind::AtLeast => diff >= -case.tolerance,
        };
        let over = case.kind == Kind::Optimum && diff > case.tolerance.max(ROUNDING_SLACK);
        if !ok {
            misses += 1;
        }
        println!(
            "{:<26} {:>15.12} {:>15.12} {:>+11.3e} {:>9.1e} {:>7.1}  {}",
            case.name,
            found,
            tab,
            diff,
            case.tolerance,
            t0.elapsed().as_secs_f64(),
            if ok {
                "ok"
            } else if over {
                "MISS (above the optimum: an overlap bug?)"
            } else {
                "MISS"
            }
        );
    }
    if misses > 0 {
        println!("{misses} case(s) missed");
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

/// Run files are named relative to the workspace root.
fn resolve(p: &Path) -> PathBuf {
    if p.exists() { p.to_path_buf() } else { Path::new(env!("CARGO_MANIFEST_DIR")).join(p) }
}
