//! The propeller bushing: joint reaction by Newton–Euler, radial load, and its Coulomb friction.
//!
//! **Reaction.** The moment the fork exerts on the propeller through its revolute joint is
//! obtained from Newton–Euler on the propeller (docs/references.md §3: Rapier's impulse readback is the
//! last substep's impulse in a mixed, rotating basis; the momentum balance is reliable):
//!
//! M_joint = [H(t + dt) − H(t)]/dt − τ_applied, H = R·diag(I_x3, I_x3, I_z3)·Rᵀ·ω,
//!
//! with τ_applied every user torque on the propeller during the step (coupling, friction, load).
//! Its part across z3, M_⊥ = M − (M·z3)·z3, contains the coupling's transverse component c and
//! its fork torque T_α (the field's whole moment across the axis)
//! (see `coupling`), the gyroscopic moment I_z3·ω_h·α̇ about x2 when α moves and the tilting
//! inertia I_x3·α̈ about y2.
//!
//! **Radial load.** The propeller is held at O and at the bushing A, a distance `lever_arm_m`
//! along z3: F_radial = |M_⊥| / lever_arm. A force on the rotor (the law's side force) acts at
//! its centre O and is reacted at O: it has no moment about O and does not load A.
//!
//! **Journal.** When the design gives the sleeve's length (`[bushing] length_m`), the bushing is
//! the shaft's only transverse support (there is no bearing at O): the joint reaction's force
//! F = −(field side force + thrust) (every centre of mass is at O, which does not move) and its
//! moment M about O, both across z3, are carried by the sleeve as two edge loads
//! F₁,₂ = F/2 ∓ M_A/L_b (or a linear pressure; `rmct_core::journal`), and the friction acts on
//! the contact load |F₁| + |F₂| instead of the lever-arm load.
//!
//! **Friction.** Besides the propeller's own dry + viscous + fluid friction (eq. 9), the bushing
//! adds a Coulomb term proportional to its radial load, regularised like eqs. 8–9 so that it
//! does not chatter: Γ_B = μ·F_radial·r_bushing·tanh(ω_h/ω_ε). It is applied with the reaction
//! of the previous step (a one-step lag of 1e-4 s, far below the 30 ms coupling period).

use crate::bodies::{BodyState, DVec3};
use rmct_core::journal::JournalParams;
use rmct_core::Design;

/// The plain bushing at A that guides the propeller shaft in the fork.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BushingParams {
    /// Bore radius r: friction torque = μ·F_radial·r [m].
    pub radius_m: f64,
    /// Distance from O to the bushing along z3: F_radial = |M_⊥| / lever arm [m].
    pub lever_arm_m: f64,
    /// Coulomb friction coefficient μ [-].
    pub friction_coefficient: f64,
    /// The journal (sleeve length, position, pressure model), when the design has one: then
    /// the contact load of its edge loads replaces the lever-arm load.
    pub journal: Option<JournalParams>,
}

impl BushingParams {
    /// The `[bushing]` section of a design.
    pub fn from_design(d: &Design) -> Self {
        let b = &d.bushing;
        Self {
            radius_m: b.radius_m.value,
            lever_arm_m: b.lever_arm_m.value,
            friction_coefficient: b.friction_coefficient.value,
            journal: b.journal(),
        }
    }

    /// Checks that radius and lever arm are finite and positive and μ finite and non-negative
    /// (the error names the design key).
    pub fn validate(&self) -> Result<(), rmct_core::Error> {
        for (key, v) in [
            ("bushing.radius_m", self.radius_m),
            ("bushing.lever_arm_m", self.lever_arm_m),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(rmct_core::Error::invalid(
                    key,
                    format!("must be finite and positive, got {v}"),
                ));
            }
        }
        if let Some(j) = &self.journal {
            for (key, v) in [
                ("bushing.length_m", j.length_m),
                ("bushing.position_m", j.position_m),
            ] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(rmct_core::Error::invalid(
                        key,
                        format!("must be finite and positive, got {v}"),
                    ));
                }
            }
        }
        let mu = self.friction_coefficient;
        if !(mu.is_finite() && mu >= 0.0) {
            return Err(rmct_core::Error::invalid(
                "bushing.friction_coefficient",
                format!("must be finite and non-negative, got {mu}"),
            ));
        }
        Ok(())
    }
}

/// Angular momentum H = R·I·Rᵀ·ω of a body with principal inertia `inertia` (body axes).
pub fn angular_momentum(s: &BodyState, inertia: DVec3) -> DVec3 {
    let local = s.rotation.inverse() * s.angvel;
    s.rotation * (local * inertia)
}

/// Joint moment on a body over one step by Newton–Euler [N·m]:
/// M = (H(t + dt) − H(t))/dt − τ_applied.
pub fn joint_moment(
    before: &BodyState,
    after: &BodyState,
    inertia: DVec3,
    applied: DVec3,
    dt_s: f64,
) -> DVec3 {
    (angular_momentum(after, inertia) - angular_momentum(before, inertia)) / dt_s - applied
}

/// Part of a moment across the unit axis `z3` [N·m].
pub fn transverse(moment: DVec3, z3: DVec3) -> DVec3 {
    moment - z3 * moment.dot(z3)
}

/// Radial load on the bushing F = |M_⊥| / lever arm [N].
pub fn radial_load_n(transverse_moment: DVec3, lever_arm_m: f64) -> f64 {
    transverse_moment.length() / lever_arm_m
}

/// Radial-load Coulomb friction Γ_B = μ·F·r·tanh(ω_h/ω_ε) [N·m] (opposes ω_h when positive ω_h).
pub fn load_friction_nm(
    coefficient: f64,
    radius_m: f64,
    radial_load_n: f64,
    omega_h_rad_per_s: f64,
    velocity_scale_rad_per_s: f64,
) -> f64 {
    rmct_core::drive::friction_torque_nm(
        omega_h_rad_per_s,
        coefficient * radius_m * radial_load_n,
        0.0,
        0.0,
        velocity_scale_rad_per_s,
    )
}

#[cfg(test)]
mod tests {
    //! Newton–Euler recovers the gyroscopic moment of a spinning rotor whose axis is turned.
    use super::*;
    use crate::bodies::DQuat;

    #[test]
    fn precessing_rotor_needs_iz_omega_alpha_rate_about_x2() {
        let inertia = DVec3::new(1.6e-5, 1.6e-5, 2.15e-5);
        let (spin, rate, dt) = (90.0, 5.0, 1e-6);
        let state = |t: f64| {
            let a: f64 = 0.3 + rate * t;
            let q = DQuat::from_rotation_y(a) * DQuat::from_rotation_z(spin * t);
            BodyState {
                rotation: q,
                angvel: DVec3::Y * rate + (q * DVec3::Z) * spin,
            }
        };
        let m = joint_moment(&state(0.0), &state(dt), inertia, DVec3::ZERO, dt);
        let x2 = DQuat::from_rotation_y(0.3 + 0.5 * rate * dt) * DVec3::X;
        let expect = x2 * (inertia.z * spin * rate);
        assert!(
            (m - expect).length() < 1e-4 * expect.length(),
            "{m:?} {expect:?}"
        );
        let f = radial_load_n(transverse(m, state(0.0).axis(DVec3::Z)), 0.02);
        assert!((f - inertia.z * spin * rate / 0.02).abs() < 1e-3 * f);
    }
}
