//! Rigid vs reduced model: where the reduced model's assumptions hold — α = 0, or no
//! bushing load friction — the two are the same physics and must agree; with the bushing's
//! load friction the rigid model loses the speed the paper measured at α = 30°.
use crate::common::compare::cross_validate;
use crate::common::{design, from_steady, RPM};
use rmct_core::{Sample, Scenario, Simulator, TimeSeries};
use rmct_reduced::{ReducedModel, ReducedOptions};
use rmct_rigid::identify::steady_motor_speed;
use rmct_rigid::{RigidModel, RigidOptions};

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn t63(ts: &TimeSeries) -> f64 {
    let fin = ts.last().unwrap().omega_m_rad_per_s;
    ts.rise_time_s(1.0 - (-1.0f64).exp(), fin, |s| s.omega_m_rad_per_s)
        .unwrap()
}

#[test]
fn step_at_alpha_zero_agrees_with_reduced_and_fig10() {
    let d = design();
    let law = d.fem_fit_law();
    let sc = Scenario::step(6.44, 0.0, 3.0);
    let a = RigidModel::new(&d, RigidOptions::default())
        .unwrap()
        .simulate(&law, &sc)
        .unwrap();
    let b = ReducedModel::new(&d, ReducedOptions::default())
        .unwrap()
        .simulate(&law, &sc)
        .unwrap();
    let (la, lb) = (a.last().unwrap(), b.last().unwrap());
    // the two models' agreement bounds
    assert!(rel(la.omega_m_rad_per_s, lb.omega_m_rad_per_s) < 0.005);
    assert!(rel(t63(&a), t63(&b)) < 0.03, "{} {}", t63(&a), t63(&b));
    assert!(rel(la.current_a, lb.current_a) < 0.01);
    // Fig. 10: 885 r/min, 575 mA, tau0 = 350 ms (averages of ten trials, read from a figure)
    assert!(rel(la.omega_m_rad_per_s * RPM, 885.0) < 0.01);
    assert!(rel(la.current_a, 0.575) < 0.02);
    assert!(rel(t63(&a), 0.350) < 0.05);
}

#[test]
fn without_load_friction_alpha_10_20_30_is_the_reduced_physics() {
    let d = design();
    let law = d.fem_fit_law();
    let rigid = RigidModel::new(
        &d,
        RigidOptions {
            bushing_load_friction: false,
            ..RigidOptions::default()
        },
    )
    .unwrap();
    let reduced = ReducedModel::new(&d, ReducedOptions::default()).unwrap();
    let mut ripples = Vec::new();
    for alpha_deg in [10.0, 20.0, 30.0] {
        // from the steady state, measured over [3, 4] s: after the coupling mode's ring-down
        let sc = from_steady(alpha_deg, 4.0);
        let a = rigid.simulate(&law, &sc).unwrap();
        let b = reduced.simulate(&law, &sc).unwrap();
        let speeds: [fn(&Sample) -> f64; 2] = [|s| s.omega_m_rad_per_s, |s| s.omega_h_rad_per_s];
        for f in speeds {
            assert!(rel(a.mean(3.0, 4.0, f), b.mean(3.0, 4.0, f)) < 0.005);
        }
        let ra = a.peak_to_peak(3.0, 4.0, |s| s.omega_h_rad_per_s);
        let rb = b.peak_to_peak(3.0, 4.0, |s| s.omega_h_rad_per_s);
        assert!(
            rel(ra, rb) < 0.15,
            "alpha {alpha_deg}: ripple {ra} vs {rb} rad/s"
        );
        ripples.push(ra);
    }
    // the nonhomokinetic ripple grows with alpha (the limbs' deviations of up to 4.12 deg at
    // 30 deg modulate the stiffness by cos(4 d)), so the comparison is not between two zeros
    assert!(
        ripples[0] < ripples[1] && ripples[1] < ripples[2],
        "{ripples:?}"
    );
}

#[test]
fn load_friction_at_30_deg_loses_more_than_the_reduced_model() {
    let d = design();
    let law = d.fem_fit_law();
    let rigid = RigidModel::new(&d, RigidOptions::default()).unwrap();
    let w0 = steady_motor_speed(&rigid, &law, 0.0, 6.44, 885.0 / RPM).unwrap();
    let w30 = steady_motor_speed(&rigid, &law, 30f64.to_radians(), 6.44, w0).unwrap();
    let loss_rpm = (w0 - w30) * RPM;
    // the journal's friction with the FEM fit's small fork torque: a loss, below the paper's
    // 100 r/min (which the network's whole field load reproduces, tests/bushing.rs)
    assert!(
        (10.0..100.0).contains(&loss_rpm),
        "rigid loss {loss_rpm} r/min"
    );
    let reduced = ReducedModel::new(&d, ReducedOptions::default()).unwrap();
    let m0 = reduced.simulate(&law, &from_steady(0.0, 3.0)).unwrap();
    let m30 = reduced.simulate(&law, &from_steady(30.0, 3.0)).unwrap();
    let reduced_rpm = (m0.mean(2.5, 3.0, |s| s.omega_m_rad_per_s)
        - m30.mean(2.5, 3.0, |s| s.omega_m_rad_per_s))
        * RPM;
    // the reduced model without its bushing option lacks the load: it loses far less
    assert!(
        reduced_rpm > 0.0 && reduced_rpm < 0.5 * loss_rpm,
        "{reduced_rpm} vs {loss_rpm}"
    );
}

#[test]
fn cross_validation_table_at_alpha_zero_agrees() {
    let d = design();
    let rows = cross_validate(
        &d,
        &d.fem_fit_law(),
        &[0.0, 30f64.to_radians()],
        &[6.44],
        2.0,
        RigidOptions::default(),
    )
    .unwrap();
    assert_eq!(rows.len(), 2);
    let r0 = &rows[0];
    assert!(r0.final_speed_rel.abs() < 0.005 && r0.current_rel.abs() < 0.01);
    assert!(r0.rise_time_rel.abs() < 0.03 && r0.rigid_speed_loss_rad_per_s == 0.0);
    let r30 = &rows[1];
    assert!(r30.rigid_speed_loss_rad_per_s > r30.reduced_speed_loss_rad_per_s);
    assert!(r30.rigid_radial_load_n > 0.0 && r30.rigid_bushing_friction_nm > 0.0);
}
