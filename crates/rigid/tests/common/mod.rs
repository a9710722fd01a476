//! Shared fixtures: the prototype's design and steady-state scenarios.
#![allow(dead_code)]

pub mod compare;

use rmct_core::{Design, Scenario};

/// r/min per rad/s.
pub const RPM: f64 = 60.0 / std::f64::consts::TAU;

/// The prototype design file.
pub fn design() -> Design {
    Design::from_toml_str(include_str!("../../../../geometry/chocron2014.toml")).unwrap()
}

/// The design with the lever-arm bushing: the journal's keys removed, so the radial load is
/// |M|/lever_arm_m.
pub fn lever_arm(mut d: Design) -> Design {
    d.bushing.length_m = None;
    d.bushing.position_m = None;
    d.bushing.shaft_length_m = None;
    d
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

/// A test law with a FEM-sized fork torque: `inner` plus the energy U_α = (k/2)·sin²α, so
/// T_α = −k·sin α·cos α on top of the inner law's (k = 0.25 N·m gives −0.108 N·m at 30°, in
/// the 3-D FEM's −0.10 to −0.15 N·m). Energy-consistent when `inner` is.
#[derive(Debug, Clone)]
pub struct ForkPull<L> {
    /// The law providing T_m, T_h and its own T_α.
    pub inner: L,
    /// k [N·m].
    pub k_nm: f64,
}

impl<L: rmct_core::CouplingLaw> rmct_core::CouplingLaw for ForkPull<L> {
    fn name(&self) -> &str {
        "fork-pull"
    }
    fn pole_count(&self) -> u32 {
        self.inner.pole_count()
    }
    fn torques(&self, s: &rmct_core::AngleState) -> rmct_core::CouplingTorques {
        let mut t = self.inner.torques(s);
        t.fork_nm -= self.k_nm * s.alpha_rad.sin() * s.alpha_rad.cos();
        t
    }
    fn energy_j(&self, s: &rmct_core::AngleState) -> f64 {
        self.inner.energy_j(s) + 0.5 * self.k_nm * s.alpha_rad.sin().powi(2)
    }
    fn energy_consistent(&self) -> bool {
        self.inner.energy_consistent()
    }
}

/// No field at all (every torque and the energy zero): for closed-form mechanics.
#[derive(Debug, Clone, Copy)]
pub struct NoField;

impl rmct_core::CouplingLaw for NoField {
    fn name(&self) -> &str {
        "none"
    }
    fn pole_count(&self) -> u32 {
        4
    }
    fn torques(&self, _: &rmct_core::AngleState) -> rmct_core::CouplingTorques {
        rmct_core::CouplingTorques::default()
    }
    fn energy_j(&self, _: &rmct_core::AngleState) -> f64 {
        0.0
    }
    fn energy_consistent(&self) -> bool {
        true
    }
}

/// A servo move: α from `from_deg` to `to_deg` at the servo's speed and
/// acceleration limits, starting at `start_s`.
pub fn servo_move(d: &Design, from_deg: f64, to_deg: f64, start_s: f64) -> rmct_core::AlphaProfile {
    rmct_core::AlphaProfile::servo_move(
        from_deg.to_radians(),
        to_deg.to_radians(),
        start_s,
        &d.servo,
    )
}
