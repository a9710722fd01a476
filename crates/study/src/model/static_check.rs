//! The physical check of a static result: what every coupling's propeller torque T_h(δ) must
//! satisfy, whatever model computed it. A result that fails it is not ranked: the row becomes
//! an error row with the reason ([`check_static`]).
//!
//! With δ the twist and P = 2π/N its period (the project's sign convention: positive twist
//! drives the propeller forward, T_h > 0):
//! - **restoring at small twist**: `stiffness_nm_per_rad` = ∂T_h/∂δ at δ = 0 is ≥ 0 (a dead band,
//!   exactly 0 after [`crate::model::precision::clean`], is a valid coupling);
//! - **positive slip torque**: `slip_torque_nm` > 0, reached at a positive twist
//!   `pullout_twist_deg` ∈ (0, P/2];
//! - **restoring up to the pull-out**: T_h(δ) ≥ −[`REVERSAL_TOLERANCE`]·T_slip on a scan of
//!   (0, δ_pull] (at θh = 0): a torque that turns anti-restoring before the pull-out twist
//!   (stable equilibria away from alignment) is not a coupling's;
//! - **continuous**: over a scan of one period (`twist_steps` samples, step h = P/steps), no two
//!   neighbouring samples differ by more than [`JUMP_FRACTION`] of the largest |T_h|. A smooth
//!   T_h changes by at most max|∂T_h/∂δ|·h between them: 2π/steps·T_max for a sinusoid (0.098
//!   at 64 samples); a steeper region (the onset of limb bridging in a reluctance network) may
//!   exceed it, so such an interval is bisected [`BISECTIONS`] times toward its larger change,
//!   and only a change that keeps more than half its size is a step.

use crate::model::metrics::{StaticMetrics, StaticOptions};
use rmct_core::{AngleState, CouplingLaw};

/// Largest anti-restoring torque tolerated before the pull-out twist, in slip torques: the
/// interpolation error of a tabulated law (the reluctance torque map's cubic convolution
/// overshoots by up to 6.5 % of the peak at a steep onset, and by 0.3 % in the flat dead band of
/// an N = 2 coupling with 110° limbs). The small-gap faults this check exists for reverse by
/// several slip torques.
pub const REVERSAL_TOLERANCE: f64 = 0.05;
/// Largest change of T_h between neighbouring scan samples, in largest |T_h| of the scan,
/// before the interval is bisected.
pub const JUMP_FRACTION: f64 = 0.5;
/// Bisections of an interval with a large change: a step keeps more than half of the change
/// over 1/2⁸ of the interval, a continuous torque (bounded slope) keeps about 1/256 of it.
pub const BISECTIONS: usize = 8;

