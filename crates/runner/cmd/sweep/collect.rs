//! Gathering a sweep directory: its finished points into `sweep.csv`, the
//! plot of φ against the swept parameter and the contact sheet.
//!
//! `sweep.csv` has one row per point, led by the columns of
//! `runs/records/records.csv`: `family,param,value,phi,basis,
//! primitive_basis,group,published_phi,published_source,file` (the best
//! over the point's sizes, the highest published value for the shape, the
//! best packing's path from the sweep directory), then the point's details
//! and the best φ at each basis size (`phi_N1`, …), and last the seconds
//! the point took.

use super::point::{PointResult, SweepInfo, VALUE, WORKSPACE, finished, point_plan, summary};
use crate::output::write_atomic;
use crate::reference;
use crate::render::{self, plot::Series, plot::Tabulated, plot::sweep_plot};
use anyhow::{Context, Result, anyhow};
use densest_asc::Packing;
use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The points of a sweep directory.
struct Points {
    /// Finished points, in numeric order of their parameters.
    done: Vec<(PathBuf, PointResult)>,
    /// Point directories without a result yet.
    pending: Vec<PathBuf>,
    /// Finished points whose setup the sweep's inputs no longer give (the
    /// inputs were replaced by a sweep with `--recompute`).
    stale: Vec<PathBuf>,
}

