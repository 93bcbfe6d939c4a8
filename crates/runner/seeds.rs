//! Running independent work in parallel, for every command: the seeds of an
//! ASC search (run, check, sweep points), billiards seeds and lattice
//! points. One progress bar (drawn only once the work passes a second),
//! one stop flag set by SIGINT or SIGTERM, and the per-item results.
//!
//! ASC seeds take turns on rayon's threads in short slices, fewest trial
//! movements first, each with its own random stream derived from its
//! number, so results do not depend on the thread count or on how the runs
//! were cut. Other work runs whole items on rayon's threads.

use crate::input::run_file::RunPlan;
use cpu_time::ThreadTime;
use densest_asc::{Control, Observer, Outcome, Packing, Phase, Progress, Schedule, SeedSearch, Stage};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::collections::BTreeSet;
use std::io::{IsTerminal, Write};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

/// The signal that asked the work to stop (0: none yet).
fn stop_flag() -> &'static Arc<AtomicUsize> {
    static FLAG: OnceLock<Arc<AtomicUsize>> = OnceLock::new();
    FLAG.get_or_init(|| Arc::new(AtomicUsize::new(0)))
}

/// Makes SIGINT and SIGTERM set the stop flag instead of ending the
/// process, so that a long command can write the best result so far.
pub fn install_stop_handler() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
            // Registration fails only for forbidden signals, which these are not.
            let _ = signal_hook::flag::register_usize(signal, Arc::clone(stop_flag()), signal as usize);
        }
    });
}

/// Whether a signal asked the work to stop.
pub fn stop_requested() -> bool {
    stop_flag().load(Ordering::Relaxed) != 0
}

/// The exit code of a command stopped by a signal: 128 + the signal's
/// number (130 for SIGINT, 143 for SIGTERM), as a shell reports a process
/// killed by it.
pub fn stopped_exit_code() -> ExitCode {
    match stop_flag().load(Ordering::SeqCst) {
        0 => ExitCode::from(130),
        signal => ExitCode::from(128 + signal as u8),
    }
}

/// A progress bar over work items, hidden until the work passes a second.
/// On a stderr that is not a terminal (a log file, a pipe, a batch
/// system's output) no bar is drawn; [`Bar::log`] writes lines there instead.
pub struct Bar {
    bar: ProgressBar,
    started: Instant,
    shown: AtomicBool,
}

impl Bar {
    /// A bar over `len` items called `items` (e.g. "seeds").
    pub fn new(len: u64, items: &str) -> Bar {
        let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
        bar.set_style(
            ProgressStyle::with_template(&format!(
                "{{spinner}} [{{elapsed_precise}}] {items} {{pos}}/{{len}} {{msg}}"
            ))
            .unwrap_or_else(|_| ProgressStyle::default_spinner()),
        );
        Bar { bar, started: Instant::now(), shown: AtomicBool::new(false) }
    }

