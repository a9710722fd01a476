//! Building the coupling law and running the dynamic model a command or a study asks for.

use crate::error::{Error, Unavailable};
use crate::model::data_files::DataFiles;
use crate::model::metrics::LawStatics;
use rmct_core::slip::SlipEvent;
use rmct_core::DynamicModel;
use rmct_core::{
    AngleState, CouplingLaw, Design, Named, PropellerLoad, Scenario, Simulator, TimeSeries,
};
use std::str::FromStr;
use std::sync::Arc;

pub use rmct_magnet::MeshResolution;

/// Which coupling-torque model to use (defined in rmct-core, whose laws return its names).
pub use rmct_core::CouplingKind;

/// Which dynamic model to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DynamicKind {
    /// The paper's reduced state-space model, eq. 14 (`reduced`).
    Reduced,
    /// The Rapier rigid-body model (`rigid`).
    Rigid,
}

impl Named for DynamicKind {
    const ALL: &'static [Self] = &[DynamicKind::Reduced, DynamicKind::Rigid];
}

impl DynamicKind {
    /// Name as written in files and on the command line ([`Named::name`]).
    pub fn as_str(&self) -> &'static str {
        self.name()
    }
}

impl std::fmt::Display for DynamicKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for DynamicKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::from_name(s)
            .ok_or_else(|| format!("unknown model `{s}` (expected {})", Self::expected()))
    }
}

/// Numerical options of a dynamic run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DynamicOptions {
    /// Fixed step [s]: RK4 step of the reduced model (adaptive DOP853 when `None`),
    /// time step of the rigid-body model (its default when `None`).
    pub dt_s: Option<f64>,
    /// Rigid-body model: bushing radial-load friction on (default) or off.
    pub bushing_load_friction: Option<bool>,
    /// Reduced model: the journal bushing's quasi-static friction (`ReducedModel::with_bushing`)
    /// when the design has a journal (default off: the paper's model has no bushing load).
    pub reduced_bushing_friction: bool,
    /// The static metrics behind the run's slip check and slip margin (the law's pull-out
    /// torque and twist): a study's `[metrics]` sampling, and those it already computed.
    pub statics: LawStatics,
}

/// The coupling law of `design` for `kind` (a table law's file read now).
pub fn build_coupling(design: &Design, kind: CouplingKind) -> Result<Arc<dyn CouplingLaw>, Error> {
    build_coupling_with(design, kind, &DataFiles::default())
}

/// [`build_coupling`], a table law's file taken from `data` (read once per study).
pub fn build_coupling_with(
    design: &Design,
    kind: CouplingKind,
    data: &DataFiles,
) -> Result<Arc<dyn CouplingLaw>, Error> {
    match kind {
        CouplingKind::FemFit => Ok(Arc::new(design.fem_fit_law())),
        CouplingKind::Reluctance => match rmct_magnet::reluctance_coupling(design) {
            Ok(map) => Ok(Arc::new(map)),
            Err(rmct_magnet::Error::NoMagnetics) => Err(no_magnetics(design)),
            Err(e) => Err(Error::Magnet(e)),
        },
        CouplingKind::Table => Ok(build_table_with(design, data)?),
    }
}

/// The error of a reluctance coupling for a design without `[magnetics]`.
fn no_magnetics(design: &Design) -> Error {
    Error::Unavailable(Unavailable::MissingSection {
        design: design.name.clone(),
        section: "magnetics",
        model: "the reluctance network",
        what: "geometry",
    })
}

/// The mesh level of the design's `[magnetics]` (the second fidelity level of the reluctance
/// network, `rmct_magnet::mesh`, at `level`: one grid, or the extrapolation of two): one solve
/// per call, seconds, for `studies compare`; the sweeps, the torque map and the dynamic models
/// use the fast network.
pub fn build_mesh_coupling(
    design: &Design,
    level: rmct_magnet::MeshLevelSpec,
) -> Result<Arc<dyn CouplingLaw>, Error> {
    let m = design.magnetics.as_ref().ok_or_else(|| {
        Error::Unavailable(Unavailable::MissingSection {
            design: design.name.clone(),
            section: "magnetics",
            model: "the mesh level",
            what: "geometry",
        })
    })?;
    let g = rmct_magnet::Geometry::from_design(m)?;
    let model = rmct_magnet::MeshLevelModel::new(g, level)?;
    Ok(Arc::new(rmct_magnet::MeshCoupling { model }))
}

/// The table law of the design's `[coupling_table]` (its `file` resolved by
/// [`crate::model::table_file::resolve_table_path`] when the design was loaded).
pub fn build_table(design: &Design) -> Result<rmct_table::TableLaw, Error> {
    let t = table_section(design)?;
    crate::model::table_file::read_table(std::path::Path::new(&t.file))?.law(t.pole_count)
}

