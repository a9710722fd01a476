//! The sections of a design file. Units are in the field names; defaults in the docs.

use super::{check, non_negative_up_to, positive_up_to, within, Param};
use crate::coupling::Projection;
use crate::error::Error;
use serde::{Deserialize, Serialize};

/// Bounds of every moment of inertia [kg·m²]: from a 5 mm micro-rotor to a 0.5 m, 40 kg disc.
const MIN_INERTIA: f64 = 1e-9;
const MAX_INERTIA: f64 = 10.0;
const INERTIA_WHY: &str = "kg·m²; from a 5 mm micro-rotor to a 0.5 m, 40 kg disc";
/// Bound of every dry-friction torque [N·m].
const MAX_FRICTION_NM: f64 = 1e3;
const FRICTION_WHY: &str = "N·m; bearing friction of a thruster drive";
/// Bound of every viscous coefficient [N·m·s/rad].
const MAX_VISCOUS: f64 = 10.0;
const VISCOUS_WHY: &str = "N·m·s/rad; 10 N·m at 1 rad/s";

/// `[fem_fit]`: the FEM-fit coupling law, eq. 15.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FemFitDesign {
    /// Amplitude A of each term of eq. 15 [N·m] (paper: 0.115).
    pub amplitude_nm: Param,
    /// Exponent of cos α (paper: 0.5).
    pub alpha_exponent: Param,
    /// Number of magnets = poles = limbs N, even, 2–24 (paper: 4).
    pub pole_count: u32,
    /// Propeller-torque projection: `paper` (eq. 13, T_h = Γ cos α) or `energy` (default `paper`).
    #[serde(default)]
    pub projection: Projection,
}

impl FemFitDesign {
    /// Checks the section's physical ranges.
    pub fn validate(&self) -> Result<(), Error> {
        positive_up_to(
            "fem_fit.amplitude_nm",
            &self.amplitude_nm,
            1e3,
            "N·m per term; a thruster coupling, 1e4 times the prototype's 0.115",
        )?;
        within(
            "fem_fit.alpha_exponent",
            &self.alpha_exponent,
            0.0,
            10.0,
            "exponent of cos α; the paper's fit has 0.5",
        )?;
        validate_pole_count("fem_fit.pole_count", self.pole_count)
    }
}

/// Checks N even, 2 ≤ N ≤ 24.
pub fn validate_pole_count(key: &str, n: u32) -> Result<(), Error> {
    if !(2..=24).contains(&n) || !n.is_multiple_of(2) {
        return Err(Error::invalid(
            key,
            format!("must be even and between 2 and 24, got {n}"),
        ));
    }
    Ok(())
}

/// Smallest armature resistance [Ω]: a tenth of the brushes-and-leads resistance of a
/// kilowatt DC motor (1e-3 Ω). Below it the electrical pole L/R leaves every integrator's range
/// and the current I = U/R of a stalled motor is unbounded.
pub const MIN_RESISTANCE_OHM: f64 = 1e-4;

/// `[motor]`: brushed DC motor (eq. 10) and body S1 (motor shaft + magnet carrier).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorDesign {
    /// Armature resistance R [Ω].
    pub resistance_ohm: Param,
    /// Armature inductance L [H].
    pub inductance_h: Param,
    /// Torque / back-EMF constant λ [N·m/A = V·s/rad].
    pub torque_constant_nm_per_a: Param,
    /// Moment of inertia I_z1 of S1 about z1 [kg·m²].
    pub inertia_kg_m2: Param,
    /// Dry friction Γ_Fms (eq. 8) [N·m].
    pub dry_friction_nm: Param,
    /// Viscous friction Γ_Fmf (eq. 8) [N·m·s/rad].
    pub viscous_friction_nm_s_per_rad: Param,
}

impl MotorDesign {
    /// Checks the section's physical ranges.
    pub fn validate(&self) -> Result<(), Error> {
        within(
            "motor.resistance_ohm",
            &self.resistance_ohm,
            MIN_RESISTANCE_OHM,
            1e4,
            "Ω; armature resistances of DC motors from kW to sub-watt are 1e-3 to 1e3 (brushes and \
             leads alone add 1e-3)",
        )?;
        within(
            "motor.inductance_h",
            &self.inductance_h,
            1e-7,
            1.0,
            "H; armature inductances of DC motors",
        )?;
        within(
            "motor.torque_constant_nm_per_a",
            &self.torque_constant_nm_per_a,
            1e-4,
            10.0,
            "N·m/A; torque constants of DC motors",
        )?;
        within(
            "motor.inertia_kg_m2",
            &self.inertia_kg_m2,
            MIN_INERTIA,
            MAX_INERTIA,
            INERTIA_WHY,
        )?;
        non_negative_up_to(
            "motor.dry_friction_nm",
            &self.dry_friction_nm,
            MAX_FRICTION_NM,
            FRICTION_WHY,
        )?;
        non_negative_up_to(
            "motor.viscous_friction_nm_s_per_rad",
            &self.viscous_friction_nm_s_per_rad,
            MAX_VISCOUS,
            VISCOUS_WHY,
        )
    }
}

