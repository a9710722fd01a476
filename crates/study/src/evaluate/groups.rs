//! The metric groups: one function a [`Group`] of the metric table
//! ([`crate::model::metrics::METRICS`]), each computing its metrics from a [`PointContext`] into
//! the row's values. A group may use what another built (the static metrics, the voltage-step
//! run's slip), always through the context.

use super::context::PointContext;
use crate::error::{Error, Unavailable};
use crate::model::dynamic::speed_metrics;
use crate::model::metrics::{natural_freq_hz, Group, Metric};
use crate::model::models::{run_dynamic_with, DynamicKind, DynamicRun};
use rmct_core::Scenario;
use std::collections::BTreeMap;

/// A row's metric values so far (`None`: not defined for this point).
pub type Values = BTreeMap<Metric, Option<f64>>;

/// [`Group::Statics`]: stiffness, slip torque, pull-out twist, ripple, natural frequency.
pub fn statics(ctx: &PointContext, out: &mut Values) -> Result<(), Error> {
    let s = ctx.statics()?;
    out.insert(Metric::StiffnessNmPerRad, Some(s.stiffness_nm_per_rad));
    out.insert(Metric::SlipTorqueNm, Some(s.slip_torque_nm));
    out.insert(Metric::PulloutTwistDeg, Some(s.pullout_twist_deg));
    out.insert(Metric::TorqueRipplePct, Some(s.torque_ripple_pct));
    out.insert(
        Metric::NaturalFreqHz,
        natural_freq_hz(
            s.stiffness_nm_per_rad,
            ctx.design().propeller.inertia_z_kg_m2.value,
        ),
    );
    Ok(())
}

/// [`Group::Mass`]: masses, envelope, torque density (with the static slip torque), cost.
pub fn mass(ctx: &PointContext, out: &mut Values) -> Result<(), Error> {
    let slip_torque_nm = if ctx.needs_statics() {
        Some(ctx.statics()?.slip_torque_nm)
    } else {
        None
    };
    out.extend(crate::model::mass::mass_metrics(
        ctx.design(),
        &ctx.study().mass_keys,
        slip_torque_nm,
    )?);
    Ok(())
}

/// [`Group::Health`]: magnet and steel flux densities on the reluctance network (empty for the
/// other laws, and for a row evaluated at the mesh level only, which reports no flux density
/// per part).
pub fn health(ctx: &PointContext, out: &mut Values) -> Result<(), Error> {
    let h = match ctx.inputs().coupling {
        crate::model::models::CouplingKind::Reluctance if !ctx.mesh_only() => Some(
            crate::model::health::magnet_health_of(ctx.network()?.network(), ctx.alpha_rad())?,
        ),
        _ => None,
    };
    out.insert(Metric::MagnetMinBT, h.map(|h| h.magnet_min_b_t));
    out.insert(Metric::SteelMaxBT, h.map(|h| h.steel_max_b_t));
    Ok(())
}

/// One dynamic run of the row's design, coupling and load.
fn simulate(ctx: &PointContext, kind: DynamicKind, sc: &Scenario) -> Result<DynamicRun, Error> {
    sc.validate().map_err(Error::Scenario)?;
    run_dynamic_with(
        ctx.design(),
        kind,
        ctx.coupling()?,
        sc,
        &ctx.dynamic_options(),
        ctx.load()?,
    )
}

/// [`Group::Dynamic`]: speed, speed ripple and speed loss of voltage steps (and the step's
/// slip, for `slips`).
pub fn dynamic(ctx: &PointContext, kind: DynamicKind, out: &mut Values) -> Result<(), Error> {
    let study = ctx.study();
    let inp = ctx.inputs();
    let speed_run = |alpha_rad: f64| -> Result<(crate::model::dynamic::SpeedMetrics, bool), Error> {
        let mut sc = Scenario::step(inp.voltage_v, alpha_rad, study.operating.duration_s);
        sc.load_torque_nm = inp.load_torque_nm;
        let r = simulate(ctx, kind, &sc)?;
        let m = speed_metrics(&r.series, study.operating.window_s).ok_or(Error::EmptyWindow {
            window_s: study.operating.window_s,
        })?;
        Ok((m, r.slip.is_some()))
    };
    let dynamic_slips = ctx.wants(Metric::Slips);
    if ctx.wants_group(Group::Dynamic) || dynamic_slips {
        let alpha = ctx.alpha_rad();
        let (m, slipped) = speed_run(alpha)?;
        ctx.set_run_slipped(slipped);
        out.insert(Metric::SpeedRpm, Some(m.speed_rpm));
        out.insert(Metric::SpeedRippleRpm, Some(m.speed_ripple_rpm));
        if ctx.wants(Metric::SpeedLossRpm) {
            let loss = if alpha == 0.0 {
                0.0
            } else {
                speed_run(0.0)?.0.speed_rpm - m.speed_rpm
            };
            out.insert(Metric::SpeedLossRpm, Some(loss));
        }
    }
    Ok(())
}

/// [`Group::Servo`]: peak and holding servo torque and margin of the α move 0 → α.
pub fn servo(ctx: &PointContext, kind: DynamicKind, out: &mut Values) -> Result<(), Error> {
    let inp = ctx.inputs();
    let design = ctx.design();
    let sc = crate::model::servo::move_scenario(
        design,
        inp.voltage_v,
        ctx.alpha_rad(),
        inp.load_torque_nm,
    );
    let r = simulate(ctx, kind, &sc)?;
    let m = crate::model::servo::servo_metrics(&r.series, design.servo.max_torque_nm.value)
        .ok_or(Error::Unavailable(Unavailable::NoServoSamples))?;
    out.insert(Metric::ServoTorquePeakNm, Some(m.servo_torque_peak_nm));
    out.insert(
        Metric::ServoHoldingTorqueNm,
        Some(m.servo_holding_torque_nm),
    );
    out.insert(Metric::ServoMargin, m.servo_margin);
    Ok(())
}

/// [`Group::Hydro`]: slip margin, slips, speed before slip, thrust vector and hydro torque at
/// the closed-form steady state (`slips` from the voltage-step run when there is one).
pub fn hydro(ctx: &PointContext, out: &mut Values) -> Result<(), Error> {
    let inp = ctx.inputs();
    let load = ctx.load()?;
    let h = crate::model::hydro::hydro_metrics(
        ctx.design(),
        load.as_deref(),
        ctx.coupling()?,
        ctx.alpha_rad(),
        inp.voltage_v,
        inp.load_torque_nm,
        ctx.statics()?.slip_torque_nm,
    );
    out.insert(Metric::SlipMargin, h.slip_margin);
    out.insert(
        Metric::Slips,
        match ctx.run_slipped() {
            Some(s) => Some(s as u8 as f64),
            None => h.slip_margin.map(|m| (m < 1.0) as u8 as f64),
        },
    );
    out.insert(Metric::MaxSpeedBeforeSlipRpm, h.max_speed_before_slip_rpm);
    out.insert(Metric::ThrustN, h.thrust_n);
    out.insert(Metric::ThrustAxialN, h.thrust_axial_n);
    out.insert(Metric::ThrustLateralN, h.thrust_lateral_n);
    out.insert(Metric::HydroTorqueNm, h.hydro_torque_nm);
    Ok(())
}
