//! Motor, friction and servo laws shared by the reduced and the rigid-body model (eqs. 8–11).
//!
//! The laws take plain parameter structs of SI values ([`DriveParams`] and its parts,
//! [`ServoParams`]), built once from a [`Design`] by their `from_design` (or written by hand),
//! so that the models' hot loops never read the design file's types.

use crate::design::Design;
use crate::error::Error;

/// The regularised dry + viscous (+ quadratic) friction of one axis, eqs. 8–9.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Friction {
    /// Dry (Coulomb) friction Γ_s [N·m].
    pub dry_nm: f64,
    /// Viscous friction Γ_f [N·m·s/rad].
    pub viscous_nm_s_per_rad: f64,
    /// Quadratic (fluid) drag c_q [N·m·s²/rad²].
    pub quadratic_nm_s2_per_rad2: f64,
    /// Velocity scale ω_ε of the regularised Coulomb term [rad/s].
    pub velocity_scale_rad_per_s: f64,
}

impl Friction {
    /// Γ_F(ω) = Γ_s·tanh(ω/ω_ε) + Γ_f·ω + c_q·ω·|ω| [N·m] ([`friction_torque_nm`]).
    pub fn torque_nm(&self, omega_rad_per_s: f64) -> f64 {
        friction_torque_nm(
            omega_rad_per_s,
            self.dry_nm,
            self.viscous_nm_s_per_rad,
            self.quadratic_nm_s2_per_rad2,
            self.velocity_scale_rad_per_s,
        )
    }

    fn validate(&self, axis: &str) -> Result<(), Error> {
        non_negative(&format!("{axis}.dry_friction_nm"), self.dry_nm)?;
        non_negative(
            &format!("{axis}.viscous_friction_nm_s_per_rad"),
            self.viscous_nm_s_per_rad,
        )?;
        non_negative(
            &format!("{axis}.quadratic_drag_nm_s2_per_rad2"),
            self.quadratic_nm_s2_per_rad2,
        )?;
        positive(
            "friction.velocity_scale_rad_per_s",
            self.velocity_scale_rad_per_s,
        )
    }
}

/// The brushed DC motor (eq. 10) and body S1, its shaft and magnet carrier (eq. 12).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorParams {
    /// Armature resistance R [Ω].
    pub resistance_ohm: f64,
    /// Armature inductance L [H].
    pub inductance_h: f64,
    /// Torque / back-EMF constant λ [N·m/A = V·s/rad].
    pub torque_constant_nm_per_a: f64,
    /// Moment of inertia I_z1 of S1 about z1 [kg·m²].
    pub inertia_kg_m2: f64,
    /// Motor-axis friction Γ_Fm (eq. 8; no quadratic term).
    pub friction: Friction,
}

impl MotorParams {
    /// The `[motor]` section and the `[friction]` velocity scale of a design.
    pub fn from_design(d: &Design) -> Self {
        let m = &d.motor;
        Self {
            resistance_ohm: m.resistance_ohm.value,
            inductance_h: m.inductance_h.value,
            torque_constant_nm_per_a: m.torque_constant_nm_per_a.value,
            inertia_kg_m2: m.inertia_kg_m2.value,
            friction: Friction {
                dry_nm: m.dry_friction_nm.value,
                viscous_nm_s_per_rad: m.viscous_friction_nm_s_per_rad.value,
                quadratic_nm_s2_per_rad2: 0.0,
                velocity_scale_rad_per_s: d.friction.velocity_scale_rad_per_s.value,
            },
        }
    }

    /// Eq. 10 in current form (τm = λ·I_m): dI/dt = (U − R·I − λ·ω_m)/L [A/s].
    pub fn current_rate(&self, voltage_v: f64, current_a: f64, omega_m_rad_per_s: f64) -> f64 {
        (voltage_v
            - self.resistance_ohm * current_a
            - self.torque_constant_nm_per_a * omega_m_rad_per_s)
            / self.inductance_h
    }

    /// Motor electromagnetic torque τm = λ·I_m (eq. 10) [N·m].
    pub fn torque_nm(&self, current_a: f64) -> f64 {
        self.torque_constant_nm_per_a * current_a
    }

    /// Motor-axis friction Γ_Fm(ω_m) (eq. 8) [N·m].
    pub fn friction_nm(&self, omega_m_rad_per_s: f64) -> f64 {
        self.friction.torque_nm(omega_m_rad_per_s)
    }
}

