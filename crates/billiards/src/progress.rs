//! What a run reports once per window, the observer that receives it, and
//! the effective expansion rate measured from those reports.

use std::f64::consts::PI;

use crate::container::Container;
use crate::packing::Disk;
use crate::window::FREEZE_PRESSURE;

/// Progress report, once per window.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Collisions so far.
    pub collisions: u64,
    /// Current density.
    pub phi: f64,
    /// Relative growth of the radius over the last window.
    pub rel_growth: f64,
    /// Reduced pressure `Z − 1 = PA/(NkT) − 1` over the last window, from
    /// the collision virial; the relative distance to jamming is about `1/Z`.
    pub pressure: f64,
    /// Simulated time since the start.
    pub time: f64,
}

/// Progress reports and early stopping.
pub trait Observer {
    /// Called once per window; return `false` to stop the run.
    fn progress(&mut self, p: &Progress) -> bool;

    /// Called after each window that [`Observer::progress`] let go on;
    /// `disks()` gives the disks now (centres wrapped into the container's
    /// frame, radii), for an observer that records configurations. Does
    /// nothing by default.
    fn window(&mut self, _p: &Progress, _disks: &dyn Fn() -> Vec<Disk>) {}
}

impl Observer for () {
    fn progress(&mut self, _p: &Progress) -> bool {
        true
    }
}

/// Density from which on the disks order: the hard-disk fluid turns
/// hexatic and solid at φ ≈ 0.70–0.72. The *ordering stretch* of a run, over
/// which [`RateMeter::summary`] reports, runs from the window that reaches
/// this density to the last one below [`FREEZE_PRESSURE`] (from which on
/// the dynamics slows the growth below the nominal rate).
pub const ORDERING_PHI: f64 = 0.70;

/// The effective expansion rate of a run of equal disks, measured from its
/// window reports ([`Progress`]).
///
/// In a window of `W` collisions with reduced pressure `Z − 1` (the collision
/// virial), hard disks of diameter `σ` travel, each, a path
/// `∫v dt = W σ √(2π) / (2 N (Z − 1))` at r.m.s. speed `v` (Enskog: the
/// collision rate per disk is `2ρσg(σ)√(πkT)` and `Z − 1 = (π/2)ρσ²g(σ)`).
/// The effective rate is the diameter growth over that path, `Δσ / ∫v dt`:
/// `E` itself while the speed stays at its rescaled value, less as the
/// disks heat up between rescalings. Over a stretch of windows it is
/// `ΣΔσ / Σ∫v dt`; the heating is `Σ∫v dt / (v₀ ΣΔt)`, `v₀` the rescaled
/// speed (one mean spacing per unit time).
#[derive(Clone, Debug, Default)]
pub struct RateMeter {
    /// Mean spacing √(area / n): the rescaled r.m.s. speed per unit time.
    spacing: f64,
    /// Number of disks.
    n: f64,
    /// Collisions at the last report.
    last_collisions: u64,
    /// Simulated time at the last report.
    last_time: f64,
    /// Sum over the ordering stretch of the diameter growth.
    growth: f64,
    /// Sum over the ordering stretch of the path per disk.
    path: f64,
    /// Sum over the ordering stretch of the simulated time.
    time: f64,
}

impl RateMeter {
    /// A meter for a run of `n` disks in `container`, before its first report.
    pub fn new(container: Container, n: usize) -> RateMeter {
        RateMeter { spacing: (container.area() / n as f64).sqrt(), n: n as f64, ..RateMeter::default() }
    }

    /// Takes one window's report; returns its effective rate and heating,
    /// or `None` if the window had no measurable pressure or length. A
    /// report with fewer collisions than the last one starts a new run (a
    /// restart), whose stretch adds to the summary.
    pub fn window(&mut self, p: &Progress) -> Option<(f64, f64)> {
        if p.collisions < self.last_collisions || p.time < self.last_time {
            self.last_collisions = 0;
            self.last_time = 0.0;
        }
        let collisions = (p.collisions - self.last_collisions) as f64;
        let dt = p.time - self.last_time;
        self.last_collisions = p.collisions;
        self.last_time = p.time;
        if !(p.pressure > 0.0 && dt > 0.0 && p.rel_growth.is_finite()) {
            return None;
        }
        // Equal disks: φ = nπR²/area, so R = ℓ √(φ/π).
        let sigma = 2.0 * self.spacing * (p.phi / PI).sqrt();
        let growth = sigma * p.rel_growth;
        let path = collisions * sigma * (2.0 * PI).sqrt() / (2.0 * self.n * p.pressure);
        if p.phi >= ORDERING_PHI && p.pressure < FREEZE_PRESSURE {
            self.growth += growth;
            self.path += path;
            self.time += dt;
        }
        Some((growth / path, path / (self.spacing * dt)))
    }

    /// Effective rate and heating over the ordering stretch, if the run had one.
    pub fn summary(&self) -> (Option<f64>, Option<f64>) {
        if self.path > 0.0 {
            (Some(self.growth / self.path), Some(self.path / (self.spacing * self.time)))
        } else {
            (None, None)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report(collisions: u64, phi: f64, rel_growth: f64, pressure: f64, time: f64) -> Progress {
        Progress { collisions, phi, rel_growth, pressure, time }
    }

    #[test]
    fn the_rate_meter_sums_only_the_ordering_stretch() {
        let mut m = RateMeter::new(Container::Torus { aspect: 1.0 }, 100);
        // No pressure yet: nothing measured.
        assert_eq!(m.window(&report(1000, 0.5, 1e-2, 0.0, 1.0)), None);
        // Below the ordering density: a rate, but no summary.
        let (e, heat) = m.window(&report(2000, 0.6, 1e-2, 5.0, 2.0)).unwrap();
        assert!(e > 0.0 && heat > 0.0);
        assert_eq!(m.summary(), (None, None));
        // In the stretch: the summary is the window's own rate and heating.
        let (e, heat) = m.window(&report(3000, 0.72, 1e-3, 20.0, 3.0)).unwrap();
        let (se, sh) = m.summary();
        assert_eq!((se.unwrap(), sh.unwrap()), (e, heat));
        // Frozen (Z above the freeze pressure): left out of the summary.
        m.window(&report(4000, 0.8, 1e-6, 2e3, 4.0)).unwrap();
        assert_eq!(m.summary(), (Some(e), Some(heat)));
        // The path of a window: W σ √(2π) / (2 N Z), σ = 2ℓ √(φ/π), ℓ = 0.1.
        let sigma = 2.0 * 0.1 * (0.72 / PI).sqrt();
        let path = 1000.0 * sigma * (2.0 * PI).sqrt() / (2.0 * 100.0 * 20.0);
        assert!((e - sigma * 1e-3 / path).abs() < 1e-12 * e);
        assert!((heat - path / 0.1).abs() < 1e-12 * heat);
    }
}
