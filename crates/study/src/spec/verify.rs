//! The mesh level in a study: `[models] fidelity` and `mesh` are checked here, and the
//! `[verify]` section (re-evaluate the best `top` designs of a network sweep, per metric, at the
//! mesh level; run by [`crate::run::verify`]) is resolved.

use crate::error::Error;
use crate::model::fidelity::Fidelity;
use crate::model::metrics::Metric;
use crate::model::models::CouplingKind;
use crate::spec::study_file::StudyFile;
use serde::Serialize;

/// Largest `verify.top` (each verified design costs tens of mesh solves).
pub const MAX_VERIFY_TOP: usize = 1000;

/// The metrics `[verify]` can re-evaluate: the static ones with a direction (a rank).
pub const VERIFIABLE: [Metric; 4] = [
    Metric::StiffnessNmPerRad,
    Metric::SlipTorqueNm,
    Metric::TorqueRipplePct,
    Metric::NaturalFreqHz,
];

/// The resolved `[verify]`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Verify {
    /// Designs per metric.
    pub top: usize,
    /// Metrics, in column order.
    pub metrics: Vec<Metric>,
}

/// Checks `[models] fidelity` against the coupling, and resolves `[verify]` against the study's
/// metrics; `err(key, message)` builds the study-file error.
pub(crate) fn resolve(
    file: &StudyFile,
    metrics: &[Metric],
    swept: &dyn Fn(&str) -> bool,
    err: &dyn Fn(&str, String) -> Error,
) -> Result<Option<Verify>, Error> {
    let m = &file.models;
    let reluctance = m.coupling == CouplingKind::Reluctance && !swept("models.coupling");
    if m.fidelity == Fidelity::Mesh && !reluctance {
        return Err(err(
            "models.fidelity",
            "the mesh level is a level of the reluctance network: needs models.coupling = \"reluctance\" (not swept)".into(),
        ));
    }
    let Some(v) = &file.verify else {
        return Ok(None);
    };
    if !reluctance || m.fidelity != Fidelity::Network {
        return Err(err(
            "verify",
            "re-evaluates a fast-network sweep at the mesh level: needs models.coupling = \"reluctance\" (not swept) and models.fidelity = \"network\"".into(),
        ));
    }
    if !(1..=MAX_VERIFY_TOP).contains(&v.top) {
        return Err(err(
            "verify.top",
            format!("must be in 1..={MAX_VERIFY_TOP}, got {}", v.top),
        ));
    }
    let list: Vec<Metric> = match &v.metrics {
        Some(list) => {
            if list.is_empty() {
                return Err(err("verify.metrics", "empty list of metrics".into()));
            }
            if let Some(x) = list.iter().find(|x| !VERIFIABLE.contains(x)) {
                return Err(err(
                    "verify.metrics",
                    format!(
                        "`{}` cannot be verified: expected static metrics with a direction ({})",
                        x.name(),
                        VERIFIABLE.map(|m| m.name()).join(", ")
                    ),
                ));
            }
            if let Some(x) = list.iter().find(|x| !metrics.contains(x)) {
                return Err(err(
                    "verify.metrics",
                    format!(
                        "`{}` is not among the study's metrics (metrics.compute)",
                        x.name()
                    ),
                ));
            }
            VERIFIABLE
                .into_iter()
                .filter(|x| list.contains(x))
                .collect()
        }
        None => VERIFIABLE
            .into_iter()
            .filter(|x| metrics.contains(x))
            .collect(),
    };
    if list.is_empty() {
        return Err(err(
            "verify",
            format!(
                "the study computes none of the metrics it can verify ({})",
                VERIFIABLE.map(|m| m.name()).join(", ")
            ),
        ));
    }
    Ok(Some(Verify {
        top: v.top,
        metrics: list,
    }))
}

/// The `studies check` line of the mesh level (empty when the study does not use it).
pub(crate) fn describe(
    m: &crate::spec::study_file::ModelsSection,
    verify: Option<&Verify>,
) -> String {
    use rmct_core::Named;
    if m.fidelity.is_default() && verify.is_none() {
        return String::new();
    }
    format!(
        "mesh level: fidelity = {}, mesh = {}{}\n",
        m.fidelity.name(),
        m.mesh.name(),
        verify.map_or(String::new(), |v| format!(
            ", verify top {} by {}",
            v.top,
            v.metrics
                .iter()
                .map(|x| x.name())
                .collect::<Vec<_>>()
                .join(", ")
        ))
    )
}
