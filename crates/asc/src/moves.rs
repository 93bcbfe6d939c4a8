//! Sizes of the random movements and the random-strain step, each adapted
//! from its own success rate.

use nalgebra::Matrix2;
use rand::Rng;

/// Maximum translation and rotation of a trial movement, steered towards a
/// target acceptance rate once per cycle.
#[derive(Clone, Debug)]
pub(crate) struct MoveSizes {
    /// Maximum translation per axis (length).
    pub(crate) translation: f64,
    /// Maximum rotation (radians).
    pub(crate) rotation: f64,
    max_translation: f64,
    tried: [u64; 2],
    accepted: [u64; 2],
}

/// Factor by which a size changes per cycle when its acceptance is off target.
const ADAPT_FACTOR: f64 = 1.15;
/// Smallest size kept, relative to the largest (stops underflow when jammed).
const SMALLEST_SIZE: f64 = 1e-13;

impl MoveSizes {
    /// Starts from the given maxima; translations never exceed `radius`.
    pub(crate) fn new(translation: f64, rotation: f64, radius: f64) -> MoveSizes {
        MoveSizes { translation, rotation, max_translation: radius, tried: [0; 2], accepted: [0; 2] }
    }

    /// Counts a trial translation.
    pub(crate) fn record_translation(&mut self, accepted: bool) {
        self.tried[0] += 1;
        self.accepted[0] += u64::from(accepted);
    }

    /// Counts a trial rotation.
    pub(crate) fn record_rotation(&mut self, accepted: bool) {
        self.tried[1] += 1;
        self.accepted[1] += u64::from(accepted);
    }

    /// Shrinks a size whose acceptance fell below `target`, grows one above
    /// it, and resets the counts.
    pub(crate) fn adapt(&mut self, target: f64) {
        let step = |size: &mut f64, tried: u64, acc: u64, cap: f64| {
            if tried == 0 {
                return;
            }
            let rate = acc as f64 / tried as f64;
            if rate < target {
                *size /= ADAPT_FACTOR;
            } else {
                *size *= ADAPT_FACTOR;
            }
            *size = size.clamp(cap * SMALLEST_SIZE, cap);
        };
        step(&mut self.translation, self.tried[0], self.accepted[0], self.max_translation);
        step(&mut self.rotation, self.tried[1], self.accepted[1], std::f64::consts::PI);
        self.tried = [0; 2];
        self.accepted = [0; 2];
    }
}

/// The random-strain step: `Λ' = (I + ε) Λ` with a random symmetric `ε`
/// (components uniform in `±max`), turned into a compression unless an uphill
/// (expanding) strain is drawn with probability `uphill`. Up to `attempts`
/// tries, the maximum shrinking by `shrink` after each failure.
#[derive(Clone, Debug, PartialEq)]
pub struct StrainStep {
    /// Maximum strain component at the first attempt of a step.
    pub max: f64,
    /// Attempts per step.
    pub attempts: usize,
    /// Ratio applied to the maximum after a failed attempt.
    pub shrink: f64,
    /// Probability of keeping an expanding strain.
    pub uphill: f64,
    /// Upper bound on `max` as it adapts.
    pub cap: f64,
}

impl Default for StrainStep {
    fn default() -> StrainStep {
        StrainStep { max: 0.05, attempts: 40, shrink: 0.6, uphill: 0.05, cap: 0.1 }
    }
}

impl StrainStep {
    /// Draws `ε` with components in `±max`, biased to shrink the cell.
    pub(crate) fn sample<R: Rng>(&self, max: f64, rng: &mut R) -> Matrix2<f64> {
        let mut u = || max * (2.0 * rng.random::<f64>() - 1.0);
        let (e11, e22, e12) = (u(), u(), u());
        let mut eps = Matrix2::new(e11, e12, e12, e22);
        let expanding = (Matrix2::identity() + eps).determinant() > 1.0;
        if expanding && rng.random::<f64>() >= self.uphill {
            eps = -eps;
        }
        eps
    }

    /// After a success: the next step starts from a few times the size that
    /// worked (the paper restores a fixed maximum; tracking the size that
    /// works saves the failing attempts near jamming).
    pub(crate) fn record_success(&mut self, attempt: usize, max: f64) {
        self.max = if attempt == 0 { (2.0 * max).min(self.cap) } else { (4.0 * max).min(self.cap) };
    }

    /// After a step with no success: start the next one smaller.
    pub(crate) fn record_failure(&mut self) {
        self.max = (self.max * self.shrink.powi(self.attempts as i32 / 2)).max(1e-15);
    }
}
