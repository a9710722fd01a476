//! Adaptive Dormand–Prince 5(4) (Dormand & Prince 1980; Hairer, Nørsett & Wanner, *Solving
//! ODEs I*, §II.5) with FSAL, error control and the 4th-order continuous extension of
//! `dopri5.f` for samples between steps.

use crate::error::Error;
use crate::ode::{all_finite, Samples, SegmentIntegrator, SolverStats};

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// error estimate: 5th-order minus embedded 4th-order weights
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// dense output (dopri5.f, Shampine's 4th-order extension)
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Tolerances of the adaptive integrator for an N-component state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances<const N: usize> {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (state units).
    pub atol: f64,
    /// Largest step \[s\].
    pub h_max: f64,
    /// Components controlled with `atol` only (unbounded angles); the others with
    /// `atol + rtol·max(|y0|, |y1|)`.
    pub absolute_only: [bool; N],
}

/// State carried between segments: the step size to try next, and the step budget.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepState {
    /// Next step to try \[s\].
    pub h: f64,
    /// Error norm of the last accepted step (for the PI controller; start with 1e-4).
    pub err_prev: f64,
    /// Most steps (accepted and rejected, counted in the [`SolverStats`]) before the
    /// integration stops with [`Error::StepBudget`].
    pub max_steps: u64,
}

impl StepState {
    /// A first step `h` \[s\] with no error history and no step budget.
    pub fn new(h: f64) -> Self {
        Self {
            h,
            err_prev: 1e-4,
            max_steps: u64::MAX,
        }
    }

    /// The same state with a budget of `max_steps` steps.
    pub fn with_budget(self, max_steps: u64) -> Self {
        Self { max_steps, ..self }
    }

    /// `Err(StepBudget)` once the steps of `stats` reach the budget.
    pub fn charge(&self, stats: &SolverStats, t_s: f64) -> Result<(), Error> {
        if stats.steps + stats.rejected >= self.max_steps {
            return Err(Error::StepBudget {
                t_s,
                steps: self.max_steps,
            });
        }
        Ok(())
    }
}

/// Dormand–Prince 5(4) as a [`SegmentIntegrator`]: its tolerances, and the step state carried
/// from one segment to the next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DormandPrince<const N: usize> {
    /// Tolerances and the largest step.
    pub tol: Tolerances<N>,
    /// The step to try next, the PI controller's memory and the step budget.
    pub step: StepState,
}

