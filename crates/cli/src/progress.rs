//! Progress of a long per-pose computation (`compare --fidelity mesh`): an indicatif bar on a
//! terminal; elsewhere (logs, pipes) a plain line every 10 s and one at the end.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Reports `done` of `total` poses.
pub(crate) enum PoseProgress {
    /// A bar on the terminal.
    Bar(ProgressBar),
    /// Plain lines.
    Lines {
        label: String,
        start: Instant,
        last: Instant,
    },
}

impl PoseProgress {
    /// A progress display for `total` poses of `label`.
    pub(crate) fn new(total: usize, label: &str) -> Self {
        if std::io::stderr().is_terminal() {
            let bar = ProgressBar::new(total as u64);
            bar.set_style(
                ProgressStyle::with_template(
                    "{msg} {bar:40.cyan/blue} {pos}/{len} poses  ETA {eta}",
                )
                .expect("valid template"),
            );
            bar.set_message(label.to_string());
            PoseProgress::Bar(bar)
        } else {
            PoseProgress::Lines {
                label: label.to_string(),
                start: Instant::now(),
                last: Instant::now(),
            }
        }
    }

    /// After each pose.
    pub(crate) fn update(&mut self, done: usize, total: usize) {
        match self {
            PoseProgress::Bar(b) => b.set_position(done as u64),
            PoseProgress::Lines { label, start, last } => {
                if last.elapsed() >= Duration::from_secs(10) || done == total {
                    *last = Instant::now();
                    eprintln!(
                        "progress: {label}: {done}/{total} poses, {:.1} s",
                        start.elapsed().as_secs_f64()
                    );
                }
            }
        }
    }

    /// At the end (clears the bar).
    pub(crate) fn finish(self) {
        if let PoseProgress::Bar(b) = self {
            b.finish_and_clear();
        }
    }
}
