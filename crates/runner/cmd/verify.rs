//! `densest verify PACKING.json`: re-checks a packing file with the exact
//! predicate, recomputes φ, counts the contacts and measures the smallest
//! gap between the pairs that do not touch, and says what the packing is
//! (its structure, recomputed; a stored one that differs is pointed out).

use crate::input::packing_file::{StructureJson, read};
use anyhow::Result;
use clap::Args;
use densest_asc::Neighbourhood;
use densest_shapes::{CONTACT_TOLERANCE, gap, overlaps_within};
use std::path::PathBuf;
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

/// Touching tolerance of the re-check, relative to the circumradius: the
/// search keeps every contact within [`CONTACT_TOLERANCE`]; positions read
/// back from a file differ from the search's by rounding (~1e-16), which can
/// move a contact left exactly at that tolerance just past it, so the
/// re-check allows twice as much.
pub const VERIFY_TOLERANCE: f64 = 2.0 * CONTACT_TOLERANCE;

/// Pairs whose boundaries come within this fraction of the circumradius are
/// counted as contacts: far above the ~1e-12 to which the polishing stage
/// closes contacts, far below any gap a packing leaves open on purpose.
pub const CONTACT_GAP: f64 = 1e-9;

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
    /// (infinite when every pair within reach touches).
    pub min_gap: f64,
}

/// Checks every pair of particles and images within reach.
pub fn verify(shape: &densest_shapes::Shape, packing: &densest_asc::Packing) -> Verdict {
    let near = Neighbourhood::new(packing, shape.circumradius());
    let mut v = Verdict {
        phi: packing.density(shape.area()),
        overlapping_pairs: 0,
        pairs_checked: 0,
        contacts: 0,
        min_gap: f64::INFINITY,
    };
    let contact_gap = CONTACT_GAP * shape.circumradius();
    near.for_each_pair(|_, _, pose| {
        v.pairs_checked += 1;
        if overlaps_within(shape, shape, &pose, VERIFY_TOLERANCE) {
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

/// Runs `densest verify`; exits 1 when the packing has an overlap or its
/// stated φ is wrong.
pub fn run(args: VerifyArgs) -> Result<ExitCode> {
    let name = args.file.display().to_string();
    let file = read(&args.file)?;
    let (shape, packing) = file.to_packing(&name)?;
    let v = verify(&shape, &packing);
    let phi_ok = (v.phi - file.phi).abs() <= 1e-12 * v.phi.max(1.0);
    let area_ok = (shape.area() - file.shape.area).abs() <= 1e-12 * shape.area();
    let ok = v.overlapping_pairs == 0 && phi_ok && area_ok;
    let s = StructureJson::of(&shape, &packing);
    let stored_differs = file.structure.as_ref().is_some_and(|stored| {
        (stored.primitive_basis, &stored.group, stored.certified)
            != (s.primitive_basis, &s.group, s.certified)
    });
    if args.json {
        let out = serde_json::json!({
            "ok": ok, "phi": v.phi, "phi_stated": file.phi, "overlapping_pairs": v.overlapping_pairs,
            "pairs_checked": v.pairs_checked, "contacts": v.contacts, "min_gap": if v.min_gap.is_finite() { Some(v.min_gap) } else { None },
            "area": shape.area(), "area_stated": file.shape.area, "basis": packing.len(),
            "structure": s, "structure_stated": file.structure,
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
        println!("  pairs checked       {}", v.pairs_checked);
        println!("  overlapping pairs   {}", v.overlapping_pairs);
        println!("  contacts            {} (boundaries within {CONTACT_GAP:e} circumradii)", v.contacts);
        if v.min_gap.is_finite() {
            println!("  smallest other gap  {:.3e}", v.min_gap);
        } else {
            println!("  smallest other gap  none (every pair within reach touches)");
        }
        println!("  primitive basis     {}", s.primitive_basis);
        println!("  plane group         {}", s.group);
        println!(
            "  centrally symmetric basis {}, particle {}",
            yes(s.centrally_symmetric_basis),
            yes(s.centrally_symmetric_particle)
        );
        println!("  convex particle     {}", yes(s.convex));
        println!("  contacts/particle   {:.3}, rattlers {}", s.contacts_per_particle, s.rattlers);
        let residual = s.residual.map_or("not solved".to_string(), |r| format!("{r:.3e}"));
        println!("  certified jammed    {} (first-order residual {residual})", yes(s.certified));
        if stored_differs {
            println!(
                "  (the structure stored in the file differs: it was found with other tolerances or another version)"
            );
        }
        println!("  {}", if ok { "OK" } else { "FAILED" });
    }
    Ok(if ok { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

/// `yes` or `no`.
fn yes(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}