/// `[propeller]`: body S3 (propeller + spherical inner rotor) and its joint to the fork.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PropellerDesign {
    /// Moment of inertia I_z3 about the propeller axis z3 [kg·m²].
    pub inertia_z_kg_m2: Param,
    /// Transverse moment of inertia I_x3 (= I_y3, symmetric propeller) [kg·m²].
    pub inertia_x_kg_m2: Param,
    /// Dry friction Γ_Fhs (eq. 9) [N·m].
    pub dry_friction_nm: Param,
    /// Viscous friction Γ_Fhf (eq. 9) [N·m·s/rad].
    pub viscous_friction_nm_s_per_rad: Param,
    /// Quadratic (fluid) drag [N·m·s²/rad²] (default 0: the prototype ran in air).
    #[serde(default = "zero")]
    pub quadratic_drag_nm_s2_per_rad2: Param,
    /// The propeller in water, `[propeller.hydro]` (absent: no hydrodynamic load).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hydro: Option<super::hydro::HydroDesign>,
}

impl PropellerDesign {
    /// Checks the section's physical ranges.
    pub fn validate(&self) -> Result<(), Error> {
        within(
            "propeller.inertia_z_kg_m2",
            &self.inertia_z_kg_m2,
            MIN_INERTIA,
            MAX_INERTIA,
            INERTIA_WHY,
        )?;
        within(
            "propeller.inertia_x_kg_m2",
            &self.inertia_x_kg_m2,
            MIN_INERTIA,
            MAX_INERTIA,
            INERTIA_WHY,
        )?;
        non_negative_up_to(
            "propeller.dry_friction_nm",
            &self.dry_friction_nm,
            MAX_FRICTION_NM,
            FRICTION_WHY,
        )?;
        non_negative_up_to(
            "propeller.viscous_friction_nm_s_per_rad",
            &self.viscous_friction_nm_s_per_rad,
            MAX_VISCOUS,
            VISCOUS_WHY,
        )?;
        non_negative_up_to(
            "propeller.quadratic_drag_nm_s2_per_rad2",
            &self.quadratic_drag_nm_s2_per_rad2,
            MAX_VISCOUS,
            "N·m·s²/rad²; 1 N·m at 0.3 rad/s",
        )?;
        match &self.hydro {
            Some(h) => h.validate(),
            None => Ok(()),
        }
    }
}

/// `[fork]`: body S2 and its revolute joint about y0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForkDesign {
    /// Combined inertia I_y23 of fork and propeller about y2 = y0 (eq. 11) [kg·m²].
    pub inertia_y_kg_m2: Param,
    /// Dry friction of the fork joint (Γ_Ff of eq. 11) [N·m].
    pub dry_friction_nm: Param,
    /// Viscous friction of the fork joint [N·m·s/rad].
    pub viscous_friction_nm_s_per_rad: Param,
}

impl ForkDesign {
    /// Checks the section's physical ranges.
    pub fn validate(&self) -> Result<(), Error> {
        within(
            "fork.inertia_y_kg_m2",
            &self.inertia_y_kg_m2,
            MIN_INERTIA,
            MAX_INERTIA,
            INERTIA_WHY,
        )?;
        non_negative_up_to(
            "fork.dry_friction_nm",
            &self.dry_friction_nm,
            MAX_FRICTION_NM,
            FRICTION_WHY,
        )?;
        non_negative_up_to(
            "fork.viscous_friction_nm_s_per_rad",
            &self.viscous_friction_nm_s_per_rad,
            MAX_VISCOUS,
            VISCOUS_WHY,
        )
    }
}

/// `[servo]`: the position servo that sets α (prototype: Futaba S3003 at 6 V).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoDesign {
    /// Stall torque [N·m] (S3003 at 6 V: 4.1 kg·cm ≈ 0.40 N·m).
    pub max_torque_nm: Param,
    /// No-load speed [°/s] (S3003 at 6 V: 0.19 s/60° ≈ 316 °/s).
    pub max_speed_deg_per_s: Param,
    /// Acceleration limit of α profiles [°/s²] (default 20 000).
    #[serde(default = "default_servo_accel")]
    pub max_accel_deg_per_s2: Param,
    /// Bandwidth of the position loop used by the rigid-body servo [Hz] (default 10).
    #[serde(default = "default_servo_bandwidth")]
    pub bandwidth_hz: Param,
}

impl ServoDesign {
    /// Checks the section's physical ranges.
    pub fn validate(&self) -> Result<(), Error> {
        positive_up_to(
            "servo.max_torque_nm",
            &self.max_torque_nm,
            1e3,
            "N·m; servo stall torques",
        )?;
        positive_up_to(
            "servo.max_speed_deg_per_s",
            &self.max_speed_deg_per_s,
            1e5,
            "°/s; 300 r/min, 50 times a hobby servo",
        )?;
        positive_up_to(
            "servo.max_accel_deg_per_s2",
            &self.max_accel_deg_per_s2,
            1e8,
            "°/s²",
        )?;
        positive_up_to(
            "servo.bandwidth_hz",
            &self.bandwidth_hz,
            1e3,
            "Hz; position loops of servos are 1-100 Hz",
        )
    }
}

