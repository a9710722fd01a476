//! Magnet health of a coupling (`magnet_min_b_t`, `steel_max_b_t`): only the reluctance
//! network models flux; other couplings (FEM fit, table) leave the columns empty.
//!
//! The network is solved directly (not through the torque map) at the row's α, at the four
//! states twist δ ∈ {0, P/4} × propeller angle θh ∈ {0, P/2} (P = 2π/N the pitch): no load and
//! near pull-out (where the gap flux is most unbalanced), limbs on and between the poles.
//! `magnet_min_b_t` is the lowest magnet flux density over those states (demagnetisation
//! margin: compare with the knee of the grade), `steel_max_b_t` the highest steel flux density
//! (saturation: AISI 430 saturates near 1.1–1.5 T).

use crate::error::Error;
use crate::model::models::CouplingKind;
use rmct_core::{AngleState, Design};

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
    design: &Design,
    kind: CouplingKind,
    alpha_rad: f64,
) -> Result<Option<MagnetHealth>, Error> {
    if kind != CouplingKind::Reluctance {
        return Ok(None);
    }
    let net = rmct_magnet::ReluctanceNetwork::from_design(design)?;
    Ok(Some(magnet_health_of(&net, alpha_rad)?))
}

/// Magnet health of the reluctance network `net` at `alpha_rad` (module doc).
pub fn magnet_health_of(
    net: &rmct_magnet::ReluctanceNetwork,
    alpha_rad: f64,
) -> Result<MagnetHealth, Error> {
    let pitch = 2.0 * std::f64::consts::PI / net.pole_count() as f64;
    let mut h = MagnetHealth {
        magnet_min_b_t: f64::INFINITY,
        steel_max_b_t: f64::NEG_INFINITY,
    };
    for twist in [0.0, 0.25 * pitch] {
        for theta_h in [0.0, 0.5 * pitch] {
            let s = net.evaluate(&AngleState::from_twist(twist, theta_h, alpha_rad))?;
            h.magnet_min_b_t = h.magnet_min_b_t.min(s.magnet_min_b_t);
            h.steel_max_b_t = h.steel_max_b_t.max(s.steel_max_b_t);
        }
    }
    Ok(h)
}
