//! Long Rust work on rayon's threads, watched from the calling Python
//! thread: with the GIL released, that thread wakes a few times a second,
//! takes the GIL, checks for Ctrl-C and hands the latest progress report to
//! the Python callback. A callback returning `False`, raising, or a Ctrl-C
//! sets the stop flag the work polls.

use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// How often the calling thread wakes to look at the work.
const POLL: Duration = Duration::from_millis(20);

/// How often the progress callback is called at most.
const CALLBACK_EVERY: Duration = Duration::from_millis(200);

/// One value of a progress report.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Value {
    /// A count or an index.
    Int(u64),
    /// A measured number.
    Float(f64),
}

/// A progress report: named values, handed to the callback as a dict.
pub(crate) type Report = Vec<(&'static str, Value)>;

/// What the work and the watching thread share: the stop flag and the
/// latest report.
#[derive(Default)]
pub(crate) struct Watch {
    stop: AtomicBool,
    latest: Mutex<Option<Report>>,
}

impl Watch {
    /// Whether the work should stop.
    pub(crate) fn stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }

    /// Replaces the latest report.
    pub(crate) fn report(&self, report: Report) {
        if let Ok(mut latest) = self.latest.lock() {
            *latest = Some(report);
        }
    }
}

/// Runs `work` with the GIL released on another thread while this one
/// watches it (see the module notes). Returns the work's result, whether
/// it was asked to stop, and the callback's exception if it raised one (a
/// Ctrl-C is a stop, not an error).
pub(crate) fn watched<R: Send>(
    py: Python<'_>,
    callback: Option<&Py<PyAny>>,
    watch: &Watch,
    work: impl FnOnce() -> R + Send,
) -> (R, bool, Option<PyErr>) {
    let mut error = None;
    let result = py.detach(|| {
        std::thread::scope(|scope| {
            let handle = scope.spawn(work);
            let mut last = Instant::now();
            while !handle.is_finished() {
                std::thread::sleep(POLL);
                if last.elapsed() < CALLBACK_EVERY || watch.stopped() {
                    continue;
                }
                last = Instant::now();
                let report = watch.latest.lock().ok().and_then(|l| l.clone());
                let outcome = Python::attach(|py| -> PyResult<bool> {
                    py.check_signals()?;
                    match (callback, report) {
                        (Some(cb), Some(report)) => {
                            let info = PyDict::new(py);
                            for (key, value) in report {
                                match value {
                                    Value::Int(v) => info.set_item(key, v)?,
                                    Value::Float(v) => info.set_item(key, v)?,
                                }
                            }
                            let r = cb.call1(py, (info,))?;
                            Ok(!r.bind(py).is(PyBool::new(py, false).as_any()))
                        }
                        _ => Ok(true),
                    }
                });
                match outcome {
                    Ok(true) => {}
                    Ok(false) => watch.stop.store(true, Ordering::Relaxed),
                    Err(e) => {
                        watch.stop.store(true, Ordering::Relaxed);
                        error = Some(e);
                    }
                }
            }
            handle.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic))
        })
    });
    let error = error.filter(|e| !e.is_instance_of::<PyKeyboardInterrupt>(py));
    (result, watch.stopped(), error)
}