    /// Sets the message, drawing the bar on stderr once a second has passed.
    pub fn message(&self, message: String) {
        self.bar.set_message(message);
        if !self.shown.load(Ordering::Relaxed) && self.started.elapsed() > Duration::from_secs(1) {
            self.shown.store(true, Ordering::Relaxed);
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        self.bar.tick();
    }

    /// Counts one finished item.
    pub fn inc(&self) {
        self.bar.inc(1);
    }

    /// Writes `line` to stderr when stderr is not a terminal, so that a log
    /// shows the progress that a terminal's bar shows. A line that cannot
    /// be written is dropped: progress is not a result.
    pub fn log(&self, line: &str) {
        let stderr = std::io::stderr();
        if !stderr.is_terminal() {
            let _ = writeln!(stderr.lock(), "densest: {line}");
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// Runs `work` on every item on rayon's threads, counting finished items on
/// `bar`. An item not yet started when a stop is requested is skipped
/// (`None`); `work` itself should watch [`stop_requested`] if it is long.
pub fn run_items<T: Sync, R: Send>(items: &[T], bar: &Bar, work: impl Fn(&T) -> R + Sync) -> Vec<Option<R>> {
    items
        .par_iter()
        .map(|item| {
            if stop_requested() {
                return None;
            }
            let r = work(item);
            bar.inc();
            Some(r)
        })
        .collect()
}

/// One ASC seed's result.
pub struct SeedResult {
    /// Seed number.
    pub seed: u64,
    /// Particles per cell.
    pub basis: usize,
    /// The search outcome.
    pub outcome: Outcome,
    /// CPU time this seed's thread spent on it (not wall time: a loaded
    /// machine that shares the cores does not count).
    pub elapsed: Duration,
    /// Seconds on a core until the best density came within each of
    /// [`TIMED_GAPS`] of the reference (`None`: never, or no reference).
    pub time_to_gap: [Option<f64>; 2],
    /// The last stage that ended at its cycle limit while its best density
    /// was still rising faster than the stage's convergence test allows.
    pub unconverged: Option<CycleLimit>,
}

/// A stage stopped by its `max_cycles` before it converged.
#[derive(Clone, Copy, Debug)]
pub struct CycleLimit {
    /// The stage: main or fine-tuning.
    pub phase: Phase,
    /// Its cycle limit.
    pub max_cycles: usize,
    /// Relative rise of the best density over the stage's last
    /// `window` cycles.
    pub rise: f64,
    /// The stage's convergence window (cycles) and tolerance (relative rise).
    pub window: usize,
    /// See `window`.
    pub tolerance: f64,
}

/// The gaps below the reference density whose first crossing is timed.
pub const TIMED_GAPS: [f64; 2] = [1e-4, 1e-6];

/// How long a seed runs before its thread turns to the seed that is furthest
/// behind.
const SLICE: Duration = Duration::from_millis(5);

/// Observer of one ASC seed: feeds the progress bar and watches the stop flag.
struct SeedObserver<'a> {
    bar: &'a Bar,
    /// Best density and trial movements over all seeds, for the bar.
    shared: &'a Mutex<(f64, u64)>,
    /// This seed's trial movements already added to `shared`.
    counted: u64,
    /// Reference density, for the times to reach it.
    reference: Option<f64>,
    /// Seconds on a core until the best density came within each gap.
    reached: [Option<f64>; 2],
    /// CPU time before the current slice, and the CPU clock of the
    /// slice's thread at its start.
    on_core: Duration,
    slice_started: Duration,
    /// Trial movements so far.
    trial_moves: u64,
    /// The schedule, for the stages' cycle limits and convergence tests.
    schedule: &'a Schedule,
    /// The best density when the current stage had `window` cycles left.
    window_start: Option<f64>,
    /// See [`SeedResult::unconverged`].
    unconverged: Option<CycleLimit>,
}

impl SeedObserver<'_> {
    /// CPU time so far (called on the slice's thread).
    fn on_core(&self) -> Duration {
        self.on_core + thread_cpu().saturating_sub(self.slice_started)
    }

    /// Starts a slice on this thread: its CPU clock is read here.
    fn begin_slice(&mut self) {
        self.slice_started = thread_cpu();
    }

    /// Ends the slice begun on this thread, adding its CPU time.
    fn end_slice(&mut self) {
        self.on_core += thread_cpu().saturating_sub(self.slice_started);
    }

    /// Watches the main and fine-tuning stages for an end at their cycle
    /// limit before their convergence test passed.
    fn watch_cycle_limit(&mut self, p: &Progress<'_>) {
        let stage: Option<&Stage> = match p.phase {
            Phase::Main => Some(&self.schedule.main),
            Phase::FineTune => self.schedule.fine_tune.as_ref().map(|f| &f.stage),
            Phase::Quench | Phase::Polish => None,
        };
        let Some(stage) = stage else { return };
        let window = stage.convergence_window.min(p.max_cycles);
        if p.cycle == (p.max_cycles - window).max(1) {
            self.window_start = Some(p.best_phi);
        }
        if p.cycle == p.max_cycles
            && let Some(then) = self.window_start.take()
        {
            let rise = (p.best_phi - then) / p.best_phi;
            if rise > stage.convergence_tol {
                self.unconverged = Some(CycleLimit {
                    phase: p.phase,
                    max_cycles: p.max_cycles,
                    rise,
                    window,
                    tolerance: stage.convergence_tol,
                });
            }
        }
    }
}

impl Observer for SeedObserver<'_> {
    fn cycle(&mut self, p: &Progress<'_>) -> Control {
        if stop_requested() {
            return Control::Stop;
        }
        self.trial_moves = p.trial_moves;
        self.watch_cycle_limit(p);
        if let Some(r) = self.reference {
            let on_core = self.on_core().as_secs_f64();
            for (slot, gap) in self.reached.iter_mut().zip(TIMED_GAPS) {
                if slot.is_none() && r - p.best_phi < gap {
                    *slot = Some(on_core);
                }
            }
        }
        if p.cycle.is_multiple_of(16) {
            let mut shared = self.shared.lock().expect("progress lock");
            let (best, moves) = &mut *shared;
            *best = best.max(p.best_phi);
            *moves += p.trial_moves - self.counted;
            self.counted = p.trial_moves;
            self.bar.message(format!("best φ {best:.9}, {:.1} M trial movements", *moves as f64 * 1e-6));
        }
        Control::Continue
    }
}

/// The CPU time of the calling thread so far.
fn thread_cpu() -> Duration {
    ThreadTime::now().as_duration()
}

/// One ASC search to run: a seed at a basis size, with packings of that
/// size to quench from besides the random starts.
pub struct AscTask {
    /// Seed number: the random stream is `ChaCha8Rng::seed_from_u64(seed)`.
    pub seed: u64,
    /// Particles per cell.
    pub basis: usize,
    /// Given starts ([`SeedSearch::from_random_with_starts`]).
    pub starts: Vec<Packing>,
}

/// The search `task` runs with the plan's shape and schedule: from `start`
/// if given, else from random starts and the task's own starts.
fn seed_search<'a>(plan: &'a RunPlan, start: Option<&Packing>, task: AscTask) -> SeedSearch<'a> {
    let shape = &plan.shape.shape;
    match start {
        Some(p) => SeedSearch::from_start(shape, p.clone(), &plan.schedule),
        None => SeedSearch::from_random_with_starts(
            shape,
            task.basis,
            plan.start_density,
            &plan.schedule,
            task.starts,
        ),
    }
}

