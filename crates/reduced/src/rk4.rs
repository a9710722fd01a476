//! Classical fixed-step Runge–Kutta 4 on one smooth segment, with Hermite-interpolated samples.

use crate::error::Error;
use crate::ode::{all_finite, hermite, Samples, SegmentIntegrator};

/// Stability bound of classical RK4 on the negative real axis: |h·λ| ≤ 2.785 (the real root of
/// 1 + z + z²/2 + z³/6 + z⁴/24 = ±1, Hairer & Wanner, *Solving ODEs II*, §IV.2).
pub const RK4_REAL_LIMIT: f64 = 2.785;
/// Stability bound of classical RK4 on the imaginary axis: |h·ω| ≤ 2√2.
pub const RK4_IMAGINARY_LIMIT: f64 = 2.0 * std::f64::consts::SQRT_2;

/// The largest stable RK4 step [s] for a real pole of time constant `tau_s` (the electrical pole
/// L/R) and an undamped oscillation at `omega_rad_per_s` (the coupling mode √(K/I)):
/// min(2.785·τ, 2√2/ω); an `omega` of 0 (no restoring coupling) bounds nothing.
pub fn stable_step_s(tau_s: f64, omega_rad_per_s: f64) -> f64 {
    let electrical = RK4_REAL_LIMIT * tau_s;
    if omega_rad_per_s > 0.0 {
        electrical.min(RK4_IMAGINARY_LIMIT / omega_rad_per_s)
    } else {
        electrical
    }
}

/// One RK4 step: y1 = y0 + h/6·(k1 + 2k2 + 2k3 + k4), given k1 = f(t0, y0).
pub fn rk4_step<const N: usize>(
    f: &impl Fn(f64, &[f64; N]) -> [f64; N],
    t0: f64,
    y0: &[f64; N],
    k1: &[f64; N],
    h: f64,
) -> [f64; N] {
    let stage =
        |k: &[f64; N], c: f64| -> [f64; N] { std::array::from_fn(|i| y0[i] + c * h * k[i]) };
    let k2 = f(t0 + 0.5 * h, &stage(k1, 0.5));
    let k3 = f(t0 + 0.5 * h, &stage(&k2, 0.5));
    let k4 = f(t0 + h, &stage(&k3, 1.0));
    std::array::from_fn(|i| y0[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Classical fixed-step RK4 ([`rk4_step`]) as a [`SegmentIntegrator`]: steps of `dt_s` from
/// each segment's start (the last one shortened to land on its end), samples by cubic Hermite
/// interpolation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4 {
    /// Step \[s\].
    pub dt_s: f64,
}

impl<const N: usize> SegmentIntegrator<N> for Rk4 {
    /// Integrates y' = f(t, y) from (t0, y0) to t1 with steps `dt` (the last one shortened to land
    /// on t1), calling `out(t, y)` at each sample time of `cursor` in (t0, t1]. Step ends are
    /// t0 + j·dt (no accumulated rounding). Returns y(t1).
    fn integrate_segment(
        &mut self,
        f: &impl Fn(f64, &[f64; N]) -> [f64; N],
        t0: f64,
        t1: f64,
        y0: [f64; N],
        samples: &mut Samples<'_, '_, N>,
    ) -> Result<[f64; N], Error> {
        let dt = self.dt_s;
        let Samples {
            cursor, out, stats, ..
        } = samples;

        let mut y = y0;
        let mut t = t0;
        let mut k1 = f(t, &y);
        stats.rhs_evals += 1;
        let mut j: u64 = 0;
        while t < t1 {
            j += 1;
            let t_next = {
                let tn = t0 + j as f64 * dt;
                if tn > t1 - 1e-12 * dt {
                    t1
                } else {
                    tn
                }
            };
            let h = t_next - t;
            let y_next = rk4_step(f, t, &y, &k1, h);
            let k_next = f(t_next, &y_next);
            stats.rhs_evals += 4;
            stats.steps += 1;
            if !all_finite(&y_next) || !all_finite(&k_next) {
                return Err(Error::NonFinite { t_s: t });
            }
            while let Some(ts) = cursor.pop_until(t_next) {
                let theta = ((ts - t) / h).clamp(0.0, 1.0);
                out(ts, &hermite(theta, h, &y, &k1, &y_next, &k_next));
            }
            t = t_next;
            y = y_next;
            k1 = k_next;
        }
        Ok(y)
    }
}