/// Body S3, the propeller and spherical inner rotor, and its joint to the fork (eqs. 9, 13).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PropellerParams {
    /// Moment of inertia I_z3 about the propeller axis z3 [kg·m²].
    pub inertia_z_kg_m2: f64,
    /// Transverse moment of inertia I_x3 (= I_y3) [kg·m²].
    pub inertia_x_kg_m2: f64,
    /// Propeller-axis friction Γ_Fh (eq. 9) with its quadratic fluid drag.
    pub friction: Friction,
}

impl PropellerParams {
    /// The `[propeller]` section and the `[friction]` velocity scale of a design.
    pub fn from_design(d: &Design) -> Self {
        let p = &d.propeller;
        Self {
            inertia_z_kg_m2: p.inertia_z_kg_m2.value,
            inertia_x_kg_m2: p.inertia_x_kg_m2.value,
            friction: Friction {
                dry_nm: p.dry_friction_nm.value,
                viscous_nm_s_per_rad: p.viscous_friction_nm_s_per_rad.value,
                quadratic_nm_s2_per_rad2: p.quadratic_drag_nm_s2_per_rad2.value,
                velocity_scale_rad_per_s: d.friction.velocity_scale_rad_per_s.value,
            },
        }
    }

    /// Propeller-axis friction Γ_Fh(ω_h) (eq. 9), plus its quadratic fluid drag [N·m].
    pub fn friction_nm(&self, omega_h_rad_per_s: f64) -> f64 {
        self.friction.torque_nm(omega_h_rad_per_s)
    }
}

/// Body S2, the fork, and its revolute joint about y0 (eq. 11).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForkParams {
    /// Combined inertia I_y23 of fork and propeller about y2 = y0 [kg·m²].
    pub inertia_y_kg_m2: f64,
    /// Fork-joint friction Γ_Ff (in eq. 11; no quadratic term).
    pub friction: Friction,
}

impl ForkParams {
    /// The `[fork]` section and the `[friction]` velocity scale of a design.
    pub fn from_design(d: &Design) -> Self {
        let f = &d.fork;
        Self {
            inertia_y_kg_m2: f.inertia_y_kg_m2.value,
            friction: Friction {
                dry_nm: f.dry_friction_nm.value,
                viscous_nm_s_per_rad: f.viscous_friction_nm_s_per_rad.value,
                quadratic_nm_s2_per_rad2: 0.0,
                velocity_scale_rad_per_s: d.friction.velocity_scale_rad_per_s.value,
            },
        }
    }

    /// Fork-joint friction Γ_Ff(α̇) (in eq. 11) [N·m].
    pub fn friction_nm(&self, alpha_rate_rad_per_s: f64) -> f64 {
        self.friction.torque_nm(alpha_rate_rad_per_s)
    }
}

/// The drive train both dynamic models share: motor, propeller and fork.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveParams {
    /// Motor and body S1.
    pub motor: MotorParams,
    /// Propeller and body S3.
    pub propeller: PropellerParams,
    /// Fork, body S2.
    pub fork: ForkParams,
}

impl DriveParams {
    /// The drive of a design (read once; the design is validated by its own `validate`).
    pub fn from_design(d: &Design) -> Self {
        Self {
            motor: MotorParams::from_design(d),
            propeller: PropellerParams::from_design(d),
            fork: ForkParams::from_design(d),
        }
    }

    /// Checks what the laws need of hand-written values: finite, positive R, L, λ, inertias and
    /// velocity scales, non-negative frictions. The error names the design key of the field.
    /// (A design's own validation is stricter: it also bounds each value.)
    pub fn validate(&self) -> Result<(), Error> {
        let m = &self.motor;
        positive("motor.resistance_ohm", m.resistance_ohm)?;
        positive("motor.inductance_h", m.inductance_h)?;
        positive("motor.torque_constant_nm_per_a", m.torque_constant_nm_per_a)?;
        positive("motor.inertia_kg_m2", m.inertia_kg_m2)?;
        m.friction.validate("motor")?;
        let p = &self.propeller;
        positive("propeller.inertia_z_kg_m2", p.inertia_z_kg_m2)?;
        positive("propeller.inertia_x_kg_m2", p.inertia_x_kg_m2)?;
        p.friction.validate("propeller")?;
        positive("fork.inertia_y_kg_m2", self.fork.inertia_y_kg_m2)?;
        self.fork.friction.validate("fork")
    }

    /// Servo torque of eq. 11: τf = α̈·I_y23 + α̇·ω_h·(I_x3 − I_z3) + Γ_Ff [N·m].
    pub fn servo_torque_eq11_nm(
        &self,
        alpha_accel: f64,
        alpha_rate: f64,
        omega_h_rad_per_s: f64,
    ) -> f64 {
        alpha_accel * self.fork.inertia_y_kg_m2
            + alpha_rate
                * omega_h_rad_per_s
                * (self.propeller.inertia_x_kg_m2 - self.propeller.inertia_z_kg_m2)
            + self.fork.friction_nm(alpha_rate)
    }

