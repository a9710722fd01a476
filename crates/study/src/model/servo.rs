//! Servo sizing metrics from an α move, for any dynamic model.
//!
//! The **move run**: a voltage step from rest at α = 0; at [`MOVE_START_S`] (≈ 6 τ0 of Fig. 10,
//! the propeller at its steady speed) the servo moves α from 0 to the row's α at its speed and
//! acceleration limits (`servo.max_speed_deg_per_s`, `servo.max_accel_deg_per_s2`), then holds it
//! for [`HOLD_S`]. The models' servo torque is what the servo must deliver about y0:
//! τ_s = I_y23·α̈ + Γ_Ff(α̇) − T_α (inertia, fork friction, magnetic holding torque). Measured:
//! - `servo_torque_peak_nm` = max |τ_s| from the start of the move to the end of the run (the
//!   move and the hold);
//! - `servo_holding_torque_nm` = |mean τ_s| over the last [`HOLD_WINDOW_S`] of the hold (the
//!   torque that keeps α against the field's pull; its ripple at N·ω_h averages out);
//! - `servo_margin` = `servo.max_torque_nm` / `servo_torque_peak_nm` (< 1: the servo cannot
//!   deliver the move; undefined when the peak is 0, at α = 0).

use rmct_core::{AlphaProfile, Design, Scenario, TimeSeries};

/// Start of the α move after the voltage step [s].
pub const MOVE_START_S: f64 = 2.0;
/// Hold after the end of the move [s] (the 10 Hz servo loop of the rigid model settles in
/// ≈ 0.3 s).
pub const HOLD_S: f64 = 0.6;
/// Window at the end of the hold for the holding torque [s] (≈ 18 periods of the N·ω_h ripple at
/// 885 r/min, N = 4).
pub const HOLD_WINDOW_S: f64 = 0.3;

/// The move run's scenario for a row at `voltage_v`, final α `alpha_rad`, load torque
/// `load_torque_nm`.
pub fn move_scenario(
    design: &Design,
    voltage_v: f64,
    alpha_rad: f64,
    load_torque_nm: f64,
) -> Scenario {
    let profile = AlphaProfile::servo_move(0.0, alpha_rad, MOVE_START_S, &design.servo);
    let end = profile
        .corner_times_s()
        .last()
        .copied()
        .unwrap_or(MOVE_START_S);
    let mut sc = Scenario::step(voltage_v, 0.0, end + HOLD_S);
    sc.alpha = profile;
    sc.load_torque_nm = load_torque_nm;
    sc
}

/// The three servo metrics of one move run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoMetrics {
    /// Peak |servo torque| over the move and the hold [N·m].
    pub servo_torque_peak_nm: f64,
    /// |mean servo torque| over the end of the hold [N·m].
    pub servo_holding_torque_nm: f64,
    /// Servo torque limit over the peak (None when the peak is 0).
    pub servo_margin: Option<f64>,
}

/// Measures a move run (module doc); `None` if the series has no sample after the move start.
pub fn servo_metrics(ts: &TimeSeries, max_torque_nm: f64) -> Option<ServoMetrics> {
    let end = ts.last()?.t_s;
    if end <= MOVE_START_S {
        return None;
    }
    let peak = ts
        .window(MOVE_START_S, end)
        .map(|s| s.servo_torque_nm.abs())
        .fold(0.0, f64::max);
    let hold = ts
        .mean(end - HOLD_WINDOW_S, end, |s| s.servo_torque_nm)
        .abs();
    if !peak.is_finite() || !hold.is_finite() {
        return None;
    }
    Some(ServoMetrics {
        servo_torque_peak_nm: peak,
        servo_holding_torque_nm: hold,
        servo_margin: (peak > 0.0).then(|| max_torque_nm / peak),
    })
}

#[cfg(test)]
mod tests {
    //! The move scenario and the measurements on a known series; and, on the reduced model with
    //! the FEM fit, the holding torque is the law's −T_α averaged over θh and the peak the
    //! inertia + friction + holding of the move.
    use super::*;
    use rmct_core::{AngleState, CouplingLaw, Sample, Simulator};

    fn design() -> Design {
        Design::from_toml_str(include_str!("../../../../geometry/chocron2014.toml")).unwrap()
    }

    #[test]
    fn metrics_of_a_known_series() {
        let ts = TimeSeries {
            samples: (0..=3000)
                .map(|i| {
                    let t = i as f64 * 1e-3;
                    Sample {
                        t_s: t,
                        servo_torque_nm: if t < MOVE_START_S {
                            // before the move: ignored
                            9.0
                        } else if (t - 2.05).abs() < 1e-9 {
                            0.2
                        } else {
                            0.05 + 0.01 * (2.0 * std::f64::consts::PI * 59.0 * t).sin()
                        },
                        ..Default::default()
                    }
                })
                .collect(),
        };
        let m = servo_metrics(&ts, 0.4).unwrap();
        assert_eq!(m.servo_torque_peak_nm, 0.2);
        assert!((m.servo_holding_torque_nm - 0.05).abs() < 1e-3, "{m:?}");
        assert_eq!(m.servo_margin, Some(2.0));
        let zero = TimeSeries {
            samples: ts
                .samples
                .iter()
                .map(|s| Sample {
                    servo_torque_nm: 0.0,
                    ..*s
                })
                .collect(),
        };
        assert_eq!(servo_metrics(&zero, 0.4).unwrap().servo_margin, None);
        assert!(servo_metrics(&TimeSeries::default(), 0.4).is_none());
    }

    #[test]
    fn reduced_model_holds_the_mean_fork_torque() {
        let d = design();
        let law = d.fem_fit_law();
        let alpha = 30f64.to_radians();
        let sc = move_scenario(&d, 6.44, alpha, 0.0);
        let model =
            rmct_reduced::ReducedModel::new(&d, rmct_reduced::ReducedOptions::default()).unwrap();
        let ts = model.simulate(&law, &sc).unwrap();
        let m = servo_metrics(&ts, d.servo.max_torque_nm.value).unwrap();
        // the law's −T_α at the run's own angles, averaged the same way
        let end = ts.last().unwrap().t_s;
        let minus_t_alpha = -ts.mean(end - HOLD_WINDOW_S, end, |s| {
            law.torques(&AngleState {
                theta_m_rad: s.theta_m_rad,
                theta_h_rad: s.theta_h_rad,
                alpha_rad: s.alpha_rad,
            })
            .fork_nm
        });
        assert!(
            (m.servo_holding_torque_nm - minus_t_alpha).abs() < 1e-9,
            "{m:?} {minus_t_alpha}"
        );
        assert!(minus_t_alpha > 0.01, "{minus_t_alpha}");
        // peak ≥ inertia + dry fork friction at the start of the move, and ≥ the hold
        let inertia =
            d.fork.inertia_y_kg_m2.value * d.servo.max_accel_deg_per_s2.value.to_radians();
        assert!(m.servo_torque_peak_nm > inertia + 0.9 * d.fork.dry_friction_nm.value);
        assert!(m.servo_torque_peak_nm > m.servo_holding_torque_nm);
        assert!((m.servo_margin.unwrap() - 0.4 / m.servo_torque_peak_nm).abs() < 1e-12);
    }
}
