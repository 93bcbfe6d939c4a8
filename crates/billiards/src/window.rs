//! Windows of collisions: the pressure measured over each, the growth rate
//! it sets for the next, and the rules that end a run.
//!
//! Every `window` collisions the velocities are rescaled (the heat drain),
//! the reduced pressure of the window is read off the collision virial,
//! and the growth rate for the next window is chosen: the nominal one,
//! slowed near jamming (see [`Schedule::growth_rate`]). The run stops when
//! the radius grew by less than a threshold over a window, or at the
//! collision limit.

/// Fraction of the estimated distance to jamming the radius may grow by in
/// one window (see [`Schedule::growth_rate`]).
const APPROACH: f64 = 0.25;

/// The growth is slowed only once the reduced pressure exceeds this, when
/// the disks are within about 1/1000 of a radius of their final places and
/// the structure (grains, their boundaries) is frozen: before that the
/// expansion rate E alone sets the structure.
pub const FREEZE_PRESSURE: f64 = 1e3;

/// What one window of collisions measures: the collision virial, the
/// time-integrated kinetic energy, and the momentum each body received.
#[derive(Clone, Debug)]
pub(crate) struct Meter {
    /// Sum over this window's pair collisions of the normal momentum
    /// transfer times the contact distance (the collision virial).
    virial: f64,
    /// Reduced pressure `PA/(NkT) − 1` of the last window (0 before the first).
    pressure: f64,
    /// Time-integrated kinetic energy of the window so far.
    ke_dt: f64,
    /// Simulated time of the window so far (closed stretches).
    window_dt: f64,
    /// Per body: normal momentum received in pair collisions this window.
    load: Vec<f64>,
    /// The same over the last finished window.
    last_load: Vec<f64>,
}

impl Meter {
    /// A meter for `n` bodies, before the first window.
    pub fn new(n: usize) -> Meter {
        Meter {
            virial: 0.0,
            pressure: 0.0,
            ke_dt: 0.0,
            window_dt: 0.0,
            load: vec![0.0; n],
            last_load: vec![0.0; n],
        }
    }

    /// Records a pair collision of `i` and `j` with momentum transfer `k`
    /// (negative) at contact distance `len`.
    #[inline]
    pub fn pair(&mut self, i: usize, j: usize, k: f64, len: f64) {
        self.virial -= k * len;
        self.load[i] -= k;
        self.load[j] -= k;
    }

    /// Adds a stretch of `dt` of constant kinetic scale, over which `Σ|v|²`
    /// grew from `v2_start` to `v2_end` (smoothly: KE is averaged).
    pub fn add_stretch(&mut self, v2_start: f64, v2_end: f64, dt: f64) {
        self.ke_dt += 0.25 * (v2_start + v2_end) * dt;
        self.window_dt += dt;
    }

    /// Ends the window at base radius `r`: starts the next one, and returns
    /// the window's reduced pressure `Z` and its length in time, if they
    /// could be measured (then `Z` is also kept as [`Meter::pressure`]).
    pub fn close(&mut self, r: f64) -> Option<(f64, f64)> {
        let ke = std::mem::take(&mut self.ke_dt);
        let dt = std::mem::take(&mut self.window_dt);
        let virial = std::mem::take(&mut self.virial);
        std::mem::swap(&mut self.load, &mut self.last_load);
        self.load.iter_mut().for_each(|x| *x = 0.0);
        if !(dt > 0.0 && ke > 0.0 && virial > 0.0 && r > 0.0) {
            return None;
        }
        let z = virial / (2.0 * ke);
        self.pressure = z;
        Some((z, dt))
    }

    /// Reduced pressure of the last measured window (0 before the first).
    pub fn pressure(&self) -> f64 {
        self.pressure
    }

    /// Per body: momentum received over the last finished window.
    pub fn last_load(&self) -> &[f64] {
        &self.last_load
    }

    /// Renumbers the bodies: new body `k` is old body `order[k]`.
    pub fn permute(&mut self, order: &[usize]) {
        self.load = order.iter().map(|&k| self.load[k]).collect();
        self.last_load = order.iter().map(|&k| self.last_load[k]).collect();
    }
}

/// When windows end, the growth rate each sets, and when the run stops.
#[derive(Clone, Debug)]
pub(crate) struct Schedule {
    /// Collisions per window.
    window: u64,
    /// Collision count at which the present window ends.
    next_window: u64,
    /// Relative growth of the radius per window below which the run stops.
    stop_growth: f64,
    /// Collision count at which the run stops.
    max_collisions: u64,
    /// Base radius at the end of the last window.
    last_r: f64,
    /// Growth rate of the base radius asked for (the expansion rate E).
    g_nominal: f64,
}

impl Schedule {
    /// Windows of `window` collisions from a base radius `r0` growing at
    /// `g_nominal`, stopping below a relative growth of `stop_growth` per
    /// window or at `max_collisions`.
    pub fn new(window: u64, stop_growth: f64, max_collisions: u64, r0: f64, g_nominal: f64) -> Schedule {
        Schedule { window, next_window: window, stop_growth, max_collisions, last_r: r0, g_nominal }
    }

    /// Collision count at which the present window ends.
    #[inline]
    pub fn next_window(&self) -> u64 {
        self.next_window
    }

    /// Collision count at which the run stops.
    pub fn max_collisions(&self) -> u64 {
        self.max_collisions
    }

    /// Ends the window at `collisions` collisions and base radius `r`;
    /// returns the relative growth of the radius over it.
    pub fn end(&mut self, collisions: u64, r: f64) -> f64 {
        self.next_window = collisions.saturating_add(self.window);
        let growth = if r > 0.0 { (r - self.last_r) / r } else { f64::INFINITY };
        self.last_r = r;
        growth
    }

    /// Whether a window that grew the radius by `growth` ends the run.
    pub fn jammed(&self, growth: f64) -> bool {
        growth < self.stop_growth
    }

    /// Growth rate for the next window, at base radius `r`, given the
    /// reduced pressure `Z` and the length of the last window (if
    /// measured): the nominal one, unless that would grow the radius by
    /// more than [`APPROACH`] of its estimated distance to jamming within
    /// one window.
    ///
    /// Near jamming the reduced pressure `Z = PA/(NkT)` of hard disks is
    /// `≈ 1/(1 − R/R_J)`, and `Z − 1` is the collision virial over
    /// `2 Δt · KE`. Slowing the growth as `Z` rises keeps every window a
    /// small step of a quasi-static compression, so the disks can relax
    /// (straighten out, buckle chains) before the contacts close; at the
    /// nominal rate a fast run arrests in a Zeno sequence of collisions
    /// along nearly straight chains, long before the packing is
    /// mechanically jammed.
    pub fn growth_rate(&self, r: f64, measured: Option<(f64, f64)>) -> f64 {
        let Some((z, dt)) = measured else {
            return self.g_nominal;
        };
        if z < FREEZE_PRESSURE {
            return self.g_nominal;
        }
        // Relative distance to jamming ≈ 1/Z; allow APPROACH of it per window.
        let g = APPROACH * r / (z * dt);
        g.min(self.g_nominal)
    }
}
