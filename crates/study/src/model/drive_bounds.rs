//! Physical bounds of a dynamic run's drive: the motor voltage and the constant load torque.
//!
//! The design files give no motor rating, so the bounds are drawn from the motor's own
//! constants (docs/design-file.md, "Operating bounds"):
//! - |U| ≤ λ·ω_max, the voltage whose no-load speed (eq. 10 at I = 0) is
//!   ω_max = [`MAX_MOTOR_SPEED_RPM`], faster than any small brushed DC motor is rated;
//! - |Γ_load| ≤ λ·(λ·ω_max)/R, the motor's stall torque (eq. 10 at ω = 0) at that voltage.
//!
//! Beyond them a run asks for steps far below the model's time scales (a propeller slipping at
//! millions of r/min) and would run for hours; the adaptive integrators' step budget
//! ([`rmct_reduced::step_budget`]) stops what gets through.

use crate::Error;
use rmct_core::units::rpm_to_rad_per_s;
use rmct_core::{Design, Scenario};

/// The no-load motor speed that bounds the voltage [r/min].
pub const MAX_MOTOR_SPEED_RPM: f64 = 100_000.0;

/// The largest |U| [V] and |Γ_load| [N·m] of `design`'s motor.
pub fn drive_limits(design: &Design) -> (f64, f64) {
    let lambda = design.motor.torque_constant_nm_per_a.value;
    let r = design.motor.resistance_ohm.value;
    let u_max = lambda * rpm_to_rad_per_s(MAX_MOTOR_SPEED_RPM);
    (u_max, lambda * u_max / r)
}

/// `Err` naming `voltage_key` or `load_key` when the voltage or the load is beyond
/// [`drive_limits`].
pub fn check_drive(
    design: &Design,
    voltage_v: f64,
    load_nm: f64,
    voltage_key: &str,
    load_key: &str,
) -> Result<(), Error> {
    let (u_max, load_max) = drive_limits(design);
    if !voltage_v.abs().le(&u_max) {
        return Err(Error::argument(
            voltage_key,
            format!(
                "|{voltage_v}| V is beyond the motor's physical range of {u_max:.4} V (the voltage of a no-load speed of {MAX_MOTOR_SPEED_RPM} r/min with lambda = {} N.m/A)",
                design.motor.torque_constant_nm_per_a.value
            ),
        ));
    }
    if !load_nm.abs().le(&load_max) {
        return Err(Error::argument(
            load_key,
            format!(
                "|{load_nm}| N.m is beyond the motor's physical range of {load_max:.4} N.m (its stall torque at {u_max:.4} V)"
            ),
        ));
    }
    Ok(())
}

/// [`check_drive`] on a scenario's voltages (start and end) and load.
pub fn check_scenario(
    design: &Design,
    scenario: &Scenario,
    voltage_key: &str,
    load_key: &str,
) -> Result<(), Error> {
    let (u0, u1) = (scenario.voltage.at(0.0), scenario.voltage.at(f64::MAX));
    let u = if u0.abs() >= u1.abs() || u1.is_nan() {
        u0
    } else {
        u1
    };
    check_drive(design, u, scenario.load_torque_nm, voltage_key, load_key)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_prototype_runs_at_its_voltage_and_not_at_a_thousand_times_it() {
        let d =
            Design::from_toml_str(include_str!("../../../../geometry/chocron2014.toml")).unwrap();
        let (u_max, load_max) = drive_limits(&d);
        // λ = 0.06 N·m/A: 100 000 r/min is 628 V; R = 1.53 Ω: 24.6 N·m at stall
        assert!((u_max - 0.06 * 100_000.0 * std::f64::consts::PI / 30.0).abs() < 1e-9);
        assert!((load_max - 0.06 * u_max / 1.5293582663).abs() < 1e-9);
        assert!(check_drive(&d, 6.44, 0.1, "v", "l").is_ok());
        assert!(check_drive(&d, -6.44, -0.1, "v", "l").is_ok());
        for (u, l, key) in [
            (1e9, 0.0, "v"),
            (-1e9, 0.0, "v"),
            (f64::NAN, 0.0, "v"),
            (6.44, 1e6, "l"),
            (6.44, -1e3, "l"),
        ] {
            let e = check_drive(&d, u, l, "v", "l").unwrap_err().to_string();
            assert!(e.starts_with(key), "{e}");
        }
    }
}