/// `Err(reason)` if the static metrics `s` of `law` at `alpha_rad` fail the module's checks.
pub fn check_static(
    law: &dyn CouplingLaw,
    alpha_rad: f64,
    s: &StaticMetrics,
    o: &StaticOptions,
) -> Result<(), String> {
    let non_finite = [
        s.stiffness_nm_per_rad,
        s.slip_torque_nm,
        s.pullout_twist_deg,
        s.torque_ripple_pct,
    ]
    .iter()
    .any(|v| !v.is_finite());
    if non_finite {
        return Err(format!("non-finite static metrics {s:?}"));
    }
    if s.stiffness_nm_per_rad < 0.0 {
        return Err(format!(
            "not restoring at small twist: stiffness {:.4e} N·m/rad < 0",
            s.stiffness_nm_per_rad
        ));
    }
    if s.slip_torque_nm <= 0.0 {
        return Err(format!(
            "slip torque {:.4e} N·m is not positive",
            s.slip_torque_nm
        ));
    }
    let period = law.twist_period_rad();
    let pull = s.pullout_twist_deg.to_radians();
    if !(pull > 0.0 && pull <= 0.5 * period * (1.0 + 1e-9)) {
        return Err(format!(
            "pull-out at {:.4} deg twist, outside (0, {:.4}] deg: the torque restores the other way",
            s.pullout_twist_deg,
            (0.5 * period).to_degrees()
        ));
    }
    let steps = o.twist_steps.max(4);
    let h = period / steps as f64;
    let t = |d: f64| law.propeller_torque_nm(&AngleState::from_twist(d, 0.0, alpha_rad));
    let scan: Vec<(f64, f64)> = (0..=steps)
        .map(|i| {
            let d = -0.5 * period + i as f64 * h;
            (d, t(d))
        })
        .collect();
    let t_max = scan.iter().map(|p| p.1.abs()).fold(0.0f64, f64::max);
    // a large change between neighbours is a step only if it survives bisection: a steep but
    // continuous torque (the onset of limb bridging) changes by ever less over halved intervals
    let step = scan.windows(2).find_map(|w| {
        let jump = (w[1].1 - w[0].1).abs();
        if jump.le(&(JUMP_FRACTION * t_max)) {
            return None;
        }
        let (mut a, mut b) = (w[0], w[1]);
        for _ in 0..BISECTIONS {
            let m = 0.5 * (a.0 + b.0);
            let mid = (m, t(m));
            if (mid.1 - a.1).abs() >= (b.1 - mid.1).abs() {
                b = mid;
            } else {
                a = mid;
            }
        }
        let left = (b.1 - a.1).abs();
        (!left.le(&(0.5 * jump))).then_some((w[0], w[1], a, b))
    });
    if let Some((w0, w1, a, b)) = step {
        return Err(format!(
            "torque discontinuous: {:.4} N·m at {:.3} deg twist, {:.4} N·m at {:.3} deg (more than {JUMP_FRACTION} of the largest {:.4} N·m; still {:.4} N·m over {:.2e} deg)",
            w0.1,
            w0.0.to_degrees(),
            w1.1,
            w1.0.to_degrees(),
            t_max,
            (b.1 - a.1).abs(),
            (b.0 - a.0).to_degrees()
        ));
    }
    let floor = -REVERSAL_TOLERANCE * s.slip_torque_nm;
    let k = ((pull / h).ceil() as usize).max(1);
    for i in 1..=k {
        let d = pull * i as f64 / k as f64;
        let v = t(d);
        if !v.ge(&floor) {
            return Err(format!(
                "anti-restoring torque {v:.4} N·m at +{:.3} deg twist, before the pull-out at {:.3} deg",
                d.to_degrees(),
                s.pullout_twist_deg
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    //! A sinusoidal coupling passes; a torque that reverses before its peak, one that restores
    //! the wrong way, and one with a step fail, each with its reason.
    use super::*;
    use crate::model::metrics::static_metrics;
    use rmct_core::CouplingTorques;

    #[derive(Debug)]
    struct Law(fn(f64) -> f64);
    impl CouplingLaw for Law {
        fn name(&self) -> &str {
            "test"
        }
        fn pole_count(&self) -> u32 {
            4
        }
        fn torques(&self, s: &AngleState) -> CouplingTorques {
            let t = (self.0)(s.twist_rad());
            CouplingTorques {
                motor_nm: -t,
                propeller_nm: t,
                fork_nm: 0.0,
                rotor_force_n: [0.0; 3],
            }
        }
        fn energy_j(&self, _: &AngleState) -> f64 {
            f64::NAN
        }
        fn energy_consistent(&self) -> bool {
            false
        }
    }

    fn check(f: fn(f64) -> f64) -> Result<(), String> {
        let law = Law(f);
        let o = StaticOptions::default();
        let s = crate::model::precision::clean(static_metrics(&law, 0.0, &o));
        check_static(&law, 0.0, &s, &o)
    }

    #[test]
    fn sinusoid_passes_and_unphysical_torques_fail_with_their_reason() {
        check(|d| 0.2 * (4.0 * d).sin()).unwrap();
        // a dead band (zero stiffness) still restores
        check(|d| 0.2 * (4.0 * d).sin().powi(5)).unwrap();
        let e = check(|d| -0.2 * (4.0 * d).sin()).unwrap_err();
        assert!(e.contains("not restoring"), "{e}");
        // restoring near 0, reversed at 15-25 deg, peak beyond (the small-gap network's shape)
        let e = check(|d| {
            let bump = |c: f64| (-((d - c) / 0.05).powi(2)).exp();
            0.2 * (4.0 * d).sin() - 0.4 * (bump(0.3) - bump(-0.3))
        })
        .unwrap_err();
        assert!(
            e.contains("anti-restoring") || e.contains("pull-out at"),
            "{e}"
        );
        let e = check(|d| 0.2 * (4.0 * d).sin() + if d > 0.3 { 0.3 } else { 0.0 }).unwrap_err();
        assert!(e.contains("discontinuous"), "{e}");
        // as steep (a ramp of 0.3 N·m over 0.01 rad, narrower than the scan's 0.025 rad step)
        // but continuous: bisection finds no step
        check(|d| {
            0.2 * (4.0 * d).sin() + 0.15 * (((d - 0.3) / 0.01).tanh() - ((-d - 0.3) / 0.01).tanh())
        })
        .unwrap();
    }
}
