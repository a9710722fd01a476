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

/// Means over the steady window of one constant-α run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SteadyState {
    /// Mean motor speed [rad/s].
    pub motor_speed_rad_per_s: f64,
    /// Mean propeller speed [rad/s] (below the motor's when the coupling slips).
    pub propeller_speed_rad_per_s: f64,
    /// Mean bushing radial load [N].
    pub radial_load_n: f64,
    /// Mean bushing load-friction torque [N·m].
    pub bushing_friction_nm: f64,
    /// Mean |coupling moment across z3 along x2| (c of `coupling`) [N·m].
    pub transverse_moment_nm: f64,
    /// Mean field torque about the fork axis T_α [N·m].
    pub fork_torque_nm: f64,
}

/// Steady state at constant α and voltage (module doc), starting from `omega0` with the steady
/// current (U − λω0)/R.
pub fn steady_state(
    model: &RigidModel,
    law: &dyn CouplingLaw,
    alpha_rad: f64,
    voltage_v: f64,
    omega0_rad_per_s: f64,
) -> Result<SteadyState, Error> {
    let m = &model.params().drive.motor;
    let mut sc = Scenario::step(voltage_v, alpha_rad, SETTLE_S + WINDOW_S);
    sc.alpha = AlphaProfile::Constant { alpha_rad };
    sc.initial.omega_m_rad_per_s = omega0_rad_per_s;
    sc.initial.omega_h_rad_per_s = omega0_rad_per_s;
    sc.initial.current_a =
        (voltage_v - m.torque_constant_nm_per_a * omega0_rad_per_s) / m.resistance_ohm;
    let run = model.simulate_detailed(law, &sc)?;
    let (t0, t1) = (SETTLE_S, SETTLE_S + WINDOW_S);
    let ts = &run.series;
    let diag = |f: &dyn Fn(&crate::Diagnostics) -> f64| {
        let (n, sum) = run
            .diagnostics
            .iter()
            .filter(|g| g.t_s >= t0 - 1e-12 && g.t_s <= t1 + 1e-12)
            .fold((0usize, 0.0), |(n, s), g| (n + 1, s + f(g)));
        sum / n as f64
    };
    Ok(SteadyState {
        motor_speed_rad_per_s: ts.mean(t0, t1, |s| s.omega_m_rad_per_s),
        propeller_speed_rad_per_s: ts.mean(t0, t1, |s| s.omega_h_rad_per_s),
        radial_load_n: ts.mean(t0, t1, |s| s.bushing_radial_load_n.unwrap_or(0.0)),
        bushing_friction_nm: ts.mean(t0, t1, |s| s.bushing_friction_nm.unwrap_or(0.0)),
        transverse_moment_nm: diag(&|g| g.coupling_transverse_nm.abs()),
        fork_torque_nm: diag(&|g| g.coupling_fork_moment_nm),
    })
}

impl SteadyState {
    /// The coupling slipped: the mean propeller speed is more than 1 % below the motor's (the
    /// bushing's friction exceeded the coupling's pull-out torque; the motor then runs almost
    /// free and its speed *rises*, so the loss is not monotonic in μ beyond that point).
    pub fn slipped(&self) -> bool {
        self.propeller_speed_rad_per_s < 0.99 * self.motor_speed_rad_per_s
    }
}

/// Mean steady motor speed at constant α and voltage [rad/s] ([`steady_state`]).
pub fn steady_motor_speed(
    model: &RigidModel,
    law: &dyn CouplingLaw,
    alpha_rad: f64,
    voltage_v: f64,
    omega0_rad_per_s: f64,
) -> Result<f64, Error> {
    Ok(steady_state(model, law, alpha_rad, voltage_v, omega0_rad_per_s)?.motor_speed_rad_per_s)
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
    /// The steady state at α with the identified μ (loads the model knows).
    pub at_alpha: SteadyState,
    /// Rigid-model runs used.
    pub runs: usize,
}

impl BushingIdentification {
    /// The mean radial load the bushing would need for the same friction torque with a
    /// coefficient `mu` [N]: F = μ_identified·F̄/μ (the friction torque is μ·F·r).
    pub fn radial_load_needed_n(&self, mu: f64) -> f64 {
        self.friction_coefficient * self.at_alpha.radial_load_n / mu
    }
}

/// Identifies μ so that the steady speed loss at `alpha_rad` against α = 0 is
/// `target_loss_rad_per_s`, by bisection to |Δμ| < `tolerance` (see the module doc). A μ at
/// which the coupling slips counts as too large. If the loss jumps past the target (slip onset)
/// the result's `loss_rad_per_s` is far from the target, or `at_alpha` has slipped: check both.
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
    // the loss at μ, or +∞ when the coupling slips (more friction than the coupling can carry)
    let loss = |mu: f64| -> Result<f64, Error> {
        let s = steady_state(&with_mu(mu)?, law, alpha_rad, voltage_v, reference)?;
        Ok(if s.slipped() {
            f64::INFINITY
        } else {
            reference - s.motor_speed_rad_per_s
        })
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
    let at_alpha = steady_state(&with_mu(mu)?, law, alpha_rad, voltage_v, reference)?;
    Ok(BushingIdentification {
        friction_coefficient: mu,
        reference_speed_rad_per_s: reference,
        loss_rad_per_s: reference - at_alpha.motor_speed_rad_per_s,
        loss_without_load_friction_rad_per_s: loss0,
        at_alpha,
        runs,
    })
}
