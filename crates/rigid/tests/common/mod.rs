//! Shared fixtures: the prototype's design and steady-state scenarios.
#![allow(dead_code)]

use rmct_core::{Design, Scenario};

/// r/min per rad/s.
pub const RPM: f64 = 60.0 / std::f64::consts::TAU;

/// The prototype design file.
pub fn design() -> Design {
    Design::from_toml_str(include_str!("../../../../geometry/chocron2014.toml")).unwrap()
}

/// The design with every friction term set to zero.
pub fn frictionless(mut d: Design) -> Design {
    for p in [
        &mut d.motor.dry_friction_nm,
        &mut d.motor.viscous_friction_nm_s_per_rad,
        &mut d.propeller.dry_friction_nm,
        &mut d.propeller.viscous_friction_nm_s_per_rad,
        &mut d.propeller.quadratic_drag_nm_s2_per_rad2,
        &mut d.fork.dry_friction_nm,
        &mut d.fork.viscous_friction_nm_s_per_rad,
        &mut d.bushing.friction_coefficient,
    ] {
        p.value = 0.0;
    }
    d
}

/// A 6.44 V run at constant α starting from the steady state of Fig. 10 (885 r/min, 575 mA),
/// so that the coupling mode is barely excited.
pub fn from_steady(alpha_deg: f64, duration_s: f64) -> Scenario {
    let mut sc = Scenario::step(6.44, alpha_deg.to_radians(), duration_s);
    sc.initial.omega_m_rad_per_s = 885.0 / RPM;
    sc.initial.omega_h_rad_per_s = 885.0 / RPM;
    sc.initial.current_a = 0.575;
    sc
}