/// [`build_table`], the file read through `data` (once per study).
pub fn build_table_with(
    design: &Design,
    data: &DataFiles,
) -> Result<Arc<rmct_table::TableLaw>, Error> {
    let t = table_section(design)?;
    data.table_law(std::path::Path::new(&t.file), t.pole_count)
}

fn table_section(design: &Design) -> Result<&rmct_core::design::CouplingTableDesign, Error> {
    design.coupling_table.as_ref().ok_or_else(|| {
        Error::Unavailable(Unavailable::MissingSection {
            design: design.name.clone(),
            section: "coupling_table",
            model: "the table coupling",
            what: "file",
        })
    })
}

fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// Refuses |α| beyond a law's range ([`CouplingLaw::max_alpha_rad`]); `what` names the value.
pub fn check_alpha_range(law: &dyn CouplingLaw, alpha_rad: f64, what: &str) -> Result<(), Error> {
    match law.max_alpha_rad() {
        Some(max) if alpha_rad.abs() > max * (1.0 + 1e-12) + 1e-12 => Err(Error::argument(
            what,
            format!(
                "|alpha| = {} deg is outside the {} coupling's range (|alpha| <= {} deg)",
                round6(alpha_rad.abs().to_degrees()),
                law.name(),
                round6(max.to_degrees())
            ),
        )),
        _ => Ok(()),
    }
}

/// The coupling law of `design` for `kind`, for a study row that evaluates it only at α = 0 and
/// at one |α| = `alpha_rad` (static metrics and constant-α runs). For the reluctance network
/// the torque map's α nodes are then 0, |α|/2 and |α| (|α| at least 1°) instead of the default
/// ten nodes up to 45°: the map is exact in α at both angles used (the cubic weights are 0, 1, 0, 0
/// at a node), with the default twist and θh grids, and needs 3.3× fewer network solves.
pub fn build_coupling_for_alpha(
    design: &Design,
    kind: CouplingKind,
    alpha_rad: f64,
) -> Result<Arc<dyn CouplingLaw>, Error> {
    reluctance_map_or(design, kind, |net| map_for_alpha(net, alpha_rad))
}

/// The torque map of [`build_coupling_for_alpha`] on an already built network.
pub fn map_for_alpha(
    net: &rmct_magnet::ReluctanceNetwork,
    alpha_rad: f64,
) -> Result<rmct_magnet::TorqueMap, rmct_magnet::Error> {
    let opts = rmct_magnet::TorqueMapOptions {
        alpha_points: 3,
        alpha_max_rad: alpha_rad.abs().max(1f64.to_radians()),
        ..Default::default()
    };
    rmct_magnet::TorqueMap::build(net, &opts)
}

/// `build(network)` for the reluctance network of `design`, [`build_coupling`] for the other
/// kinds (and for a design whose network cannot be built, so that its errors are the full map's).
fn reluctance_map_or(
    design: &Design,
    kind: CouplingKind,
    build: impl FnOnce(
        &rmct_magnet::ReluctanceNetwork,
    ) -> Result<rmct_magnet::TorqueMap, rmct_magnet::Error>,
) -> Result<Arc<dyn CouplingLaw>, Error> {
    match kind {
        CouplingKind::FemFit | CouplingKind::Table => build_coupling(design, kind),
        CouplingKind::Reluctance => match rmct_magnet::ReluctanceNetwork::from_design(design) {
            Ok(net) => Ok(Arc::new(build(&net)?)),
            Err(_) => build_coupling(design, kind),
        },
    }
}

/// Twist nodes per pitch of the one-α map behind a study row's static metrics
/// ([`build_coupling_static`]; error figures in docs/models.md, tested in
/// `crates/study/tests/map_accuracy.rs`).
pub const STATIC_TWIST_POINTS: usize = 36;
/// θh nodes per pitch of that map.
pub const STATIC_THETA_H_POINTS: usize = 4;

/// The coupling law of `design` for `kind`, for a study row that evaluates it at ±`alpha_rad`
/// only (static metrics, magnet health, hydro steady state, torque curves; no dynamic run). For
/// the reluctance network it is one α slice of the torque map,
/// [`STATIC_TWIST_POINTS`] × [`STATIC_THETA_H_POINTS`] nodes (one θh column at α = 0): exact in
/// α, with 74 network solves for its 144 nodes (the mirror symmetry of the map copies about
/// half of them, `rmct_magnet::torque_map`) instead of the 617 of the 3-α map of
/// [`build_coupling_for_alpha`]. It holds the propeller torque only
/// (`rmct_magnet::TorqueMap::propeller_slice`; its motor and fork torques and its energy are
/// NaN): what those callers use.
pub fn build_coupling_static(
    design: &Design,
    kind: CouplingKind,
    alpha_rad: f64,
) -> Result<Arc<dyn CouplingLaw>, Error> {
    reluctance_map_or(design, kind, |net| map_static(net, alpha_rad))
}