/// `[bushing]`: the plain bushing at A that guides the propeller shaft in the fork.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BushingDesign {
    /// Bushing bore radius: friction torque = μ·F_radial·radius [m].
    pub radius_m: Param,
    /// Distance from O to the bushing along z3: F_radial = |M_transverse| / lever arm [m].
    pub lever_arm_m: Param,
    /// Coulomb friction coefficient μ of the bushing [-], in [0, 20]. An *effective* value when
    /// identified from a speed loss: it then lumps radial loads the models lack (magnetic pull,
    /// edge loading), and may exceed a dry-contact coefficient (0.1–0.4).
    pub friction_coefficient: Param,
    /// Sleeve length L_b [m]. With it (and `position_m`, `shaft_length_m`) the bushing is a
    /// journal carrying the shaft's transverse load as edge loads F/2 ∓ M_A/L_b (the `journal`
    /// module); without it, the lever-arm load |M|/`lever_arm_m`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_m: Option<Param>,
    /// Distance s_A from O to the sleeve's centre along z3 [m] (journal only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position_m: Option<Param>,
    /// Length of the propeller shaft from O to its end [m]: the sleeve must lie on it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shaft_length_m: Option<Param>,
    /// Contact pressure of the journal: `edge` (two edge loads, default) or `linear`.
    #[serde(default)]
    pub pressure: PressureChoice,
}

/// The `[bushing] pressure` key: how the journal's contact pressure is distributed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PressureChoice {
    /// Two edge loads at the sleeve's ends.
    #[default]
    Edge,
    /// A linear pressure along the sleeve.
    Linear,
}

impl BushingDesign {
    fn validate_journal(&self) -> Result<(), Error> {
        let given = [
            ("bushing.length_m", &self.length_m),
            ("bushing.position_m", &self.position_m),
            ("bushing.shaft_length_m", &self.shaft_length_m),
        ];
        let Some((key, _)) = given.iter().find(|(_, p)| p.is_some()) else {
            return Ok(());
        };
        if let Some((missing, _)) = given.iter().find(|(_, p)| p.is_none()) {
            return Err(Error::invalid(
                *missing,
                format!("is required with {key}: a journal needs its length, position and the shaft's length"),
            ));
        }
        let get = |p: &Option<Param>| p.as_ref().map_or(0.0, |p| p.value);
        let (l, s, shaft) = (
            get(&self.length_m),
            get(&self.position_m),
            get(&self.shaft_length_m),
        );
        for (key, p) in given {
            if let Some(p) = p {
                positive_up_to(key, p, 10.0, "m; a thruster's propeller shaft")?;
            }
        }
        if l > shaft {
            return Err(Error::invalid(
                "bushing.length_m",
                format!(
                    "{l} m is longer than the propeller shaft (bushing.shaft_length_m = {shaft} m)"
                ),
            ));
        }
        if s - 0.5 * l < 0.0 || s + 0.5 * l > shaft {
            return Err(Error::invalid(
                "bushing.position_m",
                format!(
                    "the sleeve (centre {s} m, length {l} m) must lie on the shaft, between O and \
                     bushing.shaft_length_m = {shaft} m"
                ),
            ));
        }
        Ok(())
    }

    /// Checks the section's physical ranges.
    pub fn validate(&self) -> Result<(), Error> {
        positive_up_to("bushing.radius_m", &self.radius_m, 1.0, "m; a shaft bore")?;
        self.validate_journal()?;
        positive_up_to(
            "bushing.lever_arm_m",
            &self.lever_arm_m,
            10.0,
            "m; distance from O to the bushing",
        )?;
        check(
            "bushing.friction_coefficient",
            &self.friction_coefficient,
            |v| (0.0..=20.0).contains(&v),
            "in [0, 20]",
        )
    }
}

/// `[friction]`: numerics of the dry-friction law shared by the dynamic models.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionModelDesign {
    /// Velocity scale ω_ε of the regularised Coulomb law Γ_s·tanh(ω/ω_ε) [rad/s] (default 0.05).
    #[serde(default = "default_friction_velocity")]
    pub velocity_scale_rad_per_s: Param,
}

impl Default for FrictionModelDesign {
    fn default() -> Self {
        Self {
            velocity_scale_rad_per_s: default_friction_velocity(),
        }
    }
}

impl FrictionModelDesign {
    /// Checks the section's physical ranges.
    pub fn validate(&self) -> Result<(), Error> {
        within(
            "friction.velocity_scale_rad_per_s",
            &self.velocity_scale_rad_per_s,
            1e-6,
            10.0,
            "rad/s; the regularisation must stay well below running speeds of 10-1000 rad/s",
        )
    }
}

fn zero() -> Param {
    Param::new(0.0)
}
fn default_servo_accel() -> Param {
    Param::new(20_000.0)
}
fn default_servo_bandwidth() -> Param {
    Param::new(10.0)
}
fn default_friction_velocity() -> Param {
    Param::new(0.05)
}
