//! Thrust reversal: the RMCT tilting from +α to −α against a fixed thruster reversing its motor
//! voltage from +U to −U, with the same drive and propeller (docs/models.md, "Thrust reversal").
//!
//! The thruster is held still in the water (V_a = 0; the vehicle's motion is not modelled), so
//! a manoeuvre is a scenario of the dynamic models followed by its metrics:
//! - **tilt** (the RMCT): from rest at +α and +U, settle for `settle_s`, then the servo moves α
//!   to −α at its speed and acceleration limits; the motor keeps +U. The reversed force is the
//!   lateral one, T·sin α (`thrust_lateral_n`).
//! - **reverse** (a fixed thruster): at α = 0, +U for `settle_s`, then −U; the reversed force is
//!   the axial one, T (`thrust_axial_n`).
//!
//! Metrics (from the manoeuvre's start, t = 0 at `settle_s`):
//! - `reversal_time_s`: the first time the force reaches 90 % of its final (reversed) value,
//!   F(t) = 0.9·F_end, F_end the mean over the run's last 0.1 s;
//! - `peak_servo_torque_nm`: max |τ_s|;
//! - `slips`: a loss of synchronism anywhere in the run; `min_slip_margin`: the least ratio of
//!   the coupling's slip torque at α(t) to the torque it transmits, |T_h(t)|, during the
//!   manoeuvre;
//! - `peak_current_a`: max |I_m|;
//! - `energy_to_reversal_j`: ∫ U·I_m dt from the start to the reversal time (trapezoids).

use crate::model::metrics::{static_metrics, StaticOptions};
use crate::model::models::{run_dynamic_with, DynamicKind, DynamicOptions};
use crate::Error;
use rmct_core::scenario::{AlphaProfile, VoltageProfile};
use rmct_core::{CouplingLaw, Design, PropellerLoad, Sample, Scenario, TimeSeries};
use std::sync::Arc;

/// The two ways to reverse the thrust.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ManoeuvreKind {
    /// The RMCT: α from +α to −α at the servo's limits, constant voltage.
    Tilt,
    /// A fixed thruster: α = 0, voltage from +U to −U.
    Reverse,
}

impl ManoeuvreKind {
    /// The reversed force component of a sample: lateral for the tilt, axial for the reversal
    /// [N].
    pub fn reversed_force_n(self, s: &Sample) -> f64 {
        match self {
            ManoeuvreKind::Tilt => s.thrust_lateral_n,
            ManoeuvreKind::Reverse => s.thrust_axial_n,
        }
    }

    /// The name in the output.
    pub fn as_str(self) -> &'static str {
        match self {
            ManoeuvreKind::Tilt => "tilt",
            ManoeuvreKind::Reverse => "reverse",
        }
    }
}

/// One manoeuvre, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Manoeuvre {
    /// Tilt or reverse.
    pub kind: ManoeuvreKind,
    /// Motor voltage U [V] (> 0).
    pub voltage_v: f64,
    /// Tilt amplitude α (the swing is +α → −α) [rad].
    pub alpha_rad: f64,
    /// Time from rest to the manoeuvre's start [s].
    pub settle_s: f64,
    /// Time simulated after the start [s].
    pub duration_s: f64,
    /// Output sampling interval [s].
    pub sample_interval_s: f64,
}

/// The metrics of one manoeuvre (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ManoeuvreMetrics {
    /// Reversed-force component just before the start [N].
    pub force_before_n: f64,
    /// Reversed-force component at the end [N].
    pub force_after_n: f64,
    /// Time to 90 % of the reversed force [s] (NaN if never reached).
    pub reversal_time_s: f64,
    /// Peak |servo torque| after the start [N·m].
    pub peak_servo_torque_nm: f64,
    /// The coupling lost synchronism.
    pub slips: bool,
    /// Least slip torque over transmitted torque after the start [-].
    pub min_slip_margin: f64,
    /// Peak |motor current| after the start [A].
    pub peak_current_a: f64,
    /// Electrical energy from the start to the reversal time [J].
    pub energy_to_reversal_j: f64,
}

impl Manoeuvre {
    /// The scenario: from rest, the manoeuvre at `settle_s`.
    pub fn scenario(&self, design: &Design) -> Scenario {
        let (alpha, voltage) = match self.kind {
            ManoeuvreKind::Tilt => (
                AlphaProfile::servo_move(
                    self.alpha_rad,
                    -self.alpha_rad,
                    self.settle_s,
                    &design.servo,
                ),
                VoltageProfile::Constant(self.voltage_v),
            ),
            ManoeuvreKind::Reverse => (
                AlphaProfile::Constant { alpha_rad: 0.0 },
                VoltageProfile::Step {
                    before_v: self.voltage_v,
                    after_v: -self.voltage_v,
                    at_s: self.settle_s,
                },
            ),
        };
        let mut s = Scenario::step(self.voltage_v, 0.0, self.settle_s + self.duration_s);
        s.alpha = alpha;
        s.voltage = voltage;
        s.sample_interval_s = self.sample_interval_s;
        s
    }

    /// The reversed force component of a sample [N] ([`ManoeuvreKind::reversed_force_n`]).
    pub fn force_n(&self, s: &Sample) -> f64 {
        self.kind.reversed_force_n(s)
    }
}

