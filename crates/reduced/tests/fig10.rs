//! The step response of Fig. 10 (U = 6.44 V from rest, α = 0): the paper measured a final speed
//! of 885 r/min, a final current of 575 mA and a time constant τ0 = 350 ms; the propeller turns
//! synchronously with the motor (a magnetic coupling below its pull-out torque does not slip).
//! Tolerances (±1 %, ±2 %, ±5 %, 0.1 %).
mod common;

use common::{prototype, rpm};
use rmct_core::{Scenario, Simulator};
use rmct_reduced::identify::{identify_motor_inertia, step_metrics, RISE_FRACTION};
use rmct_reduced::{ReducedModel, ReducedOptions};

fn fig10_run(options: ReducedOptions) -> rmct_core::TimeSeries {
    let d = prototype();
    let law = d.fem_fit_law();
    ReducedModel::new(&d, options)
        .unwrap()
        .simulate(&law, &Scenario::step(6.44, 0.0, 3.0))
        .unwrap()
}

#[test]
fn fig10_final_speed_current_and_time_constant() {
    for options in [ReducedOptions::default(), ReducedOptions::rk4(1e-4)] {
        let ts = fig10_run(options);
        let last = ts.last().unwrap();
        let speed_rpm = rpm(last.omega_m_rad_per_s);
        assert!((speed_rpm / 885.0 - 1.0).abs() < 0.01, "{speed_rpm} r/min");
        assert!(
            (last.current_a / 0.575 - 1.0).abs() < 0.02,
            "{} A",
            last.current_a
        );
        let t63 = ts
            .rise_time_s(RISE_FRACTION, last.omega_m_rad_per_s, |s| {
                s.omega_m_rad_per_s
            })
            .unwrap();
        assert!((t63 / 0.350 - 1.0).abs() < 0.05, "{t63} s");
        // the same numbers with the final values taken as means of the last 0.5 s
        let m = step_metrics(&ts, 0.5).unwrap();
        assert!((rpm(m.final_speed_rad_per_s) / 885.0 - 1.0).abs() < 0.01);
        assert!((m.final_current_a / 0.575 - 1.0).abs() < 0.02);
        assert!((m.rise_time_s / 0.350 - 1.0).abs() < 0.05);
        // no slip: mean speeds over the last 0.5 s agree within 0.1 %
        let wm = ts.mean(2.5, 3.0, |s| s.omega_m_rad_per_s);
        let wh = ts.mean(2.5, 3.0, |s| s.omega_h_rad_per_s);
        assert!((wh / wm - 1.0).abs() < 1e-3, "{wm} {wh}");
        eprintln!(
            "Fig. 10 ({:?}): final {speed_rpm:.2} r/min, {:.2} mA, t63 {:.2} ms; \
             last-0.5-s means {:.2} r/min, {:.2} mA, t63 {:.2} ms; propeller/motor {:.6}",
            options.integrator,
            1e3 * last.current_a,
            1e3 * t63,
            rpm(m.final_speed_rad_per_s),
            1e3 * m.final_current_a,
            1e3 * m.rise_time_s,
            wh / wm
        );
    }
}

/// The design file's I_z1 is what `identify_motor_inertia` gives for τ0 = 350 ms (§IV-C), so
/// its `source` string stays true when other values change.
#[test]
fn design_inertia_is_the_identified_one() {
    let d = prototype();
    let law = d.fem_fit_law();
    let fit = identify_motor_inertia(
        &d,
        &law,
        &Scenario::step(6.44, 0.0, 3.0),
        ReducedOptions::default(),
        0.350,
    )
    .unwrap();
    let file = d.motor.inertia_kg_m2.value;
    assert!(
        (fit.value / file - 1.0).abs() < 1e-4,
        "identified {} vs file {file}",
        fit.value
    );
    assert!((fit.rise_time_s - 0.350).abs() <= 1e-6);
}