/// Runs `task` whole on this thread with `observer`: the search
/// [`run_asc_tasks`] runs for it, move for move (its result depends only
/// on the task), so a result can be replayed to watch its packings.
pub fn replay_asc_task(
    plan: &RunPlan,
    start: Option<&Packing>,
    task: AscTask,
    observer: &mut impl Observer,
) -> Outcome {
    let mut rng = ChaCha8Rng::seed_from_u64(task.seed);
    seed_search(plan, start, task).run(&mut rng, observer)
}

/// One seed between its slices.
struct SeedTask<'a> {
    search: SeedSearch<'a>,
    rng: ChaCha8Rng,
    observer: SeedObserver<'a>,
}

/// Runs every task on rayon's threads with the plan's shape and schedule,
/// from `start` if given, else from random starts and the task's own
/// starts. The tasks take turns: a thread runs a task for a slice, then
/// turns to the task with the fewest trial movements, so tasks of unequal
/// cost per movement finish together and a slower core simply does fewer
/// slices. Each result depends only on its task (seed, size, starts), not
/// on how its run was cut. Results are ordered by basis size, then seed.
pub fn run_asc_tasks(
    plan: &RunPlan,
    start: Option<&Packing>,
    tasks: Vec<AscTask>,
    reference: Option<f64>,
    bar: &Bar,
) -> Vec<SeedResult> {
    let shared = Mutex::new((0.0, 0));
    let labels: Vec<(u64, usize)> = tasks.iter().map(|t| (t.seed, t.basis)).collect();
    let tasks: Vec<Mutex<SeedTask<'_>>> = tasks
        .into_iter()
        .map(|task| {
            let observer = SeedObserver {
                bar,
                shared: &shared,
                counted: 0,
                reference,
                reached: [None; 2],
                on_core: Duration::ZERO,
                slice_started: Duration::ZERO,
                trial_moves: 0,
                schedule: &plan.schedule,
                window_start: None,
                unconverged: None,
            };
            let rng = ChaCha8Rng::seed_from_u64(task.seed);
            Mutex::new(SeedTask { search: seed_search(plan, start, task), rng, observer })
        })
        .collect();
    // Tasks waiting for a thread, by (trial movements, index).
    let waiting = Mutex::new((0..tasks.len()).map(|i| (0u64, i)).collect::<BTreeSet<_>>());
    let results = Mutex::new(Vec::new());
    let worker = || {
        loop {
            // (The queue's lock must not be held while the seed runs.)
            let next = waiting.lock().expect("seed queue").pop_first();
            let Some((_, index)) = next else { break };
            // Only the thread that took the task from the queue locks it.
            let mut guard = tasks[index].lock().expect("seed");
            let task = &mut *guard;
            let t0 = Instant::now();
            task.observer.begin_slice();
            let outcome = task.search.advance(&mut task.rng, &mut task.observer, || t0.elapsed() < SLICE);
            task.observer.end_slice();
            let (elapsed, time_to_gap, moves, unconverged) = (
                task.observer.on_core,
                task.observer.reached,
                task.observer.trial_moves,
                task.observer.unconverged,
            );
            drop(guard);
            match outcome {
                Some(outcome) => {
                    bar.inc();
                    let (seed, basis) = labels[index];
                    results.lock().expect("results").push(SeedResult {
                        seed,
                        basis,
                        outcome,
                        elapsed,
                        time_to_gap,
                        unconverged,
                    });
                }
                None => {
                    waiting.lock().expect("seed queue").insert((moves, index));
                }
            }
        }
    };
    rayon::scope(|scope| {
        for _ in 0..rayon::current_num_threads() {
            scope.spawn(|_| worker());
        }
    });
    let mut results = results.into_inner().expect("results");
    results.sort_by_key(|r| (r.basis, r.seed));
    results
}