impl<const N: usize> SegmentIntegrator<N> for DormandPrince<N> {
    /// Integrates y' = f(t, y) from (t0, y0) to t1 (f must be smooth on [t0, t1]; discontinuities
    /// belong at segment ends), calling `out(t, y)` at each sample time of `cursor` in (t0, t1]
    /// from the dense output. Step control is Hairer's PI controller of `dopri5.f` (β = 0.04):
    /// h_new = h·clamp(0.9·err^(−(0.2 − 0.75β))·err_prev^β, 0.2, 5) after an accepted step
    /// (no growth right after a rejection), h·max(0.9·err^(−(0.2 − 0.75β)), 0.2) after a rejected
    /// one, with the RMS error norm err = √(mean((h·Σ e_j k_j / sc_i)²)). Returns y(t1).
    fn integrate_segment(
        &mut self,
        f: &impl Fn(f64, &[f64; N]) -> [f64; N],
        t0: f64,
        t1: f64,
        y0: [f64; N],
        samples: &mut Samples<'_, '_, N>,
    ) -> Result<[f64; N], Error> {
        let (tol, step) = (&self.tol, &mut self.step);
        let Samples {
            cursor, out, stats, ..
        } = samples;

        let mut t = t0;
        let mut y = y0;
        let mut k1 = f(t, &y);
        stats.rhs_evals += 1;
        if !all_finite(&k1) {
            return Err(Error::NonFinite { t_s: t });
        }
        let mut h = step.h.min(tol.h_max);
        let mut rejected_last = false;
        const BETA: f64 = 0.04;
        const EXPO: f64 = 0.2 - 0.75 * BETA;
        while t < t1 {
            step.charge(stats, t)?;
            let h_min = 1e-14 * t.abs().max(1.0);
            let last = t + h >= t1 - h_min;
            let h_try = if last { t1 - t } else { h };
            let lin = |terms: &[(f64, &[f64; N])]| -> [f64; N] {
                std::array::from_fn(|i| {
                    y[i] + h_try * terms.iter().map(|(a, k)| a * k[i]).sum::<f64>()
                })
            };
            let k2 = f(t + C2 * h_try, &lin(&[(A21, &k1)]));
            let k3 = f(t + C3 * h_try, &lin(&[(A31, &k1), (A32, &k2)]));
            let k4 = f(t + C4 * h_try, &lin(&[(A41, &k1), (A42, &k2), (A43, &k3)]));
            let k5 = f(
                t + C5 * h_try,
                &lin(&[(A51, &k1), (A52, &k2), (A53, &k3), (A54, &k4)]),
            );
            let k6 = f(
                t + h_try,
                &lin(&[(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)]),
            );
            let y1 = lin(&[(A71, &k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)]);
            let t_new = if last { t1 } else { t + h_try };
            let k7 = f(t_new, &y1);
            stats.rhs_evals += 6;
            let mut sum = 0.0;
            for i in 0..N {
                let e = h_try
                    * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
                let sc = if tol.absolute_only[i] {
                    tol.atol
                } else {
                    tol.atol + tol.rtol * y[i].abs().max(y1[i].abs())
                };
                sum += (e / sc) * (e / sc);
            }
            let err = (sum / N as f64).sqrt();
            if !err.is_finite() || !all_finite(&y1) || !all_finite(&k7) {
                stats.rejected += 1;
                h = 0.2 * h_try;
                rejected_last = true;
                if h < h_min {
                    return Err(Error::NonFinite { t_s: t });
                }
                continue;
            }
            if err > 1.0 {
                stats.rejected += 1;
                h = h_try * (0.9 * err.powf(-EXPO)).clamp(0.2, 1.0);
                rejected_last = true;
                if h < h_min {
                    return Err(Error::StepSizeTooSmall { t_s: t, step_s: h });
                }
                continue;
            }
            stats.steps += 1;
            // dense output coefficients for samples in (t, t_new]
            let mut dense: Option<[[f64; N]; 5]> = None;
            while let Some(ts) = cursor.pop_until(t_new) {
                let r = dense.get_or_insert_with(|| {
                    let r1 = y;
                    let r2: [f64; N] = std::array::from_fn(|i| y1[i] - y[i]);
                    let r3: [f64; N] = std::array::from_fn(|i| h_try * k1[i] - r2[i]);
                    let r4: [f64; N] = std::array::from_fn(|i| r2[i] - h_try * k7[i] - r3[i]);
                    let r5: [f64; N] = std::array::from_fn(|i| {
                        h_try
                            * (D1 * k1[i]
                                + D3 * k3[i]
                                + D4 * k4[i]
                                + D5 * k5[i]
                                + D6 * k6[i]
                                + D7 * k7[i])
                    });
                    [r1, r2, r3, r4, r5]
                });
                let s = ((ts - t) / h_try).clamp(0.0, 1.0);
                let s1 = 1.0 - s;
                let v: [f64; N] = std::array::from_fn(|i| {
                    r[0][i] + s * (r[1][i] + s1 * (r[2][i] + s * (r[3][i] + s1 * r[4][i])))
                });
                out(ts, &v);
            }
            let grow =
                (0.9 * err.max(1e-10).powf(-EXPO) * step.err_prev.powf(BETA)).clamp(0.2, 5.0);
            step.err_prev = err.max(1e-4);
            let grow = if rejected_last { grow.min(1.0) } else { grow };
            rejected_last = false;
            if !last {
                h = (h_try * grow).min(tol.h_max);
            }
            t = t_new;
            y = y1;
            k1 = k7;
        }
        step.h = h;
        Ok(y)
    }
}
