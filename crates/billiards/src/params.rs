//! The parameters of a run, its starting configuration, and what can go
//! wrong in setting it up or running it.

use thiserror::Error;

use crate::container::Container;

/// What can go wrong when setting up or running a packing.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum BilliardsError {
    /// A parameter is out of its range.
    #[error("invalid parameter {name}: {reason}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// Why it was refused.
        reason: String,
    },
    /// A periodic cell too small for the number of disks (a disk could touch
    /// two images of the same disk).
    #[error("{n} disks are too few for the periodic {container}: need at least {min}")]
    TooFewDisks {
        /// The number asked for.
        n: usize,
        /// The container.
        container: &'static str,
        /// The smallest supported number.
        min: usize,
    },
    /// A given starting configuration overlaps or leaves the container.
    #[error("starting configuration is not a packing: {0}")]
    BadStart(String),
    /// The dynamics produced non-finite numbers.
    #[error("numerical failure: {0}")]
    Numerical(String),
    /// The memory a run of this many disks needs is not available.
    #[error("{n} disks need about {bytes} bytes of memory, which cannot be allocated")]
    OutOfMemory {
        /// The number of disks asked for.
        n: usize,
        /// The estimated memory of the run.
        bytes: usize,
    },
}

/// Largest number of disks of a run: the largest size tried end to end
/// (10,000,000 disks on the square torus: 4.2 GB, set-up to the first
/// collision, the analysis of the result and its files and pictures,
/// exit 0 in 235 s on a loaded machine; a million reach their first
/// collision in under 2 s). The event loop's 28-bit body index would
/// allow 268 million, but the earlier limit of 50 million (20 GB at
/// [`BYTES_PER_DISK`]) was never run, and beyond this size the memory of
/// the result's analysis and files grows past what a workstation has.
pub const MAX_DISKS: usize = 10_000_000;

/// Estimated memory of a run per disk, in bytes: the body, its neighbour
/// list, anchor and reach, its share of the cell lists, its calendar entry
/// and ring buckets, its momentum loads, and the start and end states.
pub const BYTES_PER_DISK: usize = 400;

/// Slowest expansion rate `E` accepted. Below it a window can grow the
/// radius of a given start by less than the stop threshold before the
/// disks have moved, ending the run as if jammed.
pub const MIN_RATE: f64 = 1e-9;

/// Fastest expansion rate `E` accepted. Faster runs give the same packings
/// (the disks heat up between rescalings, and the effective rate
/// saturates); far beyond it the velocity kicks, which grow with `E`,
/// overflow.
pub const MAX_RATE: f64 = 1e6;

/// Asks the allocator for `n` disks' worth of memory ([`BYTES_PER_DISK`]
/// each) and gives it back at once: a request the system cannot grant is
/// refused here, before any of the run's arrays is allocated, rather than
/// aborting the process halfway through setting up.
pub(crate) fn check_memory(n: usize) -> Result<(), BilliardsError> {
    let bytes = n.saturating_mul(BYTES_PER_DISK);
    let mut probe: Vec<u8> = Vec::new();
    probe.try_reserve_exact(bytes).map_err(|_| BilliardsError::OutOfMemory { n, bytes })
}

/// How the disks start.
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    /// Uniform random points of zero radius.
    Random,
    /// Given centres; the disks start at `shrink` times the largest radius
    /// these centres allow.
    Positions {
        /// Disk centres, inside the container.
        positions: Vec<[f64; 2]>,
        /// Fraction (in (0, 1]) of the largest non-overlapping radius to start from.
        shrink: f64,
    },
}

/// Parameters of one packing run.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// The container.
    pub container: Container,
    /// Number of disks.
    pub n: usize,
    /// Expansion rate `E`: diameter growth per unit time, in mean spacings.
    pub rate: f64,
    /// Stop when the relative growth of the radius over one window falls below this.
    pub stop_growth: f64,
    /// Collisions per window (velocity rescaling and the stop test); 0 = automatic.
    pub window: u64,
    /// Hard limit on the number of collisions.
    pub max_collisions: u64,
    /// Starting configuration.
    pub start: Start,
    /// `λ`: disk 0 of a random start (or the most central given disk) has
    /// diameter `1 + λ` times the others'.
    pub enlarge: f64,
    /// Whether to polish the jammed configuration (Gauss–Newton on the contacts).
    pub polish: bool,
}

