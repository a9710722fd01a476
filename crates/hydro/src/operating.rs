//! The steady operating point of the drive with a propeller load, and the slip limits.
//!
//! At steady state at constant α (coupling ripple averaged out) motor and propeller turn at one
//! speed ω, İ = 0 and ω̇ = 0 in eqs. 10, 12 and 13:
//! - U = R·I + λ·ω (eq. 10);
//! - T_h = Γ_Fh(ω) + Q(ω) + Γ_load (eq. 13): the coupling carries the propeller-axis load;
//! - λ·I = Γ_Fm(ω) + g·T_h (eq. 12), with g = 1/cos α for the paper's projection (eq. 13:
//!   T_h = −T_m·cos α) and g = 1 for an energy-consistent law (mean power balance).
//!
//! Eliminating I: λ(U − λω)/R = Γ_Fm(ω) + g·[Γ_Fh(ω) + Q(ω) + Γ_load], one equation in ω whose
//! left side falls and right side rises with ω; [`steady_state`] solves it by bisection on
//! [0, U/λ]. The coupling keeps synchronism while T_h stays below its pull-out torque P(α):
//! [`max_speed_before_slip`] is the speed where Γ_Fh + Q + Γ_load = P(α).

use rmct_core::drive::{MotorParams, PropellerParams};
use rmct_core::{Design, HydroLoad, Projection, PropellerLoad};

/// A steady operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyState {
    /// Common speed of motor and propeller ω [rad/s].
    pub omega_rad_per_s: f64,
    /// Motor current I [A].
    pub current_a: f64,
    /// Hydrodynamic torque and thrust at ω.
    pub hydro: HydroLoad,
    /// Torque the coupling carries to the propeller, T_h = Γ_Fh + Q + Γ_load [N·m].
    pub coupling_torque_nm: f64,
}

/// g of the module doc: motor-side coupling torque per unit propeller torque.
pub fn motor_torque_factor(projection: Projection, alpha_rad: f64) -> f64 {
    match projection {
        Projection::Paper => 1.0 / alpha_rad.cos(),
        Projection::Energy => 1.0,
    }
}

fn propeller_axis_load(
    p: &PropellerParams,
    load: Option<&dyn PropellerLoad>,
    extra_load_nm: f64,
    omega: f64,
) -> (f64, HydroLoad) {
    let h = load.map(|l| l.load_at(omega)).unwrap_or_default();
    (p.friction_nm(omega) + h.torque_nm + extra_load_nm, h)
}

/// The steady state at voltage `voltage_v` (≥ 0) and constant α (module doc), with the
/// propeller load `load` (or none) and a constant extra load `extra_load_nm`. `None` when the
/// motor cannot turn against the load (stall torque λU/R below g·Γ_load).
pub fn steady_state(
    d: &Design,
    load: Option<&dyn PropellerLoad>,
    extra_load_nm: f64,
    projection: Projection,
    alpha_rad: f64,
    voltage_v: f64,
) -> Option<SteadyState> {
    let (motor, prop) = (MotorParams::from_design(d), PropellerParams::from_design(d));
    let (r, lam) = (motor.resistance_ohm, motor.torque_constant_nm_per_a);
    let g = motor_torque_factor(projection, alpha_rad);
    let f = |w: f64| {
        let (p, _) = propeller_axis_load(&prop, load, extra_load_nm, w);
        lam * (voltage_v - lam * w) / r - motor.friction_nm(w) - g * p
    };
    let (mut a, mut b) = (0.0, voltage_v / lam);
    if f(a).partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if f(m) > 0.0 {
            a = m
        } else {
            b = m
        }
        if b - a <= 1e-15 * b.max(1.0) {
            break;
        }
    }
    let w = 0.5 * (a + b);
    let (p, hydro) = propeller_axis_load(&prop, load, extra_load_nm, w);
    Some(SteadyState {
        omega_rad_per_s: w,
        current_a: (voltage_v - lam * w) / r,
        hydro,
        coupling_torque_nm: p,
    })
}

/// The speed [rad/s] at which the steady propeller-axis load Γ_Fh(ω) + Q(ω) + Γ_load reaches
/// the pull-out torque `pull_out_nm`: above it no steady synchronous state exists. `Some(0)` if
/// the load at rest already exceeds it; `None` if it is not reached below 10⁵ rad/s.
pub fn max_speed_before_slip(
    d: &Design,
    load: Option<&dyn PropellerLoad>,
    extra_load_nm: f64,
    pull_out_nm: f64,
) -> Option<f64> {
    let prop = PropellerParams::from_design(d);
    let excess = |w: f64| propeller_axis_load(&prop, load, extra_load_nm, w).0 - pull_out_nm;
    if excess(0.0) >= 0.0 {
        return Some(0.0);
    }
    let mut b = 1.0;
    while excess(b) < 0.0 {
        b *= 2.0;
        if b > 1e5 {
            return None;
        }
    }
    let mut a = 0.0;
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if excess(m) < 0.0 {
            a = m
        } else {
            b = m
        }
        if b - a <= 1e-14 * b {
            break;
        }
    }
    Some(0.5 * (a + b))
}
