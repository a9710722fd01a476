//! What the three integrators share: the [`SegmentIntegrator`] trait they implement
//! ([`crate::rk4::Rk4`], [`crate::dopri::DormandPrince`], [`crate::dop853::Dop853`]), where a
//! segment's samples go ([`Samples`]), solver statistics, the step budget and cubic Hermite
//! interpolation between step ends.

use crate::error::Error;

/// An explicit Runge–Kutta method that integrates one smooth segment of an N-component ODE.
///
/// The method's own settings (a fixed step, or tolerances and the step size carried from
/// segment to segment) live in the implementing value, so that a run is a loop over the
/// segments between breakpoints with one call each.
pub trait SegmentIntegrator<const N: usize> {
    /// Integrates y' = f(t, y) from (t0, y0) to t1 (f smooth on [t0, t1]; discontinuities
    /// belong at segment ends), calling `samples.out(t, y)` at each sample time of
    /// `samples.cursor` in (t0, t1] and adding the work to `samples.stats`. Returns y(t1).
    fn integrate_segment(
        &mut self,
        f: &impl Fn(f64, &[f64; N]) -> [f64; N],
        t0: f64,
        t1: f64,
        y0: [f64; N],
        samples: &mut Samples<'_, '_, N>,
    ) -> Result<[f64; N], Error>;
}

/// Where an integration's output goes: the sample times not yet written, the callback that
/// receives each sample, and the work done so far.
pub struct Samples<'t, 'o, const N: usize> {
    /// Sample times not yet written.
    pub cursor: SampleCursor<'t>,
    /// Receives (t, y) at each sample time, in order.
    pub out: &'o mut dyn FnMut(f64, &[f64; N]),
    /// Steps, rejections and right-hand-side evaluations.
    pub stats: SolverStats,
}

impl<'t, 'o, const N: usize> Samples<'t, 'o, N> {
    /// Samples at `times` (increasing) into `out`, with zero statistics.
    pub fn new(times: &'t [f64], out: &'o mut dyn FnMut(f64, &[f64; N])) -> Self {
        Self {
            cursor: SampleCursor::new(times),
            out,
            stats: SolverStats::default(),
        }
    }
}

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
