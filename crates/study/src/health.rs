//! Magnet health of a coupling (`magnet_min_b_t`, `steel_max_b_t`): only the reluctance
//! network models flux; other couplings leave the columns empty.

use crate::error::Error;
use crate::models::CouplingKind;
use rmct_core::Design;

/// Magnet-health numbers of a coupling (reluctance network only).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagnetHealth {
    /// Lowest flux density in any magnet over the evaluated states [T].
    pub magnet_min_b_t: f64,
    /// Highest flux density in the steel [T].
    pub steel_max_b_t: f64,
}

/// Magnet health of `design` at `alpha_rad`: `Ok(None)` for couplings that do not model flux.
pub fn magnet_health(
    _design: &Design,
    kind: CouplingKind,
    _alpha_rad: f64,
) -> Result<Option<MagnetHealth>, Error> {
    match kind {
        CouplingKind::FemFit => Ok(None),
        CouplingKind::Reluctance => Err(Error::Unavailable(
            "the reluctance network is not in this build".into(),
        )),
    }
}
