//! Numerical zeros of the static metrics: values at the noise floor of their computation are
//! written as an exact 0, so that `summary.md` does not rank floating-point noise (a ripple of
//! 6e-14 % is a ripple of 0) and a dead band reads as a stiffness of 0, not −7e-11.
//!
//! - `torque_ripple_pct` = 100·(max P − min P)/mean P: the pull-out torques P of a law that does
//!   not depend on θh agree to a few ulps, a ripple of ~1e-14 %; below [`RIPPLE_ZERO_PCT`] it
//!   is 0.
//! - `stiffness_nm_per_rad`: a central difference with step h = 1e-5 rad has a rounding error of
//!   about ε·T/h ≈ 2e-11·T (ε = 2.2e-16, T the torque scale, here the slip torque), and a
//!   tabulated law (the reluctance torque map) adds its interpolation noise (−7.4e-11 N·m/rad
//!   for N = 2 at a slip torque of 0.05 N·m, 1.5e-9·T). A real coupling's stiffness is of the
//!   order of N·T per rad; below [`STIFFNESS_ZERO_REL`]·T per rad (a natural frequency below
//!   0.01 Hz for the prototype's propeller) it is a dead band and written 0.

use crate::model::metrics::StaticMetrics;

/// Ripple values below this are written 0 [%].
pub const RIPPLE_ZERO_PCT: f64 = 1e-9;
/// Stiffness values below this times the slip torque (per rad) are written 0.
pub const STIFFNESS_ZERO_REL: f64 = 1e-6;

/// `s` with its numerical zeros made exact.
pub fn clean(mut s: StaticMetrics) -> StaticMetrics {
    if s.torque_ripple_pct.abs() < RIPPLE_ZERO_PCT {
        s.torque_ripple_pct = 0.0;
    }
    if s.stiffness_nm_per_rad.abs() < STIFFNESS_ZERO_REL * s.slip_torque_nm.abs() {
        s.stiffness_nm_per_rad = 0.0;
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::metrics::{natural_freq_hz, static_metrics, StaticOptions};
    use rmct_core::{AngleState, CouplingLaw, CouplingTorques};

    /// T_h = 0.2·sin⁵(2δ) N·m (N = 2): a law with a flat bottom (zero stiffness at δ = 0, a
    /// dead band) that does not depend on θh.
    #[derive(Debug)]
    struct DeadBand;
    impl CouplingLaw for DeadBand {
        fn torques(&self, s: &AngleState) -> CouplingTorques {
            let d = s.twist_rad();
            let t = 0.2 * (2.0 * d).sin().powi(5);
            CouplingTorques {
                motor_nm: -t,
                propeller_nm: t,
                ..Default::default()
            }
        }
        fn pole_count(&self) -> u32 {
            2
        }
        fn name(&self) -> &str {
            "dead band"
        }
        fn energy_j(&self, _s: &AngleState) -> f64 {
            f64::NAN
        }
        fn energy_consistent(&self) -> bool {
            false
        }
    }

    #[test]
    fn noise_is_zero_and_a_dead_band_has_zero_stiffness_and_frequency() {
        let raw = static_metrics(&DeadBand, 0.0, &StaticOptions::default());
        // a θh-independent law: any ripple is rounding; a cubic at 0: any slope is rounding
        assert!(raw.torque_ripple_pct.abs() < 1e-10, "{raw:?}");
        assert!(raw.stiffness_nm_per_rad.abs() < 1e-9, "{raw:?}");
        let c = clean(raw);
        assert_eq!((c.torque_ripple_pct, c.stiffness_nm_per_rad), (0.0, 0.0));
        assert_eq!(c.slip_torque_nm, raw.slip_torque_nm);
        assert_eq!(natural_freq_hz(c.stiffness_nm_per_rad, 2e-5), Some(0.0));
        // a real stiffness and ripple are kept
        let real = StaticMetrics {
            stiffness_nm_per_rad: 1e-4,
            torque_ripple_pct: 1e-3,
            ..c
        };
        assert_eq!(clean(real), real);
    }
}
