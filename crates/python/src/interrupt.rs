//! Long calls off the interpreter: the work runs on its own thread with the GIL released,
//! while the calling (main) thread checks Python's signals every few milliseconds. Ctrl-C sets
//! the run's stop flag (the flag the command line's Ctrl-C handler sets), waits for the work
//! to stop cleanly, then raises `KeyboardInterrupt`.

use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How often the calling thread looks at Python's signals.
const POLL: Duration = Duration::from_millis(20);

/// Runs `work` on a scoped thread, the GIL released; on a pending signal (Ctrl-C), sets `stop`
/// (when the work has one), lets the work finish and returns the signal's exception.
pub fn run<T: Send>(
    py: Python<'_>,
    stop: Option<&Arc<AtomicBool>>,
    work: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    std::thread::scope(|scope| {
        let handle = scope.spawn(work);
        let mut signal: Option<PyErr> = None;
        loop {
            let done = py.detach(|| {
                let t0 = Instant::now();
                while !handle.is_finished() && t0.elapsed() < POLL {
                    std::thread::sleep(Duration::from_millis(2));
                }
                handle.is_finished()
            });
            if done {
                break;
            }
            if signal.is_none() {
                if let Err(e) = py.check_signals() {
                    if let Some(stop) = stop {
                        stop.store(true, Ordering::SeqCst);
                    }
                    signal = Some(e);
                }
            }
        }
        let out = match handle.join() {
            Ok(out) => out,
            // a panic of the engine is a bug: re-raise it (PyO3 turns it into PanicException)
            Err(panic) => std::panic::resume_unwind(panic),
        };
        match signal {
            Some(e) => Err(e),
            None => Ok(out),
        }
    })
}
