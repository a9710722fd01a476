//! The one place where models are built: coupling laws and dynamic simulators by kind.
//!
//! Everything else in the crate works with `&dyn CouplingLaw` and [`TimeSeries`].

use crate::error::Error;
use crate::study_file::{CouplingKind, DynamicKind};
use rmct_core::{CouplingLaw, Design, Scenario, TimeSeries};
use std::sync::Arc;

/// Magnet-health numbers of a coupling (reluctance network only).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagnetHealth {
    /// Lowest flux density in any magnet over the evaluated states [T].
    pub magnet_min_b_t: f64,
    /// Highest flux density in the steel [T].
    pub steel_max_b_t: f64,
}

/// Builds the coupling law of `design` for `kind`.
pub fn build_coupling(design: &Design, kind: CouplingKind) -> Result<Arc<dyn CouplingLaw>, Error> {
    match kind {
        CouplingKind::FemFit => Ok(Arc::new(design.fem_fit_law())),
        CouplingKind::Reluctance => Err(Error::NotAvailable {
            model: "reluctance".into(),
        }),
    }
}

/// Magnet health of `design` at `alpha_rad`: `Ok(None)` for couplings that do not model flux.
pub fn magnet_health(
    _design: &Design,
    kind: CouplingKind,
    _alpha_rad: f64,
) -> Result<Option<MagnetHealth>, Error> {
    match kind {
        CouplingKind::FemFit => Ok(None),
        CouplingKind::Reluctance => Err(Error::NotAvailable {
            model: "reluctance".into(),
        }),
    }
}

/// Runs `scenario` with the dynamic model `kind` and the given coupling.
pub fn run_dynamic(
    _design: &Design,
    kind: DynamicKind,
    _coupling: &dyn CouplingLaw,
    scenario: &Scenario,
) -> Result<TimeSeries, Error> {
    scenario
        .validate()
        .map_err(|e| Error::Model(format!("scenario: {e}")))?;
    match kind {
        DynamicKind::None => Err(Error::Model(
            "dynamic metrics need models.dynamic = \"reduced\" or \"rigid\"".into(),
        )),
        DynamicKind::Reduced => Err(Error::NotAvailable {
            model: "reduced".into(),
        }),
        DynamicKind::Rigid => Err(Error::NotAvailable {
            model: "rigid".into(),
        }),
    }
}

/// Runs a model through the [`rmct_core::Simulator`] trait, mapping its error.
#[allow(dead_code)]
pub(crate) fn simulate_with<S: rmct_core::Simulator>(
    sim: &S,
    coupling: &dyn CouplingLaw,
    scenario: &Scenario,
) -> Result<TimeSeries, Error> {
    sim.simulate(coupling, scenario)
        .map_err(|e| Error::Model(e.to_string()))
}
