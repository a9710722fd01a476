//! Size limits of a request, checked before anything is allocated or run, so that a typo
//! (`steps = 9223372036854775807`, `--duration 1e9`) is one clear error and not an abort or a
//! hang. Every limit is documented in `docs/study-file.md` (study keys) or in `studies … --help`
//! (options).
//!
//! Soft limits are what a workstation does in hours; `--force` raises them (to the hard limit
//! where there is one). Hard limits bound what is held in memory.

/// Design points of one study without `--force`.
pub const MAX_POINTS: u64 = 1_000_000;
/// Design points of one study with `--force` (point indices and run time stay sane).
pub const HARD_MAX_POINTS: u64 = 1_000_000_000;
/// Values of one `{ start, stop, steps }` range (they are held in memory, ~32 B each).
pub const HARD_MAX_RANGE_STEPS: u64 = 10_000_000;
/// `samples` of a `latin-hypercube` sweep (one permutation of the samples per parameter is held
/// in memory, 8 B per sample and parameter).
pub const HARD_MAX_LHS_SAMPLES: u64 = 10_000_000;
/// `metrics.theta_h_steps` without `--force` (the cost of a point grows with it).
pub const MAX_THETA_H_STEPS: u64 = 3_600;
/// `metrics.twist_steps` without `--force`.
pub const MAX_TWIST_STEPS: u64 = 10_000;
/// `metrics.theta_h_steps` and `metrics.twist_steps` with `--force`.
pub const HARD_MAX_STATIC_STEPS: u64 = 10_000_000;
/// Simulated time of one run (`simulate --duration`, `metrics.duration_s`) without `--force` [s].
pub const MAX_DURATION_S: f64 = 10_000.0;
/// Samples of one simulated time series (duration / sample interval) without `--force`.
pub const MAX_SAMPLES: f64 = 10_000_000.0;
/// Samples of one simulated time series even with `--force`: the series is held in memory
/// (about 150 B a sample, 15 GB at this limit).
pub const HARD_MAX_SAMPLES: f64 = 100_000_000.0;
/// Fixed integration steps of one simulated run (duration / `--dt`) without `--force`.
pub const MAX_STEPS: f64 = 100_000_000.0;

/// Whether the soft limits apply (`--force` lifts them).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Limits {
    /// `--force`: raise the soft limits to the hard ones.
    pub force: bool,
}

impl Limits {
    /// `Err(message)` if the count `n` of `what` exceeds the soft limit (unless forced) or the
    /// hard one (`None`: no hard limit).
    pub fn count(&self, what: &str, n: u64, soft: u64, hard: Option<u64>) -> Result<(), String> {
        if let Some(h) = hard {
            if n > h {
                return Err(format!(
                    "{n} {what} is above the limit of {h}{}",
                    if h > soft && !self.force {
                        ""
                    } else {
                        " (even with --force)"
                    }
                ));
            }
        }
        if n > soft && !self.force {
            return Err(format!(
                "{n} {what} is above the limit of {soft}; give --force to allow {}",
                hard.map(|h| format!("up to {h}"))
                    .unwrap_or_else(|| "more".into())
            ));
        }
        Ok(())
    }

    /// `Err(message)` if the quantity `x` of `what` exceeds the soft limit (unless forced).
    pub fn amount(&self, what: &str, x: f64, soft: f64) -> Result<(), String> {
        if x > soft && !self.force {
            return Err(format!(
                "{what} of {x:e} is above the limit of {soft:e}; give --force to allow more"
            ));
        }
        Ok(())
    }

    /// Checks a simulated run: duration, samples (duration / sample interval) and, with a fixed
    /// step, steps (duration / dt). `Err((option, message))` names the option to blame.
    pub fn simulation(
        &self,
        duration_s: f64,
        sample_interval_s: f64,
        dt_s: Option<f64>,
    ) -> Result<(), (&'static str, String)> {
        self.amount("a simulated time [s]", duration_s, MAX_DURATION_S)
            .map_err(|m| ("--duration", m))?;
        if sample_interval_s > 0.0 {
            let samples = duration_s / sample_interval_s;
            if samples > HARD_MAX_SAMPLES {
                return Err((
                    "--sample-interval",
                    format!(
                        "a number of samples (duration / sample interval) of {samples:e} is above the limit of {HARD_MAX_SAMPLES:e} (even with --force: the series is held in memory); shorten --duration or lengthen --sample-interval"
                    ),
                ));
            }
            self.amount(
                "a number of samples (duration / sample interval)",
                duration_s / sample_interval_s,
                MAX_SAMPLES,
            )
            .map_err(|m| ("--sample-interval", m))?;
        }
        if let Some(dt) = dt_s.filter(|dt| *dt > 0.0) {
            self.amount(
                "a number of integration steps (duration / dt)",
                duration_s / dt,
                MAX_STEPS,
            )
            .map_err(|m| ("--dt", m))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn soft_limits_yield_to_force_and_hard_ones_do_not() {
        let (soft, forced) = (Limits::default(), Limits { force: true });
        assert!(soft.count("points", 10, 10, Some(100)).is_ok());
        let e = soft.count("points", 11, 10, Some(100)).unwrap_err();
        assert!(e.contains("--force") && e.contains("up to 100"), "{e}");
        assert!(forced.count("points", 11, 10, Some(100)).is_ok());
        let e = forced.count("points", 101, 10, Some(100)).unwrap_err();
        assert!(e.contains("even with --force"), "{e}");
        assert!(soft.simulation(3.0, 1e-3, None).is_ok());
        assert_eq!(
            soft.simulation(1e9, 1e-3, None).unwrap_err().0,
            "--duration"
        );
        assert_eq!(
            soft.simulation(3.0, 1e-12, None).unwrap_err().0,
            "--sample-interval"
        );
        assert_eq!(
            soft.simulation(3.0, 1e-3, Some(1e-12)).unwrap_err().0,
            "--dt"
        );
        assert!(forced.simulation(1e5, 1e-3, None).is_ok());
        assert_eq!(
            forced.simulation(1e12, 1e-3, None).unwrap_err().0,
            "--sample-interval"
        );
    }
}