    /// The torque the servo must deliver about y0 [N·m]:
    /// τ_s = I_y23·α̈ + Γ_Ff(α̇) − T_α,
    /// Newton about the fork axis for fork + propeller. T_α is the field's torque on the inner
    /// rotor about y0 ([`crate::CouplingTorques::fork_nm`], negative at α > 0), so −T_α is the
    /// magnetic holding torque. Unlike eq. 11 it has no gyroscopic term: for an axisymmetric
    /// propeller I_z3·ω_h·α̇ acts about x2 and loads the bushing, not the servo.
    pub fn servo_torque_nm(&self, alpha_accel: f64, alpha_rate: f64, fork_coupling_nm: f64) -> f64 {
        alpha_accel * self.fork.inertia_y_kg_m2 + self.fork.friction_nm(alpha_rate)
            - fork_coupling_nm
    }
}

/// The position servo that sets α: its limits and the bandwidth of its loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoParams {
    /// Stall torque [N·m].
    pub max_torque_nm: f64,
    /// No-load speed [rad/s].
    pub max_speed_rad_per_s: f64,
    /// Bandwidth of the position loop [Hz].
    pub bandwidth_hz: f64,
}

impl ServoParams {
    /// The `[servo]` section of a design (its speed converted from °/s).
    pub fn from_design(d: &Design) -> Self {
        Self {
            max_torque_nm: d.servo.max_torque_nm.value,
            max_speed_rad_per_s: d.servo.max_speed_deg_per_s.value.to_radians(),
            bandwidth_hz: d.servo.bandwidth_hz.value,
        }
    }

    /// Checks that every limit is finite and positive (the error names the design key).
    pub fn validate(&self) -> Result<(), Error> {
        positive("servo.max_torque_nm", self.max_torque_nm)?;
        positive("servo.max_speed_deg_per_s", self.max_speed_rad_per_s)?;
        positive("servo.bandwidth_hz", self.bandwidth_hz)
    }
}

fn positive(key: &str, v: f64) -> Result<(), Error> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            format!("must be finite and positive, got {v}"),
        ))
    }
}

fn non_negative(key: &str, v: f64) -> Result<(), Error> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            format!("must be finite and non-negative, got {v}"),
        ))
    }
}

/// Regularised dry + viscous (+ quadratic) friction, eqs. 8–9:
/// Γ_F = Γ_s·tanh(ω/ω_ε) + Γ_f·ω + c_q·ω·|ω| [N·m].
///
/// The tanh replaces sign(ω) so that the law is smooth for the integrators: below the breakaway
/// torque the shaft creeps at less than ω_ε·atanh(τ/Γ_s) (it "sticks"), and it does not chatter.
pub fn friction_torque_nm(
    omega_rad_per_s: f64,
    dry_nm: f64,
    viscous_nm_s: f64,
    quadratic: f64,
    velocity_scale: f64,
) -> f64 {
    dry_nm * (omega_rad_per_s / velocity_scale).tanh()
        + viscous_nm_s * omega_rad_per_s
        + quadratic * omega_rad_per_s * omega_rad_per_s.abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_is_odd_and_saturates_to_coulomb() {
        let f = |w| friction_torque_nm(w, 0.01, 1e-4, 0.0, 0.05);
        assert!((f(100.0) - (0.01 + 1e-2)).abs() < 1e-12);
        assert!((f(-3.0) + f(3.0)).abs() < 1e-15);
        assert_eq!(f(0.0), 0.0);
    }

    #[test]
    fn current_settles_where_eq_10_balances_and_bad_values_are_named() {
        let mut d = DriveParams::from_design(
            &Design::from_toml_str(include_str!("../../../geometry/chocron2014.toml")).unwrap(),
        );
        let m = &d.motor;
        // eq. 10 with İ = 0: I = (U − λω)/R
        let i = (6.44 - m.torque_constant_nm_per_a * 90.0) / m.resistance_ohm;
        assert!(m.current_rate(6.44, i, 90.0).abs() < 1e-12);
        assert!(m.current_rate(6.44, 0.0, 90.0) > 0.0);
        assert!(d.validate().is_ok());
        d.fork.friction.dry_nm = -1.0;
        let e = d.validate().unwrap_err().to_string();
        assert!(e.contains("fork.dry_friction_nm"), "{e}");
    }
}
