//! Evaluating one design point: design → coupling → static metrics → optional dynamic metrics.

use crate::error::Error;
use crate::model::dynamic::speed_metrics;
use crate::model::fidelity::{row_level, static_metrics_at, MeshLaw};
use crate::model::metrics::{natural_freq_hz, Metric};
use crate::model::models::{
    build_coupling_for_alpha, build_coupling_static, run_dynamic_with, CouplingKind, DynamicOptions,
};
use crate::spec::study::{DesignPoint, PointInputs, Study};
use rmct_core::scenario::Scenario;
use rmct_core::units::deg_to_rad;
use rmct_core::{CouplingLaw, Design};
use std::collections::BTreeMap;

/// The result of one design point: one row of `results.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct PointResult {
    /// Design-point index.
    pub point: usize,
    /// Parameter values, aligned with [`Study::columns`].
    pub values: Vec<toml::Value>,
    /// Metric values, aligned with [`Study::metrics`] (`None`: not defined for this point).
    pub metrics: Vec<Option<f64>>,
    /// Why the point failed (then every metric is `None`).
    pub error: Option<String>,
    /// A remark on how the row was computed (`results.jsonl` only): the static metrics at the
    /// mesh level for a design the fast network cannot represent ([`row_level`]).
    pub note: Option<String>,
}

