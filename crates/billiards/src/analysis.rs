//! The end of a run: polishing (if asked), the contacts at the final
//! tolerance, the rattlers, and the finished [`Packing`].
//!
//! Polishing (`polish.rs`) moves the centres to the strict local optimum of
//! the contact network of the event-driven end state: the constraints below
//! the largest jump of the (log) gap distribution. The result is accepted
//! only if no other constraint then overlaps and the radius did not
//! shrink; either way the final radius is the largest at which the final
//! centres do not overlap, so the reported density is always that of a
//! valid packing.

use crate::contacts::{Geometry, NEAR, analyse, contact_thresholds, near_constraints};
use crate::container::Container;
use crate::packing::{Disk, Packing, StopReason};
use crate::polish::{POLISH_MAX_N, SLP_MAX_N, certify, polish, slp};
use densest_space::CONTACT_TOLERANCE;

/// An unpolished packing's rattlers: disks that received less than this
/// fraction of the mean normal momentum in the last window of collisions.
const RATTLER_LOAD: f64 = 0.01;

/// Loosest contact tolerance an unpolished packing may be analysed with.
const MAX_RESOLUTION: f64 = 1e-6;

/// What the event-driven run hands to the analysis besides the centres.
pub(crate) struct EndState<'a> {
    /// Base radius when the dynamics stopped.
    pub r: f64,
    /// Relative gap the dynamics resolves (a multiple of `1/Z`).
    pub resolution: f64,
    /// Per disk: momentum received in the last window, if known.
    pub load: Option<&'a [f64]>,
    /// Collisions processed.
    pub collisions: u64,
    /// Why the dynamics stopped.
    pub stop: StopReason,
}

/// Polishes (if asked), identifies contacts and rattlers, builds the result.
pub(crate) fn finish_packing(
    container: Container,
    pos: Vec<[f64; 2]>,
    s: Vec<f64>,
    end: EndState,
    do_polish: bool,
) -> Packing {
    let EndState { r: r_dyn, resolution, load, collisions, stop } = end;
    if r_dyn <= 0.0 {
        return points(container, &pos, collisions, stop);
    }
    let geo = Geometry::new(container, &s);
    let phi_scale = std::f64::consts::PI * s.iter().map(|x| x * x).sum::<f64>() / container.area();
    let r_dynamics = r_dyn;
    let (pos, r_dyn) =
        if do_polish && pos.len() <= SLP_MAX_N { slp(&geo, &pos, r_dyn) } else { (pos, r_dyn) };
    let near = near_constraints(&geo, &pos, r_dyn);
    let thresholds = contact_thresholds(&near.iter().map(|c| c.gap).collect::<Vec<_>>());
    let threshold = thresholds.first().copied();
    let mut final_pos = pos.clone();
    let mut polished = false;
    if do_polish && pos.len() <= POLISH_MAX_N {
        // Try the three most convincing contact sets; keep the densest valid result.
        let mut best_r = r_dyn * (1.0 - 1e-12);
        for &t in thresholds.iter().take(3) {
            if let Some((p, rr)) = polish(&geo, &pos, r_dyn, &near, t) {
                let r_valid = near.iter().map(|c| geo.max_r(c, &p)).fold(rr, f64::min);
                if r_valid >= best_r && r_valid <= r_dyn * (1.0 + 1e-4) {
                    best_r = r_valid;
                    final_pos = p;
                    polished = true;
                }
            }
        }
    }
    // The largest radius these centres allow (every constraint beyond NEAR is far).
    let mut r_final = if polished { f64::INFINITY } else { r_dyn };
    for c in &near {
        r_final = r_final.min(geo.max_r(c, &final_pos));
    }
    if !r_final.is_finite() {
        r_final = r_dyn;
    }
    // Unpolished: contacts are the gaps below the clear jump of the gap
    // distribution if there is one, else below the resolution of the
    // dynamics (a multiple of its distance to jamming).
    let tol = if polished {
        CONTACT_TOLERANCE
    } else {
        threshold.unwrap_or(resolution).clamp(CONTACT_TOLERANCE, MAX_RESOLUTION)
    };
    let (contacts, mut rattlers, min_gap) = analyse(container, &final_pos, &s, r_final, tol);
    if let (false, Some(load)) = (polished, load) {
        // Not jammed to the paper's precision: the dynamics itself says who
        // is held. Disks of the stressed network take part in the collisions
        // that carry the pressure; a rattler only hits its cage now and then.
        let mean = load.iter().sum::<f64>() / load.len().max(1) as f64;
        if mean > 0.0 {
            rattlers = (0..load.len()).filter(|&i| load[i] < RATTLER_LOAD * mean).collect();
        }
    }
    let certified = if polished && final_pos.len() <= SLP_MAX_N {
        certify(&geo, &final_pos, r_final, &contacts)
    } else {
        None
    };
    let disks = final_pos
        .iter()
        .zip(&s)
        .map(|(p, si)| {
            let q = container.canonical(*p);
            Disk { x: q[0], y: q[1], r: si * r_final }
        })
        .collect();
    Packing {
        container,
        disks,
        phi: phi_scale * r_final * r_final,
        phi_dynamics: phi_scale * r_dynamics * r_dynamics,
        contacts,
        rattlers,
        contact_tol: tol,
        min_noncontact_gap: min_gap,
        collisions,
        polished,
        certified,
        stop,
    }
}