impl Params {
    /// Default parameters for `n` disks in `container`.
    pub fn new(container: Container, n: usize) -> Params {
        Params {
            container,
            n,
            rate: 0.001,
            stop_growth: 1e-12,
            window: 0,
            max_collisions: 2_000_000_000,
            start: Start::Random,
            enlarge: 0.0,
            polish: true,
        }
    }

    /// Checks every parameter against its range; the error names the
    /// parameter (as [`BilliardsError::InvalidParameter`]).
    ///
    /// Ranges: `n` in 1 ..= [`MAX_DISKS`]; `rate` in [`MIN_RATE`] ..=
    /// [`MAX_RATE`]; `stop_growth` finite and non-negative;
    /// `max_collisions` at least 1; `enlarge` in [0, 10]; the aspect of a torus or
    /// strip in [1e-3, 1e3]; the `shrink` of a given start in (0, 1].
    pub fn validate(&self) -> Result<(), BilliardsError> {
        if let Container::Torus { aspect } | Container::Strip { aspect } = self.container {
            if !(aspect.is_finite() && aspect > 0.0) {
                return Err(invalid("aspect", format!("must be a positive number, got {aspect}")));
            }
            if !(1e-3..=1e3).contains(&aspect) {
                return Err(invalid("aspect", format!("must be between 1e-3 and 1e3, got {aspect}")));
            }
        }
        let n = self.n;
        if n == 0 {
            return Err(invalid("n", "need at least one disk"));
        }
        if n > MAX_DISKS {
            return Err(invalid("n", format!("{n} disks is more than this code supports ({MAX_DISKS})")));
        }
        if !(self.rate.is_finite() && self.rate > 0.0) {
            return Err(invalid("rate", format!("expansion rate E must be positive, got {}", self.rate)));
        }
        if !(MIN_RATE..=MAX_RATE).contains(&self.rate) {
            return Err(invalid(
                "rate",
                format!(
                    "expansion rate E must be between {MIN_RATE:e} and {MAX_RATE:e}, got {:e}",
                    self.rate
                ),
            ));
        }
        if !(self.stop_growth.is_finite() && self.stop_growth >= 0.0) {
            return Err(invalid("stop", format!("must be a non-negative number, got {}", self.stop_growth)));
        }
        if self.max_collisions == 0 {
            return Err(invalid("max_collisions", "must be at least 1: no collision, no packing"));
        }
        if !(self.enlarge.is_finite() && self.enlarge >= 0.0 && self.enlarge <= 10.0) {
            return Err(invalid("enlarge", format!("λ must be in [0, 10], got {}", self.enlarge)));
        }
        if let Start::Positions { shrink, .. } = self.start
            && !(shrink.is_finite() && shrink > 0.0 && shrink <= 1.0)
        {
            return Err(invalid("shrink", format!("must be in (0, 1], got {shrink}")));
        }
        Ok(())
    }

    /// The window actually used (automatic: `50 n`, at least 5000).
    pub fn effective_window(&self) -> u64 {
        if self.window > 0 { self.window } else { (50 * self.n as u64).max(5000) }
    }
}

/// The error for parameter `name`, refused for `reason`.
pub(crate) fn invalid(name: &'static str, reason: impl Into<String>) -> BilliardsError {
    BilliardsError::InvalidParameter { name, reason: reason.into() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memory_that_cannot_be_had_is_a_named_error_not_an_abort() {
        // More than the address space: the allocator refuses, and so does the check.
        let n = usize::MAX / BYTES_PER_DISK;
        assert!(matches!(check_memory(n), Err(BilliardsError::OutOfMemory { n: m, .. }) if m == n));
        // A small run's memory is there.
        assert_eq!(check_memory(1000), Ok(()));
    }
}
