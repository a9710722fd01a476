//! The coupling-law interface shared by every model (FEM fit, reluctance network, torque maps).
//!
//! ## Sign convention (used by every implementation)
//! - `motor_nm` is the coupling torque on the motor rotor about z1 = z0; `propeller_nm` the torque
//!   on the propeller about z3.
//! - Twist δ = θm − θh. δ = 0 at α = 0 is the stable no-load equilibrium (limbs aligned with their
//!   poles), so the equilibrium offset is zero by construction. Positive twist (motor ahead)
//!   drives the propeller forward (`propeller_nm > 0`) and brakes the motor (`motor_nm < 0`).
//! - At α ≠ 0 the torque at δ = 0 varies with θh: that is the nonhomokinetic ripple.

use crate::names::Named;
use std::f64::consts::PI;

/// The angles a coupling law depends on [rad].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AngleState {
    /// Motor shaft angle θm about z0 [rad].
    pub theta_m_rad: f64,
    /// Propeller angle θh about z2, relative to the fork [rad].
    pub theta_h_rad: f64,
    /// Reconfiguration angle α about y0 [rad].
    pub alpha_rad: f64,
}

impl AngleState {
    /// State from the propeller angle, the twist δ = θm − θh and α.
    pub fn from_twist(twist_rad: f64, theta_h_rad: f64, alpha_rad: f64) -> Self {
        Self {
            theta_m_rad: theta_h_rad + twist_rad,
            theta_h_rad,
            alpha_rad,
        }
    }

    /// Twist δ = θm − θh [rad].
    pub fn twist_rad(&self) -> f64 {
        self.theta_m_rad - self.theta_h_rad
    }
}

/// The field's load at one state: torques [N·m] and the force on the inner rotor [N].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CouplingTorques {
    /// Torque on the motor rotor about z1 [N·m] (negative for positive twist).
    pub motor_nm: f64,
    /// Torque on the propeller about z3 [N·m] (positive for positive twist).
    pub propeller_nm: f64,
    /// Torque of the field on the inner rotor about the fork axis y0 [N·m]:
    /// T_α = ∂W′/∂α = −∂U/∂α at fixed θm and θh. Zero at α = 0 by symmetry and odd in α;
    /// negative at α > 0 (the field pulls the rotor back toward α = 0), the servo's holding load.
    pub fork_nm: f64,
    /// Net force of the field on the inner rotor's centre, world axes R0 [N]. Zero for a
    /// concentric, N-fold symmetric coupling; non-zero only where a law models an asymmetry
    /// (eccentricity).
    pub rotor_force_n: [f64; 3],
}

/// How the propeller-axis torque is obtained from the motor-axis torque.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Projection {
    /// The paper's eq. 13: propeller torque = −(motor torque)·cos α. Does not conserve energy at
    /// α ≠ 0: in steady running it absorbs Γ·(1 − cos α)·ω.
    #[default]
    Paper,
    /// Both torques derived from one magnetic energy U(θm, θh, α): T_m = −∂U/∂θm,
    /// T_h = −∂U/∂θh. Conserves energy at constant α.
    Energy,
}

impl Named for Projection {
    const ALL: &'static [Self] = &[Projection::Paper, Projection::Energy];
}

impl Projection {
    /// Name as written in files and on the command line ([`Named::name`]).
    pub fn as_str(&self) -> &'static str {
        self.name()
    }
}

/// Which coupling-torque model a design is run with. Its serde names (`fem-fit`, `reluctance`,
/// `table`) are what files and the command line say, and what each law's
/// [`CouplingLaw::name`] returns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CouplingKind {
    /// The paper's FEM-fit law, eq. 15 (`fem-fit`).
    FemFit,
    /// The reluctance network of the design's `[magnetics]` section, as a torque map (`reluctance`).
    Reluctance,
    /// The torque table of the design's `[coupling_table]` section, interpolated (`table`).
    Table,
}

impl Named for CouplingKind {
    const ALL: &'static [Self] = &[
        CouplingKind::FemFit,
        CouplingKind::Reluctance,
        CouplingKind::Table,
    ];
}

impl CouplingKind {
    /// Name as written in files and on the command line ([`Named::name`]).
    pub fn as_str(&self) -> &'static str {
        self.name()
    }
}