/// Evaluates design point `p` of `study`. Never panics on a bad design: errors (and panics of
/// a model) become the row's `error`.
pub fn evaluate(study: &Study, p: &DesignPoint) -> PointResult {
    let inputs = study.point_inputs(p);
    let outcome =
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| metrics_of(study, &inputs)));
    let mut note = None;
    let (metrics, error) = match outcome {
        Ok(Ok((m, n))) => {
            note = n;
            (
                study
                    .metrics
                    .iter()
                    .map(|k| m.get(k).copied().flatten())
                    .collect(),
                None,
            )
        }
        Ok(Err(e)) => (vec![None; study.metrics.len()], Some(one_line(&e.report()))),
        Err(panic) => {
            let msg = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            (
                vec![None; study.metrics.len()],
                Some(one_line(&format!("model panicked: {msg}"))),
            )
        }
    };
    PointResult {
        point: p.index,
        values: p.values.clone(),
        metrics,
        error,
        note,
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// A row's metric values by metric (`None`: not defined for this point).
pub type RowMetrics = BTreeMap<Metric, Option<f64>>;

/// Computes the requested metrics for one point, and the row's note.
pub fn metrics_of(study: &Study, inp: &PointInputs) -> Result<(RowMetrics, Option<String>), Error> {
    let mut design = Design::from_toml_str_with(&study.base_source, &inp.overrides)
        .map_err(Error::InvalidDesign)?;
    crate::model::table_file::resolve_table_path(&mut design, &study.base_design_path);
    let max_alpha = crate::spec::study::MAX_ALPHA_DEG;
    if !inp.alpha_deg.is_finite() || inp.alpha_deg.abs() > max_alpha {
        return Err(Error::argument(
            "operating.alpha_deg",
            format!(
                "|alpha| must be at most {max_alpha} deg (twice the paper's reconfiguration range of 30 deg), got {}",
                inp.alpha_deg
            ),
        ));
    }
    let alpha = deg_to_rad(inp.alpha_deg);
    let want = |m: Metric| study.metrics.contains(&m);
    let dynamic_slips = want(Metric::Slips) && inp.dynamic.model().is_some();
    let needs_dynamic = study.metrics.iter().any(|m| m.is_dynamic()) || dynamic_slips;
    // the level of the static metrics: the study's, or the mesh level for a design the fast
    // network cannot represent (then the mesh level is the row's coupling law)
    let level = row_level(
        study.models.fidelity,
        inp.coupling,
        &design,
        study.models.mesh,
    );
    let mesh_only = level.note.is_some();
    // a row without a dynamic run evaluates the coupling at ±α only: one α slice suffices
    let coupling: std::sync::Arc<dyn CouplingLaw> = if mesh_only {
        if needs_dynamic {
            return Err(Error::Unavailable(format!(
                "{}; the dynamic models need the fast network's torque map",
                level.note.unwrap_or_default()
            )));
        }
        std::sync::Arc::new(MeshLaw::new(&design, study.models.mesh)?)
    } else if needs_dynamic {
        build_coupling_for_alpha(&design, inp.coupling, alpha)?
    } else {
        build_coupling_static(&design, inp.coupling, alpha)?
    };
    crate::model::models::check_alpha_range(coupling.as_ref(), alpha, "operating.alpha_deg")?;
    let mut out = BTreeMap::new();
    let needs_static = [
        Metric::StiffnessNmPerRad,
        Metric::SlipTorqueNm,
        Metric::PulloutTwistDeg,
        Metric::TorqueRipplePct,
        Metric::NaturalFreqHz,
        Metric::TorqueDensityNmPerKg,
    ]
    .into_iter()
    .any(want);
    let hydro_wanted = study.metrics.iter().any(|m| m.is_hydro());
    let mut pull_out_nm = None;
    if needs_static || hydro_wanted {
        // the map only finds the peaks; stiffness and pull-out come from the network
        let refine = inp.coupling == CouplingKind::Reluctance && !needs_dynamic;
        let s = static_metrics_at(
            level.fidelity,
            &design,
            coupling.as_ref(),
            refine,
            alpha,
            &study.static_options,
            study.models.mesh,
        )
        .map_err(|e| match e {
            Error::Unphysical { reason, .. } => Error::Unphysical {
                alpha_deg: inp.alpha_deg,
                reason,
            },
            e => e,
        })?;
        pull_out_nm = Some(s.slip_torque_nm);
        out.insert(Metric::StiffnessNmPerRad, Some(s.stiffness_nm_per_rad));
        out.insert(Metric::SlipTorqueNm, Some(s.slip_torque_nm));
        out.insert(Metric::PulloutTwistDeg, Some(s.pullout_twist_deg));
        out.insert(Metric::TorqueRipplePct, Some(s.torque_ripple_pct));
        out.insert(
            Metric::NaturalFreqHz,
            natural_freq_hz(
                s.stiffness_nm_per_rad,
                design.propeller.inertia_z_kg_m2.value,
            ),
        );
    }
    if study.metrics.iter().any(|m| m.is_mass()) {
        out.extend(crate::model::mass::mass_metrics(
            &design,
            &study.mass_keys,
            pull_out_nm,
        )?);
    }
    // the mesh level reports no flux density per part: a mesh-only row has no health metrics
    if (want(Metric::MagnetMinBT) || want(Metric::SteelMaxBT)) && !mesh_only {
        let h = crate::model::health::magnet_health(&design, inp.coupling, alpha)?;
        out.insert(Metric::MagnetMinBT, h.map(|h| h.magnet_min_b_t));
        out.insert(Metric::SteelMaxBT, h.map(|h| h.steel_max_b_t));
    }
    let load = crate::model::hydro::propeller_load(&design, Some(&study.base_design_path))?;
    let mut run_slipped: Option<bool> = None;
    if needs_dynamic {
        let kind = inp.dynamic.model().ok_or_else(|| {
            Error::Unavailable(
                "dynamic metrics need models.dynamic = \"reduced\" or \"rigid\"".into(),
            )
        })?;
        let simulate = |sc: &Scenario| -> Result<crate::model::models::DynamicRun, Error> {
            sc.validate().map_err(Error::Scenario)?;
            run_dynamic_with(
                &design,
                kind,
                coupling.as_ref() as &dyn CouplingLaw,
                sc,
                &DynamicOptions::default(),
                load.clone(),
            )
        };
        let speed_run =
            |alpha_rad: f64| -> Result<(crate::model::dynamic::SpeedMetrics, bool), Error> {
                let mut sc = Scenario::step(inp.voltage_v, alpha_rad, study.operating.duration_s);
                sc.load_torque_nm = inp.load_torque_nm;
                let r = simulate(&sc)?;
                let m = speed_metrics(&r.series, study.operating.window_s).ok_or(
                    Error::EmptyWindow {
                        window_s: study.operating.window_s,
                    },
                )?;
                Ok((m, r.slip.is_some()))
            };
        let speed_wanted = [
            Metric::SpeedRpm,
            Metric::SpeedRippleRpm,
            Metric::SpeedLossRpm,
        ]
        .into_iter()
        .any(want);
        if speed_wanted || dynamic_slips {
            let (m, slipped) = speed_run(alpha)?;
            run_slipped = Some(slipped);
            out.insert(Metric::SpeedRpm, Some(m.speed_rpm));
            out.insert(Metric::SpeedRippleRpm, Some(m.speed_ripple_rpm));
            if want(Metric::SpeedLossRpm) {
                let loss = if alpha == 0.0 {
                    0.0
                } else {
                    speed_run(0.0)?.0.speed_rpm - m.speed_rpm
                };
                out.insert(Metric::SpeedLossRpm, Some(loss));
            }
        }
        if study.metrics.iter().any(|m| m.is_servo()) {
            let sc = crate::model::servo::move_scenario(
                &design,
                inp.voltage_v,
                alpha,
                inp.load_torque_nm,
            );
            let r = simulate(&sc)?;
            let m = crate::model::servo::servo_metrics(&r.series, design.servo.max_torque_nm.value)
                .ok_or_else(|| Error::Unavailable("servo move run returned no samples".into()))?;
            out.insert(Metric::ServoTorquePeakNm, Some(m.servo_torque_peak_nm));
            out.insert(
                Metric::ServoHoldingTorqueNm,
                Some(m.servo_holding_torque_nm),
            );
            out.insert(Metric::ServoMargin, m.servo_margin);
        }
    }
    if hydro_wanted {
        let h = crate::model::hydro::hydro_metrics(
            &design,
            load.as_deref(),
            coupling.as_ref(),
            alpha,
            inp.voltage_v,
            inp.load_torque_nm,
            pull_out_nm.unwrap_or(f64::NAN),
        );
        out.insert(Metric::SlipMargin, h.slip_margin);
        out.insert(
            Metric::Slips,
            match run_slipped {
                Some(s) => Some(s as u8 as f64),
                None => h.slip_margin.map(|m| (m < 1.0) as u8 as f64),
            },
        );
        out.insert(Metric::MaxSpeedBeforeSlipRpm, h.max_speed_before_slip_rpm);
        out.insert(Metric::ThrustN, h.thrust_n);
        out.insert(Metric::ThrustAxialN, h.thrust_axial_n);
        out.insert(Metric::ThrustLateralN, h.thrust_lateral_n);
        out.insert(Metric::HydroTorqueNm, h.hydro_torque_nm);
    }
    Ok((out, level.note))
}
