//! Shared helpers of the integration tests: the bundled prototype and unit conversions.
#![allow(dead_code)]

use rmct_core::Design;

/// The bundled prototype design.
pub const PROTOTYPE_TOML: &str = include_str!("../../../../geometry/chocron2014.toml");

/// The prototype, parsed and validated.
pub fn prototype() -> Design {
    Design::from_toml_str(PROTOTYPE_TOML).expect("bundled design is valid")
}

/// The prototype with every friction set to zero (for conservation and free-oscillation tests).
pub fn frictionless() -> Design {
    let mut d = prototype();
    d.motor.dry_friction_nm.value = 0.0;
    d.motor.viscous_friction_nm_s_per_rad.value = 0.0;
    d.propeller.dry_friction_nm.value = 0.0;
    d.propeller.viscous_friction_nm_s_per_rad.value = 0.0;
    d.propeller.quadratic_drag_nm_s2_per_rad2.value = 0.0;
    d
}

/// rad/s → r/min.
pub fn rpm(w: f64) -> f64 {
    w * 30.0 / std::f64::consts::PI
}
