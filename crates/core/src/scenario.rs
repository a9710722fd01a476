//! Scenarios shared by the dynamic models: motor voltage, α profile, duration, output sampling.

use crate::error::Error;
use crate::units::deg_to_rad;

/// The reconfiguration angle α as a function of time, with its first two derivatives.
#[derive(Debug, Clone, PartialEq)]
pub enum AlphaProfile {
    /// α held constant [rad].
    Constant {
        /// α [rad].
        alpha_rad: f64,
    },
    /// A servo move from `from_rad` to `to_rad` starting at `start_s`, limited by the servo's
    /// speed and acceleration: a trapezoidal (or triangular) velocity profile.
    Move {
        /// Start angle [rad].
        from_rad: f64,
        /// End angle [rad].
        to_rad: f64,
        /// Start time [s].
        start_s: f64,
        /// Speed limit [rad/s].
        max_rate_rad_per_s: f64,
        /// Acceleration limit [rad/s²].
        max_accel_rad_per_s2: f64,
    },
    /// A linear ramp from `from_rad` at `start_s` to `to_rad` at `end_s` (α̈ = 0 between the
    /// corners; the corners' impulses are not in α̈).
    Ramp {
        /// Start angle [rad].
        from_rad: f64,
        /// End angle [rad].
        to_rad: f64,
        /// Ramp start [s].
        start_s: f64,
        /// Ramp end [s].
        end_s: f64,
    },
}

/// α, α̇, α̈ at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AlphaState {
    /// α [rad].
    pub alpha_rad: f64,
    /// α̇ [rad/s].
    pub rate_rad_per_s: f64,
    /// α̈ [rad/s²].
    pub accel_rad_per_s2: f64,
}

impl AlphaProfile {
    /// A move from `from_rad` to `to_rad` starting at `start_s`, at the servo's speed and
    /// acceleration limits (`servo.max_speed_deg_per_s`, `servo.max_accel_deg_per_s2`).
    pub fn servo_move(
        from_rad: f64,
        to_rad: f64,
        start_s: f64,
        servo: &crate::design::ServoDesign,
    ) -> Self {
        AlphaProfile::Move {
            from_rad,
            to_rad,
            start_s,
            max_rate_rad_per_s: deg_to_rad(servo.max_speed_deg_per_s.value),
            max_accel_rad_per_s2: deg_to_rad(servo.max_accel_deg_per_s2.value),
        }
    }

    /// α, α̇, α̈ at time `t_s`.
    pub fn at(&self, t_s: f64) -> AlphaState {
        match *self {
            AlphaProfile::Constant { alpha_rad } => AlphaState {
                alpha_rad,
                ..Default::default()
            },
            AlphaProfile::Ramp {
                from_rad,
                to_rad,
                start_s,
                end_s,
            } => {
                if t_s <= start_s {
                    AlphaState {
                        alpha_rad: from_rad,
                        ..Default::default()
                    }
                } else if t_s >= end_s {
                    AlphaState {
                        alpha_rad: to_rad,
                        ..Default::default()
                    }
                } else {
                    let rate = (to_rad - from_rad) / (end_s - start_s);
                    AlphaState {
                        alpha_rad: from_rad + rate * (t_s - start_s),
                        rate_rad_per_s: rate,
                        accel_rad_per_s2: 0.0,
                    }
                }
            }
            AlphaProfile::Move {
                from_rad,
                to_rad,
                start_s,
                max_rate_rad_per_s: v,
                max_accel_rad_per_s2: a,
            } => {
                let dist = (to_rad - from_rad).abs();
                let sign = (to_rad - from_rad).signum();
                let (ta, vp, tc) = move_timing(dist, v, a);
                let t = t_s - start_s;
                let (s, sd, sdd) = if t <= 0.0 || dist == 0.0 {
                    (0.0, 0.0, 0.0)
                } else if t < ta {
                    (0.5 * a * t * t, a * t, a)
                } else if t < ta + tc {
                    (0.5 * a * ta * ta + vp * (t - ta), vp, 0.0)
                } else if t < 2.0 * ta + tc {
                    let td = 2.0 * ta + tc - t;
                    (dist - 0.5 * a * td * td, a * td, -a)
                } else {
                    (dist, 0.0, 0.0)
                };
                AlphaState {
                    alpha_rad: from_rad + sign * s,
                    rate_rad_per_s: sign * sd,
                    accel_rad_per_s2: sign * sdd,
                }
            }
        }
    }

