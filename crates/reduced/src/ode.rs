//! What both integrators share: solver statistics, the sampling cursor and cubic Hermite
//! interpolation between step ends.

/// Work done by an integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SolverStats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (adaptive integrator only).
    pub rejected: u64,
    /// Evaluations of the right-hand side.
    pub rhs_evals: u64,
}

/// Steps per simulated second allowed to the adaptive integrators (a mean step of 1 µs, a
/// thousand times below the electrical time constant of a small DC motor).
pub const MAX_STEPS_PER_SIMULATED_S: f64 = 1e6;
/// Steps always allowed, however short the run.
pub const MIN_STEP_BUDGET: u64 = 1_000_000;

/// The step budget of an adaptive run over `duration_s`: [`MAX_STEPS_PER_SIMULATED_S`] per
/// simulated second, at least [`MIN_STEP_BUDGET`]. A run that needs more stops with
/// [`crate::Error::StepBudget`] instead of running for hours.
pub fn step_budget(duration_s: f64) -> u64 {
    let n = (MAX_STEPS_PER_SIMULATED_S * duration_s).min(u64::MAX as f64);
    (n as u64).max(MIN_STEP_BUDGET)
}

/// Output sample times not yet written, in increasing order.
#[derive(Debug)]
pub struct SampleCursor<'a> {
    times: &'a [f64],
    next: usize,
}

impl<'a> SampleCursor<'a> {
    /// A cursor over `times` (increasing).
    pub fn new(times: &'a [f64]) -> Self {
        Self { times, next: 0 }
    }

    /// Pops the next sample time if it is ≤ `t_s` (with a 1e-12 relative allowance so that a
    /// sample that coincides with a step end is written from that step).
    pub fn pop_until(&mut self, t_s: f64) -> Option<f64> {
        let t = *self.times.get(self.next)?;
        if t <= t_s + 1e-12 * t_s.abs().max(1.0) {
            self.next += 1;
            Some(t)
        } else {
            None
        }
    }

    /// Whether every sample has been written.
    pub fn done(&self) -> bool {
        self.next >= self.times.len()
    }
}

/// Cubic Hermite interpolation on [t0, t0 + h] from values and derivatives at both ends:
/// y(θ) = (2θ³−3θ²+1)·y0 + (θ³−2θ²+θ)·h·f0 + (−2θ³+3θ²)·y1 + (θ³−θ²)·h·f1, θ = (t−t0)/h.
/// Third-order accurate (local error O(h⁴)).
pub fn hermite<const N: usize>(
    theta: f64,
    h: f64,
    y0: &[f64; N],
    f0: &[f64; N],
    y1: &[f64; N],
    f1: &[f64; N],
) -> [f64; N] {
    let t2 = theta * theta;
    let t3 = t2 * theta;
    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    let h10 = t3 - 2.0 * t2 + theta;
    let h01 = -2.0 * t3 + 3.0 * t2;
    let h11 = t3 - t2;
    std::array::from_fn(|i| h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i])
}

/// `true` if every entry is finite.
pub fn all_finite<const N: usize>(y: &[f64; N]) -> bool {
    y.iter().all(|v| v.is_finite())
}