/// Reads every point of a sweep directory.
fn read_points(dir: &Path) -> Result<Points> {
    let ws = dir.join(WORKSPACE);
    let entries = std::fs::read_dir(&ws)
        .with_context(|| format!("{}: not a sweep directory (no {WORKSPACE}/)", dir.display()))?;
    let mut done = Vec::new();
    let mut pending = Vec::new();
    let mut stale = Vec::new();
    for entry in entries {
        let p = entry.with_context(|| format!("{}: cannot list", ws.display()))?.path();
        if !p.join(VALUE).exists() {
            continue;
        }
        match finished(&p) {
            Some(r) if point_plan(&p, &r.value).is_ok() => done.push((p, r)),
            Some(_) => stale.push(p),
            None => pending.push(p),
        }
    }
    // Numeric order: parameters in name order.
    let key = |r: &PointResult| r.value.params.values().copied().collect::<Vec<f64>>();
    done.sort_by(|a, b| {
        key(&a.1)
            .iter()
            .zip(&key(&b.1))
            .map(|(x, y)| x.total_cmp(y))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    pending.sort();
    stale.sort();
    Ok(Points { done, pending, stale })
}

/// The leading columns of `sweep.csv` (those of `records.csv`).
pub const RECORD_COLUMNS: &str =
    "family,param,value,phi,basis,primitive_basis,group,published_phi,published_source,file";

/// A CSV field: commas (which no field here needs) become semicolons.
fn field(text: &str) -> String {
    text.replace(',', ";")
}

/// The family parameters of a point's shape, as numbers.
fn shape_params(r: &PointResult) -> Vec<(String, f64)> {
    r.value.shape.params.iter().filter_map(|(k, v)| v.as_f64().map(|x| (k.clone(), x))).collect()
}

/// Writes sweep.csv, the plot and the contact sheet from the finished points.
pub fn collect(dir: &Path, report: bool) -> Result<ExitCode> {
    let info_path = dir.join("sweep.json");
    let info: SweepInfo = serde_json::from_str(
        &std::fs::read_to_string(&info_path)
            .with_context(|| format!("{}: not a sweep directory", info_path.display()))?,
    )
    .map_err(|e| anyhow!("{}: {e}", info_path.display()))?;
    let Points { done, pending, stale } = read_points(dir)?;
    let keys = &info.params;
    let all_sizes: BTreeSet<usize> = done.iter().flat_map(|(_, r)| r.value.sizes.iter().copied()).collect();
    let mut csv = String::from(RECORD_COLUMNS);
    csv.push_str(
        ",certified,seeds,sizes,best_seed,published_id,reference,tabulated_phi,difference,independent_phi,reference_check",
    );
    for n in &all_sizes {
        let _ = write!(csv, ",phi_N{n}");
    }
    csv.push_str(",seconds,cpu_seconds\n");
    let tables = reference::load()?;
    for (p, r) in &done {
        let published = reference::published(&r.value.shape.family, &shape_params(r))?;
        let (published_phi, published_source, published_id) = match published
            .as_ref()
            .and_then(|e| e.value().map(|v| (e, v)))
        {
            Some((e, v)) => (format!("{v:.12}"), field(e.source.as_deref().unwrap_or(&e.id)), e.id.clone()),
            None => Default::default(),
        };
        let values: Vec<String> =
            keys.iter().map(|k| r.value.params.get(k).map_or(String::new(), |v| v.to_string())).collect();
        let file = p.strip_prefix(dir).unwrap_or(p).join("best.json");
        let _ = write!(
            csv,
            "{},{},{},{:.12},{},{},{},{published_phi},{published_source},{}",
            field(&r.value.shape.family),
            keys.join(";"),
            values.join(";"),
            r.phi,
            r.basis,
            r.primitive_basis,
            r.group,
            file.display()
        );
        let (id, tab, diff, check) = match &r.reference {
            Some(t) => (
                t.id.clone(),
                t.phi.to_string(),
                format!("{:+.3e}", r.phi - t.phi),
                t.check.clone().unwrap_or_default(),
            ),
            None => Default::default(),
        };
        let independent = r
            .reference
            .as_ref()
            .and_then(|t| tables.iter().find(|e| e.id == t.id))
            .and_then(|e| e.independent())
            .map_or(String::new(), |v| v.to_string());
        let sizes: Vec<String> = r.value.sizes.iter().map(|n| n.to_string()).collect();
        let _ = write!(
            csv,
            ",{},{},{},{},{published_id},{id},{tab},{diff},{independent},{}",
            r.certified,
            r.value.seeds,
            sizes.join(" "),
            r.best_seed,
            field(&check),
        );
        for n in &all_sizes {
            match r.best_per_size.iter().find(|s| s.basis == *n) {
                Some(s) => write!(csv, ",{:.12}", s.phi),
                None => write!(csv, ","),
            }
            .expect("writing to a String");
        }
        let _ = write!(csv, ",{:.2},", r.elapsed_s);
        if let Some(cpu) = r.cpu_s {
            let _ = write!(csv, "{cpu:.2}");
        }
        csv.push('\n');
    }
    write_atomic(&dir.join("sweep.csv"), csv.as_bytes())?;
    write_plot(dir, &info, &done)?;
    let mut packings: Vec<(densest_shapes::Shape, Packing, String)> = Vec::new();
    for (p, r) in &done {
        let path = p.join("best.json");
        let (shape, packing) =
            crate::input::packing_file::read(&path)?.to_packing(&path.display().to_string())?;
        let params: Vec<String> = r.value.params.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        packings.push((shape, packing, format!("{}, N = {}: φ = {:.9}", params.join(", "), r.basis, r.phi)));
    }
    if !packings.is_empty() {
        let panels: Vec<_> = packings.iter().map(|(s, p, c)| (s, p, c.clone())).collect();
        let sheet = render::packing::contact_sheet(&panels, 4, 320.0);
        write_atomic(&dir.join("contact_sheet.svg"), sheet.as_bytes())?;
        write_atomic(&dir.join("contact_sheet.png"), &render::png(&sheet)?)?;
    }
    if report {
        for (_, r) in &done {
            println!("{}", summary(r));
        }
    }
    println!(
        "wrote {}/sweep.csv, sweep.svg, sweep.png, contact_sheet.svg/png: {} points finished{}",
        dir.display(),
        done.len(),
        if pending.is_empty() { String::new() } else { format!(", {} not yet", pending.len()) }
    );
    for p in &pending {
        println!("  not finished: {}", p.display());
    }
    for p in &stale {
        println!("  set up with other inputs than the sweep's, not collected: {}", p.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// sweep.svg/png: for each basis size its best φ against the first swept
/// parameter, the best over all sizes where a point searched several, and
/// the tabulated values.
fn write_plot(dir: &Path, info: &SweepInfo, done: &[(PathBuf, PointResult)]) -> Result<()> {
    if done.is_empty() {
        return Ok(());
    }
    let tables = reference::load()?;
    let x_key = info.params.first().cloned().unwrap_or_default();
    let mut series: Vec<Series> = Vec::new();
    let mut tabulated: Vec<Tabulated> = Vec::new();
    let mut add =
        |label: String, point: (f64, f64, Option<f64>)| match series.iter_mut().find(|s| s.label == label) {
            Some(s) => s.points.push(point),
            None => series.push(Series { label, points: vec![point] }),
        };
    // The sizes' curves first, the best over them last (on top, in the last
    // colour); the difference panel shows the best only.
    let several = done.iter().any(|(_, r)| r.value.sizes.len() > 1);
    let mut best = Vec::new();
    for (_, r) in done {
        let Some(&x) = r.value.params.get(&x_key) else { continue };
        let others: Vec<String> = r
            .value
            .params
            .iter()
            .filter(|(k, _)| **k != x_key)
            .map(|(k, v)| format!(", {k} = {v}"))
            .collect();
        let others = others.concat();
        let tab = r.reference.as_ref().map(|t| t.phi);
        if several {
            best.push((format!("best over N{others}"), (x, r.phi, tab)));
        }
        for s in &r.best_per_size {
            add(format!("N = {}{others}", s.basis), (x, s.phi, if several { None } else { tab }));
        }
        if let Some(t) = &r.reference
            && !tabulated.iter().any(|q| q.x == x && q.phi == t.phi)
        {
            let trusted = t.check.as_deref().is_none_or(|c| c.starts_with("reproduced") || c == "consistent");
            let independent = tables.iter().find(|e| e.id == t.id).and_then(|e| e.independent());
            tabulated.push(Tabulated { x, phi: t.phi, trusted, independent });
        }
    }
    for (label, point) in best {
        add(label, point);
    }
    let svg = sweep_plot(&info.title, &x_key, &series, &tabulated);
    write_atomic(&dir.join("sweep.svg"), svg.as_bytes())?;
    write_atomic(&dir.join("sweep.png"), &render::png(&svg)?)?;
    Ok(())
}
