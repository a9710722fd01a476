//! Identification recovers known parameters from synthetic measurements: steady runs of the
//! model itself at several voltages, with and without the propeller (eqs. 16–17), and a step
//! response for the inertia (§IV-C). The "true" parameters differ from the prototype's so the
//! test cannot pass by returning the design file's values.
mod common;

use common::prototype;
use rmct_core::{CouplingLaw, Design, Scenario, Simulator};
use rmct_reduced::identify::{
    fit_electrical, identify_motor_inertia, identify_steady, step_metrics, Decoupled, SteadyPoint,
};
use rmct_reduced::{Error, ReducedModel, ReducedOptions};

fn truth() -> Design {
    let mut d = prototype();
    d.motor.torque_constant_nm_per_a.value = 0.045;
    d.motor.resistance_ohm.value = 2.2;
    d.motor.dry_friction_nm.value = 0.008;
    d.motor.viscous_friction_nm_s_per_rad.value = 9.0e-5;
    d.motor.inertia_kg_m2.value = 6.0e-4;
    d.propeller.dry_friction_nm.value = 0.004;
    d.propeller.viscous_friction_nm_s_per_rad.value = 5.0e-5;
    d
}

/// A steady point from a run long enough for the transient (τ ≲ 0.6 s here) to die out
/// (e^(−8/0.6) ≈ 2e-6), read as means over the last second.
fn steady(d: &Design, coupling: &dyn CouplingLaw, voltage_v: f64) -> SteadyPoint {
    let ts = ReducedModel::new(d, ReducedOptions::default())
        .unwrap()
        .simulate(coupling, &Scenario::step(voltage_v, 0.0, 9.0))
        .unwrap();
    SteadyPoint::from_series(&ts, voltage_v, 1.0)
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn steady_state_least_squares_recovers_r_lambda_and_frictions() {
    let d = truth();
    let law = d.fem_fit_law();
    let volts = [3.0, 4.5, 6.44, 8.0];
    let motor_only: Vec<_> = volts.iter().map(|&u| steady(&d, &Decoupled, u)).collect();
    let coupled: Vec<_> = volts.iter().map(|&u| steady(&d, &law, u)).collect();
    let fit = identify_steady(&motor_only, &coupled, None).unwrap();
    let (e, f) = (fit.electrical, fit.friction);
    eprintln!("{fit:#?}");
    let tol = 1e-4; // the transient left after 9 s is ~1e-6; the tanh friction law is saturated
    assert!(rel(e.resistance_ohm, 2.2) < tol, "{e:?}");
    assert!(rel(e.torque_constant_nm_per_a, 0.045) < tol, "{e:?}");
    assert!(
        rel(f.motor.dry_nm, 0.008) < tol && rel(f.motor.viscous_nm_s_per_rad, 9.0e-5) < tol,
        "{f:?}"
    );
    assert!(
        rel(f.propeller_dry_nm, 0.004) < 1e-3
            && rel(f.propeller_viscous_nm_s_per_rad, 5.0e-5) < 1e-3,
        "{f:?}"
    );
    // with λ given, R alone
    let fit = identify_steady(&motor_only, &coupled, Some(0.045)).unwrap();
    assert!(rel(fit.electrical.resistance_ohm, 2.2) < tol);
}

#[test]
fn degenerate_data_is_an_error() {
    let p = SteadyPoint {
        voltage_v: 6.44,
        current_a: 0.575,
        omega_rad_per_s: 92.677,
    };
    assert!(matches!(
        fit_electrical(&[p]),
        Err(Error::InsufficientData { .. })
    ));
    assert!(matches!(
        fit_electrical(&[p, p]),
        Err(Error::InsufficientData { .. })
    ));
    assert!(matches!(
        identify_steady(&[p], &[p], Some(0.06)),
        Err(Error::InsufficientData { .. })
    ));
}

#[test]
fn inertia_from_the_rise_time_is_recovered() {
    let d = truth();
    let law = d.fem_fit_law();
    let sc = Scenario::step(6.44, 0.0, 4.0);
    // the "measurement": the true model's time constant
    let measured = ReducedModel::new(&d, ReducedOptions::default())
        .unwrap()
        .simulate(&law, &sc)
        .unwrap();
    let tau = step_metrics(&measured, 0.5).unwrap().rise_time_s;
    // identification starts from a wrong inertia
    let mut guess = d.clone();
    guess.motor.inertia_kg_m2.value = 2.0e-3;
    let fit = identify_motor_inertia(&guess, &law, &sc, ReducedOptions::default(), tau).unwrap();
    eprintln!(
        "tau {tau} s -> I_z1 {} kg m2 in {} runs",
        fit.value, fit.iterations
    );
    assert!(rel(fit.value, 6.0e-4) < 1e-4, "{fit:?}");
}