impl std::fmt::Display for CouplingKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for CouplingKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::from_name(s).ok_or_else(|| {
            format!(
                "unknown coupling `{s}` (expected {})",
                CouplingKind::expected()
            )
        })
    }
}

/// A coupling-torque model: torques on both rotors as a function of (θm, θh, α).
pub trait CouplingLaw: Send + Sync + std::fmt::Debug {
    /// Short name (`fem-fit`, `reluctance`, …).
    fn name(&self) -> &str;

    /// Number of magnets N (= number of poles and of limbs); torque is 2π/N-periodic in twist.
    fn pole_count(&self) -> u32;

    /// Torques on the motor and the propeller at `s` (sign convention in the module doc).
    fn torques(&self, s: &AngleState) -> CouplingTorques;

    /// The motor and propeller torques [T_m, T_h] only (what the drive train's eqs. 12–13
    /// need), bitwise equal to `torques(s).motor_nm` and `.propeller_nm`. A law may skip the
    /// work of its fork torque here; the default takes them from [`CouplingLaw::torques`].
    fn drive_torques_nm(&self, s: &AngleState) -> [f64; 2] {
        let t = self.torques(s);
        [t.motor_nm, t.propeller_nm]
    }

    /// Magnetic energy U(θm, θh, α) [J] (minus the co-energy, up to a constant): with the
    /// energy-consistent projection T_m = −∂U/∂θm and T_h = −∂U/∂θh.
    fn energy_j(&self, s: &AngleState) -> f64;

    /// Whether every torque of [`CouplingLaw::torques`] derives from the one energy
    /// [`CouplingLaw::energy_j`] (T_m = −∂U/∂θm, T_h = −∂U/∂θh, T_α = −∂U/∂α), to the law's
    /// documented accuracy. A law declares it; models do not probe for it. The paper's
    /// projection (eq. 13) is not energy-consistent at α ≠ 0.
    fn energy_consistent(&self) -> bool;

    /// Largest |α| at which the law is defined [rad]; `None` (the default) for a law defined at
    /// every α. A table law ends at its last α node: callers check a run's α against it up front.
    fn max_alpha_rad(&self) -> Option<f64> {
        None
    }

    /// The propeller torque alone, `torques(s).propeller_nm` [N·m]; a law for which it is
    /// cheaper than all torques (the reluctance network) overrides it, with the same value.
    fn propeller_torque_nm(&self, s: &AngleState) -> f64 {
        self.torques(s).propeller_nm
    }

    /// Stiffness dT_h/dδ at fixed θh and α [N·m/rad], by a central difference (step 1e-5 rad).
    fn stiffness_nm_per_rad(&self, s: &AngleState) -> f64 {
        let h = 1e-5;
        let plus = AngleState {
            theta_m_rad: s.theta_m_rad + h,
            ..*s
        };
        let minus = AngleState {
            theta_m_rad: s.theta_m_rad - h,
            ..*s
        };
        (self.propeller_torque_nm(&plus) - self.propeller_torque_nm(&minus)) / (2.0 * h)
    }

    /// Twist period 2π/N [rad].
    fn twist_period_rad(&self) -> f64 {
        2.0 * PI / self.pole_count() as f64
    }
}

impl<T: CouplingLaw + ?Sized> CouplingLaw for std::sync::Arc<T> {
    fn name(&self) -> &str {
        (**self).name()
    }
    fn pole_count(&self) -> u32 {
        (**self).pole_count()
    }
    fn torques(&self, s: &AngleState) -> CouplingTorques {
        (**self).torques(s)
    }
    fn drive_torques_nm(&self, s: &AngleState) -> [f64; 2] {
        (**self).drive_torques_nm(s)
    }
    fn energy_j(&self, s: &AngleState) -> f64 {
        (**self).energy_j(s)
    }
    fn energy_consistent(&self) -> bool {
        (**self).energy_consistent()
    }
    fn max_alpha_rad(&self) -> Option<f64> {
        (**self).max_alpha_rad()
    }
    fn propeller_torque_nm(&self, s: &AngleState) -> f64 {
        (**self).propeller_torque_nm(s)
    }
    fn stiffness_nm_per_rad(&self, s: &AngleState) -> f64 {
        (**self).stiffness_nm_per_rad(s)
    }
}