    /// Times where α̈ jumps (ramp ends, the corners of a move's velocity profile) [s]; an
    /// integrator should not step across them.
    pub fn corner_times_s(&self) -> Vec<f64> {
        match *self {
            AlphaProfile::Constant { .. } => Vec::new(),
            AlphaProfile::Ramp { start_s, end_s, .. } => vec![start_s, end_s],
            AlphaProfile::Move {
                from_rad,
                to_rad,
                start_s,
                max_rate_rad_per_s,
                max_accel_rad_per_s2,
            } => {
                let (ta, _, tc) = move_timing(
                    (to_rad - from_rad).abs(),
                    max_rate_rad_per_s,
                    max_accel_rad_per_s2,
                );
                vec![
                    start_s,
                    start_s + ta,
                    start_s + ta + tc,
                    start_s + 2.0 * ta + tc,
                ]
            }
        }
    }

    /// Largest |α| the profile reaches [rad].
    pub fn max_abs_alpha_rad(&self) -> f64 {
        match *self {
            AlphaProfile::Constant { alpha_rad } => alpha_rad.abs(),
            AlphaProfile::Move {
                from_rad, to_rad, ..
            }
            | AlphaProfile::Ramp {
                from_rad, to_rad, ..
            } => from_rad.abs().max(to_rad.abs()),
        }
    }
}

/// Timing of a trapezoidal (or triangular) move over `dist` with speed limit `v` and acceleration
/// limit `a`: (acceleration time, peak speed, constant-speed time).
fn move_timing(dist: f64, v: f64, a: f64) -> (f64, f64, f64) {
    let (ta, vp) = if dist < v * v / a {
        ((dist / a).sqrt(), (dist * a).sqrt())
    } else {
        (v / a, v)
    };
    let tc = if vp > 0.0 { (dist - vp * ta) / vp } else { 0.0 };
    (ta, vp, tc)
}

/// Initial state of a dynamic simulation (default: at rest, aligned, no current).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InitialState {
    /// Propeller angle θh [rad].
    pub theta_h_rad: f64,
    /// Twist θm − θh [rad].
    pub twist_rad: f64,
    /// Motor speed [rad/s].
    pub omega_m_rad_per_s: f64,
    /// Propeller speed [rad/s].
    pub omega_h_rad_per_s: f64,
    /// Motor current [A].
    pub current_a: f64,
}

/// Motor voltage input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VoltageProfile {
    /// Constant voltage from t = 0 (a step from rest) [V].
    Constant(f64),
    /// `before_v` until `at_s`, then `after_v` [V, s].
    Step {
        /// Voltage before the step [V].
        before_v: f64,
        /// Voltage after the step [V].
        after_v: f64,
        /// Step time [s].
        at_s: f64,
    },
}

impl VoltageProfile {
    /// Voltage at `t_s` [V].
    pub fn at(&self, t_s: f64) -> f64 {
        match *self {
            VoltageProfile::Constant(v) => v,
            VoltageProfile::Step {
                before_v,
                after_v,
                at_s,
            } => {
                if t_s < at_s {
                    before_v
                } else {
                    after_v
                }
            }
        }
    }
}

/// One simulation scenario, run unchanged by the reduced and the rigid-body model.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Motor voltage U_m.
    pub voltage: VoltageProfile,
    /// Reconfiguration angle profile.
    pub alpha: AlphaProfile,
    /// Simulated time [s].
    pub duration_s: f64,
    /// Output sampling interval, independent of the integrator's steps [s] (default 1e-3).
    pub sample_interval_s: f64,
    /// Constant load torque opposing the propeller [N·m] (default 0).
    pub load_torque_nm: f64,
    /// Initial state (default: rest).
    pub initial: InitialState,
}

