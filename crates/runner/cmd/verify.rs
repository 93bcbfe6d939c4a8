//! `densest verify PACKING.json`: re-checks a packing file with the exact
//! predicate, recomputes φ, counts the contacts and measures the smallest
//! gap between the pairs that do not touch, and says what the packing is
//! (its structure, recomputed; a stored one that differs is pointed out).
//! A file naming a shape family must carry that family's edges.
//!
//! Overlap is decided at [`CONTACT_TOLERANCE`] of the circumradius, the
//! tolerance of `densest overlap` and of the re-checks of `densest run`
//! (the search itself keeps half of it, so that its packings re-check
//! after the rounding of writing and reading them); a packing whose
//! coordinates are too large for that is refused ([`check_decidable`]).

mod pairs;

use crate::input::packing_file::{
    EdgeDifference, ShapeJson, StructureJson, check_decidable, edge_difference, read,
};
use crate::input::shape_file::parse_shape;
use anyhow::Result;
use clap::Args;
use densest_asc::STRUCTURE_CONTACT_GAP;
use densest_shapes::{CONTACT_TOLERANCE, Shape, gap, overlaps_within};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `densest verify`.
#[derive(Args, Debug)]
pub struct VerifyArgs {
    /// Packing file (JSON, as written by `densest run`).
    file: PathBuf,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

/// Pairs whose boundaries come within this fraction of the circumradius are
/// counted as contacts: far above the ~1e-12 to which the polishing stage
/// closes contacts, far below any gap a packing leaves open on purpose. The
/// structure's contacts are counted at the looser
/// [`STRUCTURE_CONTACT_GAP`] (1e-7), since they feed its jamming
/// certificate, which must see every contact that may hold the packing;
/// the report prints both.
pub const CONTACT_GAP: f64 = 1e-9;

/// Most particles per cell whose structure `verify` computes: its symmetry
/// search grows as N³ and its certificate's linear program about as N^2.5
/// (5 s at N = 200). Larger packings are checked for overlaps, φ, contacts
/// and gaps, and their structure is reported as not computed.
pub const MAX_STRUCTURE_BASIS: usize = 100;

/// What a verification found.
#[derive(Debug, Clone, Copy)]
pub struct Verdict {
    /// φ recomputed from the lattice and the shape's exact area.
    pub phi: f64,
    /// Overlapping pairs (each unordered pair of images once).
    pub overlapping_pairs: usize,
    /// Pairs within reach that were checked.
    pub pairs_checked: usize,
    /// Pairs in contact: boundaries within [`CONTACT_GAP`] circumradii.
    pub contacts: usize,
    /// Smallest boundary-to-boundary distance between the other pairs
    /// (infinite when no other pair is within reach).
    pub min_gap: f64,
}

/// Why the file's edges are not those its family and parameters build, or
/// `None` when they are (or the shape is custom).
fn family_mismatch(stated: &ShapeJson, shape: &Shape, name: &str) -> Option<String> {
    if stated.family == "custom" {
        return None;
    }
    let mut table = toml::Table::new();
    table.insert("family".into(), stated.family.clone().into());
    for (k, v) in &stated.params {
        // Whole numbers as integers: `sides` must be one, and every other
        // parameter reads an integer as a number.
        match v.as_f64() {
            Some(x) if x.fract() == 0.0 && x.abs() < 1e15 => table.insert(k.clone(), (x as i64).into()),
            Some(_) if k == "sides" => return Some(format!("shape.params.sides = {v}: not a whole number")),
            Some(x) => table.insert(k.clone(), x.into()),
            None => return Some(format!("shape parameter {k} = {v} is not a number")),
        };
    }
    let text = toml::to_string(&table).expect("a table of numbers");
    let family = match parse_shape(&text, Path::new(name), &[]) {
        Ok(loaded) => loaded.shape,
        Err(e) => return Some(format!("family {} with these parameters: {e:#}", stated.family)),
    };
    match edge_difference(shape, &family)? {
        EdgeDifference::Count(a, b) => Some(format!("{a} edges, but family {} has {b}", stated.family)),
        EdgeDifference::Edge(k) => Some(format!("edge {k} differs from family {}'s", stated.family)),
    }
}

/// Checks every pair of particles and images within reach at
/// [`CONTACT_TOLERANCE`] ([`pairs::for_each_pair`]).
pub fn verify(shape: &densest_shapes::Shape, packing: &densest_asc::Packing) -> Verdict {
    let mut v = Verdict {
        phi: packing.density(shape.area()),
        overlapping_pairs: 0,
        pairs_checked: 0,
        contacts: 0,
        min_gap: f64::INFINITY,
    };
    let contact_gap = CONTACT_GAP * shape.circumradius();
    pairs::for_each_pair(packing, shape.circumradius(), |pose| {
        v.pairs_checked += 1;
        if overlaps_within(shape, shape, &pose, CONTACT_TOLERANCE) {
            v.overlapping_pairs += 1;
        } else {
            let g = gap(shape, shape, &pose);
            if g <= contact_gap {
                v.contacts += 1;
            } else {
                v.min_gap = v.min_gap.min(g);
            }
        }
    });
    v
}

/// Whether a stated φ is the recomputed one (to 1e-12, relative).
pub fn phi_agrees(recomputed: f64, stated: f64) -> bool {
    (recomputed - stated).abs() <= 1e-12 * recomputed.max(1.0)
}

/// Runs `densest verify`; exits 1 when the packing has an overlap or its
/// stated φ is wrong.
pub fn run(args: VerifyArgs) -> Result<ExitCode> {
    let name = args.file.display().to_string();
    let file = read(&args.file)?;
    let (shape, packing) = file.to_packing(&name)?;
    check_decidable(&name, &shape, &packing)?;
    let v = verify(&shape, &packing);
    let phi_ok = phi_agrees(v.phi, file.phi);
    let area_ok = (shape.area() - file.shape.area).abs() <= 1e-12 * shape.area();
    let mismatch = family_mismatch(&file.shape, &shape, &name);
    let ok = v.overlapping_pairs == 0 && phi_ok && area_ok && mismatch.is_none();
    let structure = (packing.len() <= MAX_STRUCTURE_BASIS).then(|| StructureJson::of(&shape, &packing));
    let stored_differs = file.structure.as_ref().zip(structure.as_ref()).is_some_and(|(stored, s)| {
        (stored.primitive_basis, &stored.group, stored.certified)
            != (s.primitive_basis, &s.group, s.certified)
    });
    if args.json {
        let out = serde_json::json!({
            "ok": ok, "phi": v.phi, "phi_stated": file.phi, "overlapping_pairs": v.overlapping_pairs,
            "pairs_checked": v.pairs_checked, "contacts": v.contacts, "min_gap": if v.min_gap.is_finite() { Some(v.min_gap) } else { None },
            "area": shape.area(), "area_stated": file.shape.area, "basis": packing.len(),
            "family_mismatch": mismatch,
            "structure": structure, "structure_stated": file.structure,
        });
        println!("{}", serde_json::to_string(&out)?);
    } else {
        println!("{name}");
        println!("  particles per cell  {}", packing.len());
        println!("  phi (recomputed)    {:.15}", v.phi);
        println!("  phi (stated)        {:.15}{}", file.phi, if phi_ok { "" } else { "   MISMATCH" });
        println!(
            "  area                {:.15}{}",
            shape.area(),
            if area_ok { "" } else { "   MISMATCH with the stated area" }
        );
        if let Some(why) = &mismatch {
            println!("  shape               MISMATCH: {why}");
        }
        println!("  pairs checked       {}", v.pairs_checked);
        println!("  overlapping pairs   {}", v.overlapping_pairs);
        println!("  contacts            {} (boundaries within {CONTACT_GAP:e} circumradii)", v.contacts);
        if v.min_gap.is_finite() {
            println!("  smallest other gap  {:.3e}", v.min_gap);
        } else if v.pairs_checked == 0 {
            println!("  smallest other gap  none (no pair within reach)");
        } else if v.contacts == 0 {
            println!("  smallest other gap  none (every pair within reach overlaps)");
        } else if v.overlapping_pairs > 0 {
            println!("  smallest other gap  none (every pair within reach overlaps or touches)");
        } else {
            println!("  smallest other gap  none (every pair within reach touches)");
        }
        match &structure {
            Some(s) => print_structure(s),
            None => println!(
                "  structure           not computed (more than {MAX_STRUCTURE_BASIS} particles per cell)"
            ),
        }
        if stored_differs {
            println!(
                "  (the structure stored in the file differs: it was found with other tolerances or another version)"
            );
        }
        println!("  {}", if ok { "OK" } else { "FAILED" });
    }
    Ok(if ok { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

/// The structure's lines of the report.
fn print_structure(s: &StructureJson) {
    println!("  primitive basis     {}", s.primitive_basis);
    println!("  plane group         {}", s.group);
    println!(
        "  centrally symmetric basis {}, particle {}",
        yes(s.centrally_symmetric_basis),
        yes(s.centrally_symmetric_particle)
    );
    println!("  convex particle     {}", yes(s.convex));
    println!(
        "  contacts/particle   {:.3} (outlines within {STRUCTURE_CONTACT_GAP:e} circumradii), rattlers {}",
        s.contacts_per_particle, s.rattlers
    );
    let residual = s.residual.map_or("not solved".to_string(), |r| format!("{r:.3e}"));
    println!("  certified jammed    {} (first-order residual {residual})", yes(s.certified));
}

/// `yes` or `no`.
fn yes(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}
