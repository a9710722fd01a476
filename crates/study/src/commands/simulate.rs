//! `studies simulate`: one scenario on one design, as a uniformly sampled time series.

use crate::model::models::{build_coupling, CouplingKind, DynamicKind, DynamicOptions};
use crate::Error;
use rmct_core::scenario::{AlphaProfile, InitialState, VoltageProfile};
use rmct_core::units::deg_to_rad;
use rmct_core::{Design, Scenario, TimeSeries};

/// What `studies simulate` was asked, in file/CLI units (degrees named so).
#[derive(Debug, Clone, PartialEq)]
pub struct SimulateRequest {
    /// Dynamic model.
    pub model: DynamicKind,
    /// Coupling law.
    pub coupling: CouplingKind,
    /// Motor voltage, a step at t = 0 from rest [V] (default 6.44, Fig. 10).
    pub voltage_v: f64,
    /// Constant α, or the start of a servo move [°] (default 0).
    pub alpha_deg: f64,
    /// End of a servo move [°]; `None` keeps α constant.
    pub alpha_to_deg: Option<f64>,
    /// Start time of the servo move [s] (default 1).
    pub alpha_move_at_s: f64,
    /// Simulated time [s] (default 3).
    pub duration_s: f64,
    /// Integrator / physics step [s] (`None`: the model's default).
    pub dt_s: Option<f64>,
    /// Output sampling interval [s] (default 1e-3).
    pub sample_interval_s: f64,
    /// Constant load torque on the propeller [N·m] (default 0).
    pub load_torque_nm: f64,
    /// Rigid model: bushing radial-load friction (default on).
    pub bushing_load_friction: bool,
    /// Reduced model: the journal bushing's quasi-static friction (default off).
    pub reduced_bushing_friction: bool,
}

impl Default for SimulateRequest {
    fn default() -> Self {
        Self {
            model: DynamicKind::Reduced,
            coupling: CouplingKind::FemFit,
            voltage_v: 6.44,
            alpha_deg: 0.0,
            alpha_to_deg: None,
            alpha_move_at_s: 1.0,
            duration_s: 3.0,
            dt_s: None,
            sample_interval_s: 1e-3,
            load_torque_nm: 0.0,
            bushing_load_friction: true,
            reduced_bushing_friction: false,
        }
    }
}

impl SimulateRequest {
    /// The scenario (SI), validated: |α| < 90°, positive duration, sampling and step.
    pub fn scenario(&self, design: &Design) -> Result<Scenario, Error> {
        let alpha = match self.alpha_to_deg {
            None => AlphaProfile::Constant {
                alpha_rad: deg_to_rad(self.alpha_deg),
            },
            Some(to) => AlphaProfile::servo_move(
                deg_to_rad(self.alpha_deg),
                deg_to_rad(to),
                self.alpha_move_at_s,
                &design.servo,
            ),
        };
        if let Some(to) = self.alpha_to_deg {
            if !(to.is_finite() && to.abs() < 90.0) {
                return Err(Error::argument(
                    "--alpha-to-deg",
                    format!("|alpha| must be below 90 deg, got {to}"),
                ));
            }
            if !(self.alpha_move_at_s.is_finite() && self.alpha_move_at_s >= 0.0) {
                return Err(Error::argument(
                    "--alpha-move-at",
                    format!("must be a finite time >= 0 s, got {}", self.alpha_move_at_s),
                ));
            }
        }
        if let Some(dt) = self.dt_s {
            if !(dt.is_finite() && dt > 0.0) {
                return Err(Error::argument(
                    "--dt",
                    format!("must be a finite number > 0, got {dt}"),
                ));
            }
        }
        let scenario = Scenario {
            voltage: VoltageProfile::Constant(self.voltage_v),
            alpha,
            duration_s: self.duration_s,
            sample_interval_s: self.sample_interval_s,
            load_torque_nm: self.load_torque_nm,
            initial: InitialState::default(),
        };
        scenario.validate().map_err(|e| {
            let key = match e.kind() {
                rmct_core::ErrorKind::Invalid { key, .. } => match key.as_str() {
                    "duration_s" => "--duration".to_string(),
                    "sample_interval_s" => "--sample-interval".to_string(),
                    "alpha_deg" => "--alpha-deg".to_string(),
                    "voltage_v" => "--voltage".to_string(),
                    "load_torque_nm" => "--load-nm".to_string(),
                    k => k.to_string(),
                },
                _ => "scenario".to_string(),
            };
            let message = match e.kind() {
                rmct_core::ErrorKind::Invalid { message, .. } => message.clone(),
                _ => e.to_string(),
            };
            Error::argument(&key, message)
        })?;
        crate::model::drive_bounds::check_scenario(design, &scenario, "--voltage", "--load-nm")?;
        Ok(scenario)
    }
}

/// Runs the request on a loaded design (its `[propeller.hydro]` load included, a table read
/// relative to the file), and checks the run for a loss of synchronism.
pub fn simulate_loaded(
    loaded: &crate::spec::design_file::LoadedDesign,
    request: &SimulateRequest,
) -> Result<crate::model::models::DynamicRun, Error> {
    simulate_at(&loaded.design, Some(&loaded.path), request, &mut |_| {})
}

/// [`simulate_loaded`], handing the samples to `on_block` in time order as they are computed
/// ([`crate::model::models::run_dynamic_observed`]): `studies simulate` formats its CSV with a
/// [`crate::commands::csv_out::CsvStream`] while the model integrates.
pub fn simulate_loaded_observed(
    loaded: &crate::spec::design_file::LoadedDesign,
    request: &SimulateRequest,
    on_block: &mut (dyn FnMut(&[rmct_core::Sample]) + Send),
) -> Result<crate::model::models::DynamicRun, Error> {
    simulate_at(&loaded.design, Some(&loaded.path), request, on_block)
}

/// Runs the request on `design` (a `[propeller.hydro]` table, if any, relative to the working
/// directory).
pub fn simulate(design: &Design, request: &SimulateRequest) -> Result<TimeSeries, Error> {
    simulate_at(design, None, request, &mut |_| {}).map(|r| r.series)
}

/// [`simulate`], handing the samples to `on_block` in time order as they are computed (as
/// [`simulate_loaded_observed`]).
pub fn simulate_observed(
    design: &Design,
    request: &SimulateRequest,
    on_block: &mut (dyn FnMut(&[rmct_core::Sample]) + Send),
) -> Result<TimeSeries, Error> {
    simulate_at(design, None, request, on_block).map(|r| r.series)
}

fn simulate_at(
    design: &Design,
    path: Option<&std::path::Path>,
    request: &SimulateRequest,
    on_block: &mut (dyn FnMut(&[rmct_core::Sample]) + Send),
) -> Result<crate::model::models::DynamicRun, Error> {
    let scenario = request.scenario(design)?;
    let coupling = build_coupling(design, request.coupling)?;
    let flag = match request.alpha_to_deg {
        Some(_) => "--alpha-deg/--alpha-to-deg",
        None => "--alpha-deg",
    };
    crate::model::models::check_alpha_range(
        coupling.as_ref(),
        scenario.alpha.max_abs_alpha_rad(),
        flag,
    )?;
    let options = DynamicOptions {
        dt_s: request.dt_s,
        bushing_load_friction: Some(request.bushing_load_friction),
        reduced_bushing_friction: request.reduced_bushing_friction,
        ..Default::default()
    };
    let load = crate::model::hydro::propeller_load(design, path)?;
    crate::model::models::run_dynamic_observed(
        design,
        request.model,
        coupling.as_ref(),
        &scenario,
        &options,
        load,
        on_block,
    )
}