/// The one-α slice of [`build_coupling_static`] on an already built network.
pub fn map_static(
    net: &rmct_magnet::ReluctanceNetwork,
    alpha_rad: f64,
) -> Result<rmct_magnet::TorqueMap, rmct_magnet::Error> {
    rmct_magnet::TorqueMap::propeller_slice(
        net,
        alpha_rad,
        STATIC_TWIST_POINTS,
        STATIC_THETA_H_POINTS,
    )
}

/// The reluctance network solved directly at every query, as a [`CouplingLaw`] (for the
/// static metrics' refinement, [`crate::model::metrics::static_metrics_refined`]). A failed solve gives
/// NaN torques and keeps the first error, for [`NetworkLaw::error`].
#[derive(Debug)]
pub struct NetworkLaw {
    net: rmct_magnet::ReluctanceNetwork,
    error: std::sync::Mutex<Option<rmct_magnet::Error>>,
}

impl NetworkLaw {
    /// The network of `design` (its `[magnetics]` section).
    pub fn new(design: &Design) -> Result<Self, Error> {
        Ok(Self::from_network(
            rmct_magnet::ReluctanceNetwork::from_design(design)?,
        ))
    }

    /// The law of an already built network.
    pub fn from_network(net: rmct_magnet::ReluctanceNetwork) -> Self {
        Self {
            net,
            error: Default::default(),
        }
    }

    /// The network.
    pub fn network(&self) -> &rmct_magnet::ReluctanceNetwork {
        &self.net
    }

    /// The first error of a solve, if any.
    pub fn error(&self) -> Option<rmct_magnet::Error> {
        self.error.lock().map(|e| e.clone()).unwrap_or(None)
    }

    fn solve(&self, s: &AngleState) -> Option<rmct_magnet::NetworkSolution> {
        self.keep_error(self.net.evaluate(s))
    }

    /// `Some` value, or `None` with the error kept (the first one).
    fn keep_error<T>(&self, r: Result<T, rmct_magnet::Error>) -> Option<T> {
        match r {
            Ok(v) => Some(v),
            Err(e) => {
                if let Ok(mut slot) = self.error.lock() {
                    slot.get_or_insert(e);
                }
                None
            }
        }
    }
}

impl CouplingLaw for NetworkLaw {
    fn name(&self) -> &str {
        CouplingKind::Reluctance.name()
    }
    fn pole_count(&self) -> u32 {
        self.net.pole_count() as u32
    }
    fn torques(&self, s: &AngleState) -> rmct_core::CouplingTorques {
        self.solve(s).map_or(
            rmct_core::CouplingTorques {
                motor_nm: f64::NAN,
                propeller_nm: f64::NAN,
                fork_nm: f64::NAN,
                rotor_force_n: [0.0; 3],
            },
            |sol| sol.torques,
        )
    }
    fn energy_j(&self, s: &AngleState) -> f64 {
        self.solve(s).map_or(f64::NAN, |sol| -sol.coenergy_j)
    }
    /// The network's propeller torque alone (one derivative direction, no fluxes): the same
    /// value as `torques` (`rmct_magnet::ReluctanceNetwork::propeller_torque_nm`).
    fn propeller_torque_nm(&self, s: &AngleState) -> f64 {
        self.keep_error(self.net.propeller_torque_nm(s))
            .unwrap_or(f64::NAN)
    }
    /// Torques are the exact derivatives of the co-energy (Tellegen, `rmct_magnet::torque`).
    fn energy_consistent(&self) -> bool {
        true
    }
}

/// Samples per block that a dynamic run hands to its observer while it integrates (≈ 190 kB of
/// samples and of their CSV text, `crate::commands::csv_out::CsvStream`: blocks stay in the
/// caches and their buffers are reused).
pub const PIPELINE_BLOCK: usize = 1024;

/// A dynamic run and the loss of synchronism detected in it.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicRun {
    /// The time series.
    pub series: TimeSeries,
    /// The first slip (`rmct_core::slip`), if the coupling lost synchronism.
    pub slip: Option<SlipEvent>,
    /// With a propeller load: the closed-form `slip_margin` at the scenario's initial voltage,
    /// the minimum over the α range of the scenario (`crate::model::hydro::min_slip_margin_over`).
    pub slip_margin: Option<f64>,
}