/// The packing of disks that have not grown yet (radius zero): density 0,
/// no contacts, every disk a rattler.
fn points(container: Container, pos: &[[f64; 2]], collisions: u64, stop: StopReason) -> Packing {
    let disks = pos
        .iter()
        .map(|p| {
            let q = container.canonical(*p);
            Disk { x: q[0], y: q[1], r: 0.0 }
        })
        .collect();
    Packing {
        container,
        disks,
        phi: 0.0,
        phi_dynamics: 0.0,
        contacts: Vec::new(),
        rattlers: (0..pos.len()).collect(),
        contact_tol: CONTACT_TOLERANCE,
        min_noncontact_gap: NEAR,
        collisions,
        polished: false,
        certified: None,
        stop,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polish_makes_a_slightly_loose_square_lattice_of_four_exact() {
        // Four disks in the unit square: optimum r = 1/4 at the quarter points.
        let pos = vec![[0.25 + 1e-9, 0.25], [0.75, 0.25 - 2e-9], [0.25, 0.75], [0.75 + 1e-9, 0.75 + 1e-9]];
        let s = vec![1.0; 4];
        let r = crate::start::max_radius(&Container::Square, &pos, &s);
        let p = finish_packing(
            Container::Square,
            pos,
            s,
            EndState { r, resolution: 1e-12, load: None, collisions: 0, stop: StopReason::Jammed },
            true,
        );
        assert!(p.polished);
        assert!((p.disks[0].r - 0.25).abs() < 1e-14, "{}", p.disks[0].r);
        // 4 pair contacts + 8 wall contacts, no rattlers.
        assert_eq!(p.contacts.len(), 12);
        assert!(p.rattlers.is_empty());
        // The walls and pairs hold it; the pairs alone do not (the four
        // disks can move apart and grow).
        assert_eq!(p.certified, Some(true));
        let s = vec![1.0; 4];
        let geo = Geometry::new(Container::Square, &s);
        let pos: Vec<[f64; 2]> = p.disks.iter().map(|d| [d.x, d.y]).collect();
        let pairs: Vec<_> = p
            .contacts
            .iter()
            .filter(|c| matches!(c.kind, crate::ContactKind::Pair { .. }))
            .cloned()
            .collect();
        assert_eq!(pairs.len(), 4);
        assert_eq!(crate::polish::certify(&geo, &pos, 0.25, &pairs), Some(false));
        assert_eq!(crate::polish::certify(&geo, &pos, 0.25, &p.contacts), Some(true));
    }
}
