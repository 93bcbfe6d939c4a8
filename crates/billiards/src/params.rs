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

    /// The window actually used (automatic: `50 n`, at least 5000).
    pub fn effective_window(&self) -> u64 {
        if self.window > 0 { self.window } else { (50 * self.n as u64).max(5000) }
    }
}

/// The error for parameter `name`, refused for `reason`.
pub(crate) fn invalid(name: &'static str, reason: impl Into<String>) -> BilliardsError {
    BilliardsError::InvalidParameter { name, reason: reason.into() }
}