/// Runs `scenario` on the dynamic model `kind` with the hydrodynamic `load` (or none) and
/// checks the run for a loss of synchronism.
pub fn run_dynamic_with(
    design: &Design,
    kind: DynamicKind,
    coupling: &dyn CouplingLaw,
    scenario: &Scenario,
    options: &DynamicOptions,
    load: Option<Arc<dyn PropellerLoad>>,
) -> Result<DynamicRun, Error> {
    run_dynamic_observed(design, kind, coupling, scenario, options, load, &mut |_| {})
}

/// [`run_dynamic_with`], handing the samples to `on_block` in time order as they are computed
/// (blocks of [`PIPELINE_BLOCK`] from the reduced model, while it integrates;
/// the whole series at once from the rigid model): every sample exactly once.
pub fn run_dynamic_observed(
    design: &Design,
    kind: DynamicKind,
    coupling: &dyn CouplingLaw,
    scenario: &Scenario,
    options: &DynamicOptions,
    load: Option<Arc<dyn PropellerLoad>>,
    on_block: &mut (dyn FnMut(&[rmct_core::Sample]) + Send),
) -> Result<DynamicRun, Error> {
    let slip_margin = load.as_ref().and_then(|l| {
        crate::model::hydro::min_slip_margin_over_with(
            design,
            Some(l.as_ref()),
            coupling,
            scenario,
            scenario.voltage.at(f64::MAX),
            &options.statics,
        )
    });
    // the slip check's pull-out search (static metrics of the law) does not depend on the run:
    // it runs alongside the integration
    let (series, pull_out) = std::thread::scope(|scope| {
        let search = std::thread::Builder::new()
            .spawn_scoped(scope, || {
                crate::model::hydro::pull_out_twist_fn_with(coupling, scenario, &options.statics)
            })
            .ok();
        let series = run_model(design, kind, coupling, scenario, options, load, on_block);
        let pull_out = match search.map(std::thread::ScopedJoinHandle::join) {
            Some(Ok(f)) => f,
            // a panic in the search is a bug: re-raise it here
            Some(Err(panic)) => std::panic::resume_unwind(panic),
            None => {
                crate::model::hydro::pull_out_twist_fn_with(coupling, scenario, &options.statics)
            }
        };
        (series, pull_out)
    });
    let series = series?;
    let slip = rmct_core::slip::detect_slip(&series, coupling.pole_count(), &pull_out);
    Ok(DynamicRun {
        series,
        slip,
        slip_margin,
    })
}

fn run_model(
    design: &Design,
    kind: DynamicKind,
    coupling: &dyn CouplingLaw,
    scenario: &Scenario,
    options: &DynamicOptions,
    load: Option<Arc<dyn PropellerLoad>>,
    on_block: &mut (dyn FnMut(&[rmct_core::Sample]) + Send),
) -> Result<TimeSeries, Error> {
    check_alpha_range(coupling, scenario.alpha.max_abs_alpha_rad(), "alpha")?;
    crate::model::drive_bounds::check_scenario(
        design,
        scenario,
        "operating.voltage_v",
        "operating.load_torque_nm",
    )?;
    match kind {
        DynamicKind::Reduced => {
            let opts = match options.dt_s {
                Some(dt) => rmct_reduced::ReducedOptions::rk4(dt),
                // DOP853: at equal accuracy about half the work of Dormand–Prince 5(4)
                None => rmct_reduced::ReducedOptions::default()
                    .with_integrator(rmct_reduced::Integrator::DOP853_SIMULATE),
            };
            let mut model = rmct_reduced::ReducedModel::new(design, opts)?;
            if let Some(l) = load {
                model = model.with_propeller_load(l);
            }
            if options.reduced_bushing_friction {
                if let Some(j) = design.bushing.journal() {
                    model = model.with_bushing(j);
                }
            }
            let block = PIPELINE_BLOCK;
            Ok(model
                .run_observed(coupling, scenario, block, on_block)?
                .series)
        }
        DynamicKind::Rigid => {
            let mut opts = rmct_rigid::RigidOptions::default();
            if let Some(dt) = options.dt_s {
                opts.dt_s = dt;
            }
            if let Some(on) = options.bushing_load_friction {
                opts.bushing_load_friction = on;
            }
            let mut model = rmct_rigid::RigidModel::new(design, opts)?;
            if let Some(l) = load {
                model = model.with_propeller_load(l);
            }
            let series = model.simulate(coupling, scenario)?;
            on_block(&series.samples);
            Ok(series)
        }
    }
}