impl Scenario {
    /// A voltage step from rest at constant α, sampled every millisecond.
    pub fn step(voltage_v: f64, alpha_rad: f64, duration_s: f64) -> Self {
        Self {
            voltage: VoltageProfile::Constant(voltage_v),
            alpha: AlphaProfile::Constant { alpha_rad },
            duration_s,
            sample_interval_s: 1e-3,
            load_torque_nm: 0.0,
            initial: InitialState::default(),
        }
    }

    /// Checks durations, sampling and α range (|α| < 90°).
    pub fn validate(&self) -> Result<(), Error> {
        let finite_pos = |key: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::invalid(
                    key,
                    format!("must be a finite number > 0, got {v}"),
                ))
            }
        };
        finite_pos("duration_s", self.duration_s)?;
        finite_pos("sample_interval_s", self.sample_interval_s)?;
        let a = self.alpha.max_abs_alpha_rad();
        if !a.is_finite() || a >= deg_to_rad(90.0) {
            return Err(Error::invalid(
                "alpha_deg",
                format!(
                    "|alpha| must be below 90 deg, got {:.3} deg",
                    a.to_degrees()
                ),
            ));
        }
        if let AlphaProfile::Move {
            max_rate_rad_per_s,
            max_accel_rad_per_s2,
            ..
        } = self.alpha
        {
            finite_pos("servo.max_speed_deg_per_s", max_rate_rad_per_s)?;
            finite_pos("servo.max_accel_deg_per_s2", max_accel_rad_per_s2)?;
        }
        if let AlphaProfile::Ramp { start_s, end_s, .. } = self.alpha {
            if end_s.partial_cmp(&start_s) != Some(std::cmp::Ordering::Greater) {
                return Err(Error::invalid("alpha ramp", "end must be after start"));
            }
        }
        let v = self.voltage.at(0.0).max(self.voltage.at(f64::MAX));
        if !v.is_finite() {
            return Err(Error::invalid(
                "voltage_v",
                format!("must be finite, got {v}"),
            ));
        }
        if !self.load_torque_nm.is_finite() {
            return Err(Error::invalid(
                "load_torque_nm",
                format!("must be finite, got {}", self.load_torque_nm),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    //! The servo move respects its limits and integrates consistently (α̇ = dα/dt, α̈ = dα̇/dt).
    use super::*;

    #[test]
    fn move_profile_is_consistent_and_limited() {
        let p = AlphaProfile::Move {
            from_rad: 0.0,
            to_rad: 0.6,
            start_s: 0.1,
            max_rate_rad_per_s: 5.5,
            max_accel_rad_per_s2: 350.0,
        };
        let dt = 1e-5;
        let (mut a, mut v) = (0.0, 0.0);
        for i in 0..50_000 {
            let t = i as f64 * dt;
            let s = p.at(t + 0.5 * dt);
            assert!(
                s.rate_rad_per_s.abs() <= 5.5 + 1e-9 && s.accel_rad_per_s2.abs() <= 350.0 + 1e-9
            );
            v += s.accel_rad_per_s2 * dt;
            a += s.rate_rad_per_s * dt;
        }
        assert!(
            (a - 0.6).abs() < 1e-4 && v.abs() <= 2.0 * 350.0 * dt,
            "{a} {v}"
        );
        assert_eq!(p.at(10.0).alpha_rad, 0.6);
        // short move: triangular profile
        let p = AlphaProfile::Move {
            from_rad: 0.2,
            to_rad: 0.19,
            start_s: 0.0,
            max_rate_rad_per_s: 5.5,
            max_accel_rad_per_s2: 350.0,
        };
        assert!((p.at(1.0).alpha_rad - 0.19).abs() < 1e-12);
    }

    #[test]
    fn validation_rejects_bad_scenarios() {
        assert!(Scenario::step(6.44, 0.0, 3.0).validate().is_ok());
        assert!(Scenario::step(6.44, 0.0, 0.0).validate().is_err());
        assert!(Scenario::step(6.44, 0.0, -1.0).validate().is_err());
        assert!(Scenario::step(6.44, deg_to_rad(95.0), 1.0)
            .validate()
            .is_err());
        assert!(Scenario::step(f64::NAN, 0.0, 1.0).validate().is_err());
    }
}