/// Runs `m` on `design` with the coupling `law` and the propeller `load` on the dynamic model
/// `model`; returns the metrics and the time series from 0.1 s before the start, its time
/// counted from the start.
pub fn run_manoeuvre(
    design: &Design,
    law: &dyn CouplingLaw,
    load: Option<Arc<dyn PropellerLoad>>,
    model: DynamicKind,
    m: &Manoeuvre,
) -> Result<(ManoeuvreMetrics, TimeSeries), Error> {
    let scenario = m.scenario(design);
    let options = DynamicOptions {
        reduced_bushing_friction: design.bushing.journal().is_some(),
        ..DynamicOptions::default()
    };
    let run = run_dynamic_with(design, model, law, &scenario, &options, load)?;
    let series = TimeSeries {
        samples: run
            .series
            .samples
            .iter()
            .filter(|s| s.t_s >= m.settle_s - 0.1 - 1e-9)
            .map(|s| Sample {
                t_s: s.t_s - m.settle_s,
                ..*s
            })
            .collect(),
    };
    let metrics = metrics_of(m, law, &series, &scenario, run.slip.is_some())?;
    Ok((metrics, series))
}

fn metrics_of(
    m: &Manoeuvre,
    law: &dyn CouplingLaw,
    ts: &TimeSeries,
    scenario: &Scenario,
    slips: bool,
) -> Result<ManoeuvreMetrics, Error> {
    let after: Vec<&Sample> = ts.samples.iter().filter(|s| s.t_s >= 0.0).collect();
    let end = ts.samples.last().map_or(0.0, |s| s.t_s);
    if after.len() < 3 || end < 0.2 {
        return Err(Error::EmptyWindow { window_s: end });
    }
    let mean = |t0: f64, t1: f64| {
        let v: Vec<f64> = ts
            .samples
            .iter()
            .filter(|s| s.t_s >= t0 && s.t_s <= t1)
            .map(|s| m.force_n(s))
            .collect();
        v.iter().sum::<f64>() / v.len().max(1) as f64
    };
    let force_before_n = mean(-0.05, 0.0);
    let force_after_n = mean(end - 0.1, end);
    let target = 0.9 * force_after_n;
    let reached = |f: f64| {
        if force_after_n < 0.0 {
            f <= target
        } else {
            f >= target
        }
    };
    let reversal_time_s = after
        .iter()
        .find(|s| reached(m.force_n(s)))
        .map_or(f64::NAN, |s| s.t_s);
    let slip_torque = slip_torque_table(law, m.alpha_rad);
    let min_slip_margin = after
        .iter()
        .filter(|s| s.propeller_coupling_torque_nm.abs() > 1e-9)
        .map(|s| slip_torque(s.alpha_rad) / s.propeller_coupling_torque_nm.abs())
        .fold(f64::INFINITY, f64::min);
    let peak = |f: &dyn Fn(&Sample) -> f64| after.iter().map(|s| f(s).abs()).fold(0.0, f64::max);
    let mut energy_to_reversal_j = 0.0;
    for w in after.windows(2) {
        if !reversal_time_s.is_finite() || w[1].t_s > reversal_time_s + 1e-12 {
            break;
        }
        let p = |s: &Sample| scenario.voltage.at(s.t_s + m.settle_s) * s.current_a;
        energy_to_reversal_j += 0.5 * (p(w[0]) + p(w[1])) * (w[1].t_s - w[0].t_s);
    }
    Ok(ManoeuvreMetrics {
        force_before_n,
        force_after_n,
        reversal_time_s,
        peak_servo_torque_nm: peak(&|s| s.servo_torque_nm),
        slips,
        min_slip_margin,
        peak_current_a: peak(&|s| s.current_a),
        energy_to_reversal_j,
    })
}

/// The coupling's slip torque as a function of α, from its static metrics at |α| = 0, α/3,
/// 2α/3, α, interpolated linearly in |α| (the coupling is symmetric in α).
fn slip_torque_table(law: &dyn CouplingLaw, alpha_rad: f64) -> impl Fn(f64) -> f64 {
    let a = alpha_rad.abs();
    let nodes: Vec<(f64, f64)> = (0..4)
        .map(|k| {
            let ak = a * k as f64 / 3.0;
            let s = static_metrics(law, ak, &StaticOptions::default());
            (ak, s.slip_torque_nm.abs())
        })
        .collect();
    move |alpha: f64| {
        let x = alpha.abs();
        if a == 0.0 || x <= 0.0 {
            return nodes[0].1;
        }
        let seg = nodes
            .windows(2)
            .find(|w| x <= w[1].0)
            .unwrap_or(&nodes[2..4]);
        let f = (x - seg[0].0) / (seg[1].0 - seg[0].0);
        seg[0].1 + f * (seg[1].1 - seg[0].1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scenarios_start_the_manoeuvre_after_the_settling_time() {
        let d =
            Design::from_toml_str(include_str!("../../../../geometry/chocron2014.toml")).unwrap();
        let m = Manoeuvre {
            kind: ManoeuvreKind::Reverse,
            voltage_v: 6.44,
            alpha_rad: 0.5,
            settle_s: 1.0,
            duration_s: 0.5,
            sample_interval_s: 1e-3,
        };
        let s = m.scenario(&d);
        assert_eq!(s.voltage.at(0.99), 6.44);
        assert_eq!(s.voltage.at(1.01), -6.44);
        assert_eq!(s.alpha.at(1.2).alpha_rad, 0.0);
        let t = Manoeuvre {
            kind: ManoeuvreKind::Tilt,
            ..m
        }
        .scenario(&d);
        assert_eq!(t.voltage.at(1.2), 6.44);
        assert_eq!(t.alpha.at(0.5).alpha_rad, 0.5);
        assert!((t.alpha.at(1.5).alpha_rad + 0.5).abs() < 1e-12);
    }
}
