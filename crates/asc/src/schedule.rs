//! The schedule of a seed's search: its quenches and their starts, the main
//! stage, fine-tuning and polishing, with the paper's settings as defaults.

use crate::moves::StrainStep;
use crate::polish::Polish;
use crate::start::StartKind;

/// Parameters of one ASC stage.
#[derive(Clone, Debug, PartialEq)]
pub struct Stage {
    /// Trial movements per particle per cycle (the paper uses ≥ 500).
    pub moves_per_particle: usize,
    /// Upper bound on the number of cycles.
    pub max_cycles: usize,
    /// Probability that a trial movement is a rotation (else a translation).
    pub rotation_probability: f64,
    /// Rotate particles in pairs `(0, 1), (2, 3), …`: a trial rotation of
    /// one turns its partner by the same angle (both about their own
    /// centroids), so pairs started inverted ([`StartKind::InvertedPairs`])
    /// stay inverted and the stage searches double lattices only. Quenches
    /// from inverted starts ([`StartKind`]) always rotate in pairs.
    pub paired_rotations: bool,
    /// Acceptance rate the movement sizes are steered towards.
    pub target_acceptance: f64,
    /// Initial maximum translation, in units of the circumradius.
    pub translation: f64,
    /// Initial maximum rotation, radians.
    pub rotation: f64,
    /// Random-strain settings.
    pub strain: StrainStep,
    /// Stop when the best density has grown by less than `convergence_tol`
    /// (relative) over the last `convergence_window` cycles.
    pub convergence_window: usize,
    /// See `convergence_window`.
    pub convergence_tol: f64,
    /// When the search stalls, restart from the best packing with the cell
    /// expanded by this much (relative, per length), then by `reexpand_ratio`
    /// times less at each further stall, until below `min_reexpansion`. Zero
    /// disables it: the stage then ends at its first stall.
    pub reexpansion: f64,
    /// See `reexpansion`.
    pub reexpand_ratio: f64,
    /// See `reexpansion`.
    pub min_reexpansion: f64,
}

impl Default for Stage {
    fn default() -> Stage {
        Stage {
            moves_per_particle: 100,
            max_cycles: 20_000,
            rotation_probability: 0.5,
            paired_rotations: false,
            target_acceptance: 0.4,
            translation: 0.2,
            rotation: 0.3,
            strain: StrainStep::default(),
            convergence_window: 200,
            convergence_tol: 1e-9,
            reexpansion: 1e-2,
            reexpand_ratio: 0.5,
            min_reexpansion: 1e-7,
        }
    }
}

/// The whole schedule: quick compressions from random starts, the main
/// search from the densest of them, for convex shapes fine-tuning, and the
/// polishing stage.
#[derive(Clone, Debug, PartialEq)]
pub struct Schedule {
    /// Independent compressions from random dilute starts (each stops at
    /// its first stall) before the main search continues from the densest;
    /// only used by [`crate::search_from_random`].
    pub quenches: usize,
    /// How the quenches' starts are made (only used by [`crate::search_from_random`]).
    pub starts: StartKind,
    /// The main compression.
    pub main: Stage,
    /// Fine-tuning from the best packing (convex shapes only; `None` skips it).
    pub fine_tune: Option<FineTune>,
    /// Deterministic polishing (sequential linear programming) of the best
    /// packing whenever a quench or stage stalls, and at the end (`None`
    /// skips it).
    pub polish: Option<Polish>,
}

impl Default for Schedule {
    fn default() -> Schedule {
        Schedule {
            quenches: 8,
            starts: StartKind::Random,
            main: Stage::default(),
            fine_tune: Some(FineTune::default()),
            polish: Some(Polish::default()),
        }
    }
}

/// Fine-tuning: restart from the best packing with the cell expanded by
/// `expansion` (relative, per length) and movements and strains scaled down.
#[derive(Clone, Debug, PartialEq)]
pub struct FineTune {
    /// Relative expansion of the cell's lengths before restarting.
    pub expansion: f64,
    /// The stage to run (with small movements and strains).
    pub stage: Stage,
}

impl Default for FineTune {
    fn default() -> FineTune {
        FineTune {
            expansion: 1e-6,
            stage: Stage {
                translation: 1e-4,
                rotation: 1e-4,
                strain: StrainStep { max: 1e-5, ..StrainStep::default() },
                max_cycles: 5_000,
                convergence_window: 300,
                reexpansion: 0.0,
                ..Stage::default()
            },
        }
    }
}
