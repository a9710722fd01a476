//! Identification of the bushing friction coefficient from a measured speed loss.
//!
//! The paper reports that the prototype loses about 100 r/min at α = 30° (Table V, §V-B) and
//! attributes the stationary model's ≈ 7 % error at high α to bushing friction (§IV-B). The
//! rigid model has one free parameter for it, μ of `[bushing]`. It is identified once, like the
//! paper's friction parameters: the steady motor speed is measured at α = 0 and at α (bushing
//! load friction on), and μ is found by bisection on [0, 20] so that the loss
//! ω̄(0) − ω̄(α; μ) equals the target. The loss grows monotonically with μ (and without bound
//! as the bushing approaches self-locking, μ·r·sin α/L → cos α for the paper projection).
//!
//! Steady speed: a run from the steady state at α = 0 (speed and current of the reference
//! run), `settle_s` to let the mechanical transient (τ0 = 0.35 s) and the coupling ring-down
//! decay, then the mean motor speed over `window_s`.

use crate::{Error, RigidModel, RigidOptions};
use rmct_core::{AlphaProfile, CouplingLaw, Design, Scenario};

/// Settling time before the averaging window [s] (7 τ0 of Fig. 10).
pub const SETTLE_S: f64 = 2.5;
/// Averaging window of the steady speed [s] (≈ 7 motor revolutions at 885 r/min).
pub const WINDOW_S: f64 = 0.5;

/// Mean steady motor speed at constant α and voltage [rad/s], starting from `omega0` with the
/// steady current (U − λω0)/R.
pub fn steady_motor_speed(
    model: &RigidModel,
    law: &dyn CouplingLaw,
    alpha_rad: f64,
    voltage_v: f64,
    omega0_rad_per_s: f64,
) -> Result<f64, Error> {
    let d = model.design();
    let mut sc = Scenario::step(voltage_v, alpha_rad, SETTLE_S + WINDOW_S);
    sc.alpha = AlphaProfile::Constant { alpha_rad };
    sc.initial.omega_m_rad_per_s = omega0_rad_per_s;
    sc.initial.omega_h_rad_per_s = omega0_rad_per_s;
    sc.initial.current_a = (voltage_v - d.motor.torque_constant_nm_per_a.value * omega0_rad_per_s)
        / d.motor.resistance_ohm.value;
    let ts = model.simulate_detailed(law, &sc)?.series;
    Ok(ts.mean(SETTLE_S, SETTLE_S + WINDOW_S, |s| s.omega_m_rad_per_s))
}

/// Result of [`identify_bushing_friction`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BushingIdentification {
    /// Identified μ [-].
    pub friction_coefficient: f64,
    /// Steady motor speed at α = 0 [rad/s].
    pub reference_speed_rad_per_s: f64,
    /// Loss ω̄(0) − ω̄(α) at the identified μ [rad/s].
    pub loss_rad_per_s: f64,
    /// Loss with μ = 0 (projection and ripple only) [rad/s].
    pub loss_without_load_friction_rad_per_s: f64,
    /// Rigid-model runs used.
    pub runs: usize,
}

/// Identifies μ so that the steady speed loss at `alpha_rad` against α = 0 is
/// `target_loss_rad_per_s`, by bisection to |Δμ| < `tolerance` (see the module doc).
pub fn identify_bushing_friction(
    design: &Design,
    law: &dyn CouplingLaw,
    alpha_rad: f64,
    voltage_v: f64,
    target_loss_rad_per_s: f64,
    tolerance: f64,
    options: RigidOptions,
) -> Result<BushingIdentification, Error> {
    let with_mu = |mu: f64| -> Result<RigidModel, Error> {
        let mut d = design.clone();
        d.bushing.friction_coefficient.value = mu;
        RigidModel::new(
            &d,
            RigidOptions {
                bushing_load_friction: true,
                ..options
            },
        )
    };
    let lambda = design.motor.torque_constant_nm_per_a.value;
    let guess = voltage_v / lambda * 0.95;
    let reference = steady_motor_speed(&with_mu(0.0)?, law, 0.0, voltage_v, guess)?;
    let loss = |mu: f64| -> Result<f64, Error> {
        Ok(reference - steady_motor_speed(&with_mu(mu)?, law, alpha_rad, voltage_v, reference)?)
    };
    let loss0 = loss(0.0)?;
    let (mut lo, mut hi) = (0.0, 20.0);
    let mut runs = 2;
    if loss0 >= target_loss_rad_per_s {
        hi = 0.0;
    }
    while hi - lo > tolerance {
        let mid = 0.5 * (lo + hi);
        runs += 1;
        if loss(mid)? < target_loss_rad_per_s {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let mu = 0.5 * (lo + hi);
    runs += 1;
    Ok(BushingIdentification {
        friction_coefficient: mu,
        reference_speed_rad_per_s: reference,
        loss_rad_per_s: loss(mu)?,
        loss_without_load_friction_rad_per_s: loss0,
        runs,
    })
}
