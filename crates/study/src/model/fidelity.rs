//! The static metrics at the mesh level (`[models] fidelity = "mesh"`, `[verify]`, `studies
//! audit`): the same quantities as [`crate::model::metrics`] from a few poses, because one mesh
//! solve costs seconds (definitions and pose budget in docs/metrics.md, "Mesh level").
//!
//! With P = 2π/N the twist period and T_h(δ, θh, α) the propeller torque, the estimator uses the
//! mirror symmetry T_h(δ, θh, α) = −T_h(−δ, −θh, α) (the network holds it to 3·10⁻⁶,
//! `crates/magnet/tests/physics.rs`; the mesh to its discretisation error) and the pitch
//! periodicity in θh at fixed twist:
//! - θh columns: at α = 0 the coupling does not depend on θh, one column θh = 0; otherwise
//!   θh ∈ {0, P/4, P/2}, which with the mirror stand for the four equally spaced angles
//!   0, P/4, P/2, 3P/4 of a pitch;
//! - stiffness K = mean over those four angles of (T_h(h) − T_h(−h))/(2h), h = P/[`STIFFNESS_STEPS`]
//!   (a secant: −2.0 % on a sinusoid), the weights 1, 2, 1 over θh = 0, P/4, P/2
//!   (K is even in θh);
//! - pull-out torque at θh: the scan of T_h over one period ([`SCAN_STEPS`] samples at cell
//!   centres), then [`GOLDEN_EVALUATIONS`] golden-section evaluations on the bracket of the best
//!   sample; at θh = 0 and P/2, where T_h is odd in δ, over half a period (the maximum of T_h
//!   or of −T_h over (0, P/2)); at θh = P/4 the minimum of the same scan gives the pull-out at
//!   −P/4 ≡ 3P/4 (max_δ T_h(δ, −θh) = −min_δ T_h(δ, θh));
//! - slip torque = the lowest of the four pull-out torques, its twist the pull-out twist,
//!   ripple = 100·(highest − lowest)/mean.
//!
//! Budget: 2 + 6 + 6 = 14 solves at α = 0, 54 at α ≠ 0. Scans and stiffness poses are solved in
//! parallel (rayon, the caller's pool), then the golden searches in parallel; each pose's value
//! does not depend on the order, so the result is the same at any thread count.

use crate::error::{Error, Unavailable};
use crate::model::metrics::{static_metrics, static_metrics_refined, StaticMetrics, StaticOptions};
use crate::model::models::{CouplingKind, NetworkLaw};
use crate::model::static_check::check_static;
use rayon::prelude::*;
use rmct_core::{AngleState, CouplingLaw, CouplingTorques, Design, Named};
use serde::{Deserialize, Serialize};
use std::sync::Mutex;

/// Stiffness step h = P / `STIFFNESS_STEPS` (5° at N = 4): at θh = 0 the central difference is
/// then T_h(h)/h, the secant 0–5° the shared 3-D FEM table measures (tests/data/fem). A shorter
/// step would differentiate the mesh's cell-scale ripple (a limb edge crossing cells of 3° on the
/// medium mesh, 6° on the coarse one): on the coarse mesh of the FEM geometry a step of 1.25°
/// gives 0.80 N·m/rad where the FEM's torque, convex near alignment, bounds the tangent by its
/// secant 0.536.
pub const STIFFNESS_STEPS: f64 = 18.0;
/// Twist samples of the pull-out scan over one period (half of them over half a period).
pub const SCAN_STEPS: usize = 12;
/// Golden-section evaluations per pull-out refinement (bracket 2P/12 shrunk to 9 % of it).
pub const GOLDEN_EVALUATIONS: usize = 6;

/// Which level of the reluctance coupling gives a study row's static metrics.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Fidelity {
    /// The fast reluctance network (torque map plus direct refinement).
    #[default]
    Network,
    /// The mesh reluctance network (`rmct_magnet::MeshModel`), seconds per pose.
    Mesh,
}

impl Named for Fidelity {
    const ALL: &'static [Self] = &[Fidelity::Network, Fidelity::Mesh];
}

impl Fidelity {
    /// `true` for the default (kept out of `study.json`, so older outputs keep their bytes).
    pub fn is_default(&self) -> bool {
        *self == Fidelity::Network
    }
}

/// Resolution of the mesh level.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MeshLevel {
    /// `MeshResolution::coarse` (physics tests, quick checks).
    Coarse,
    /// `MeshResolution::medium`, the default level.
    #[default]
    Medium,
    /// `MeshResolution::fine` (convergence checks).
    Fine,
    /// The Richardson extrapolation of the medium mesh refined by 3/2 and by 9/4 in every
    /// direction (`MeshLevelSpec::extrapolated`: the first-order bias removed, about 24× a medium
    /// pose's time).
    Extrapolated,
}

impl Named for MeshLevel {
    const ALL: &'static [Self] = &[
        MeshLevel::Coarse,
        MeshLevel::Medium,
        MeshLevel::Fine,
        MeshLevel::Extrapolated,
    ];
}

impl MeshLevel {
    /// What the level solves.
    pub fn spec(self) -> rmct_magnet::MeshLevelSpec {
        use rmct_magnet::{MeshLevelSpec, MeshResolution};
        match self {
            MeshLevel::Coarse => MeshLevelSpec::Single(MeshResolution::coarse()),
            MeshLevel::Medium => MeshLevelSpec::Single(MeshResolution::medium()),
            MeshLevel::Fine => MeshLevelSpec::Single(MeshResolution::fine()),
            MeshLevel::Extrapolated => MeshLevelSpec::extrapolated(),
        }
    }
    /// `true` for the default (kept out of `study.json`).
    pub fn is_default(&self) -> bool {
        *self == MeshLevel::Medium
    }
}

/// The mesh level as a coupling law that keeps the first solve error (a failed pose gives NaN
/// torques; [`MeshLaw::error`] then says why).
#[derive(Debug)]
pub struct MeshLaw {
    model: rmct_magnet::MeshLevelModel,
    error: Mutex<Option<rmct_magnet::Error>>,
}

impl MeshLaw {
    /// The mesh level of `design`'s `[magnetics]` at `level`.
    pub fn new(design: &Design, level: MeshLevel) -> Result<Self, Error> {
        let m = design.magnetics.as_ref().ok_or_else(|| {
            Error::Unavailable(Unavailable::MissingSection {
                design: design.name.clone(),
                section: "magnetics",
                model: "the mesh level",
                what: "geometry",
            })
        })?;
        let g = rmct_magnet::Geometry::from_design(m)?;
        Ok(Self {
            model: rmct_magnet::MeshLevelModel::new(g, level.spec())?,
            error: Mutex::new(None),
        })
    }

    /// The first error of a solve, if any.
    pub fn error(&self) -> Option<rmct_magnet::Error> {
        self.error.lock().map(|e| e.clone()).unwrap_or(None)
    }

    fn solve(&self, s: &AngleState) -> Option<rmct_magnet::MeshSolution> {
        match self.model.evaluate(s) {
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

impl CouplingLaw for MeshLaw {
    fn name(&self) -> &str {
        "mesh"
    }
    fn pole_count(&self) -> u32 {
        self.model.geometry().pole_count as u32
    }
    fn torques(&self, s: &AngleState) -> CouplingTorques {
        self.solve(s).map_or(
            CouplingTorques {
                motor_nm: f64::NAN,
                propeller_nm: f64::NAN,
                fork_nm: f64::NAN,
                rotor_force_n: [0.0; 3],
            },
            |r| r.torques,
        )
    }
    fn energy_j(&self, s: &AngleState) -> f64 {
        self.solve(s).map_or(f64::NAN, |r| -r.coenergy_j)
    }
    fn energy_consistent(&self) -> bool {
        false
    }
}

/// The static metrics of `design` at the mesh level `level` at `alpha_rad` (module doc); an
/// error if a solve fails or a value is not finite.
pub fn mesh_static_metrics(
    design: &Design,
    level: MeshLevel,
    alpha_rad: f64,
) -> Result<StaticMetrics, Error> {
    let law = MeshLaw::new(design, level)?;
    let s = budget_static_metrics(&law, alpha_rad);
    if let Some(e) = law.error() {
        return Err(Error::Magnet(e));
    }
    finite(s)
}

/// The level a study row's static metrics come from, and the row's note when it is not the
/// level the study asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct RowLevel {
    /// The level.
    pub fidelity: Fidelity,
    /// Why the row is evaluated at another level than the study's (`None`: as asked).
    pub note: Option<String>,
}

/// The level of a row of coupling `kind`: `asked` (`[models] fidelity`), except that a design
/// the fast network cannot represent (`rmct_magnet::torque::network_limit`: a limb tip wider
/// than the pole face) is evaluated at the mesh level `mesh` whatever `asked`, with a note saying
/// why (and that the network's quantities, magnet health and the torque map, are not
/// available). Other couplings have one level (`asked` is checked to be `network` for them when
/// the study loads).
pub fn row_level(
    asked: Fidelity,
    kind: CouplingKind,
    design: &Design,
    mesh: MeshLevel,
) -> RowLevel {
    let as_asked = RowLevel {
        fidelity: asked,
        note: None,
    };
    if kind != CouplingKind::Reluctance {
        return as_asked;
    }
    let Some(g) = design
        .magnetics
        .as_ref()
        .and_then(|m| rmct_magnet::Geometry::from_design(m).ok())
    else {
        // no geometry or an invalid one: the network's own error names it
        return as_asked;
    };
    match rmct_magnet::torque::network_limit(&g) {
        Some(e) => RowLevel {
            fidelity: Fidelity::Mesh,
            note: Some(format!(
                "static metrics at the {} mesh level, no magnet health: {e}",
                mesh.name()
            )),
        },
        None => as_asked,
    }
}

/// A row's static metrics at `fidelity` (the one place the evaluation computes them), cleaned
/// of noise ([`crate::model::precision::clean`]) and checked for physics:
/// - `Network`: the fine definitions of [`crate::model::metrics`] on `coupling`; for the
///   reluctance network without a dynamic run (`refine`: the direct network), the torque map finds the peaks and it
///   refines stiffness and pull-out ([`static_metrics_refined`]); then the whole
///   check of [`crate::model::static_check::check_static`] on `coupling`;
/// - `Mesh`: the pose budget of this module at `mesh` ([`mesh_static_metrics`]), then the checks
///   on its values (finite, stiffness ≥ 0, slip torque > 0, pull-out twist in (0, P/2]); the
///   continuity scan of the network check would cost 64 more mesh solves.
///
/// The error is [`Error::Unphysical`] for a failed check (`alpha_deg` names the row's α).
#[allow(clippy::too_many_arguments)]
pub fn static_metrics_at(
    fidelity: Fidelity,
    design: &Design,
    coupling: &dyn CouplingLaw,
    refine: Option<&NetworkLaw>,
    alpha_rad: f64,
    options: &StaticOptions,
    mesh: MeshLevel,
) -> Result<StaticMetrics, Error> {
    let alpha_deg = alpha_rad.to_degrees();
    let unphysical = |reason| Error::Unphysical { alpha_deg, reason };
    match fidelity {
        Fidelity::Network => {
            let raw = if let Some(direct) = refine {
                let s = static_metrics_refined(coupling, direct, alpha_rad, options);
                if let Some(e) = direct.error() {
                    return Err(Error::Magnet(e));
                }
                s
            } else {
                static_metrics(coupling, alpha_rad, options)
            };
            let s = crate::model::precision::clean(raw);
            check_static(coupling, alpha_rad, &s, options).map_err(unphysical)?;
            Ok(s)
        }
        Fidelity::Mesh => {
            let s = crate::model::precision::clean(mesh_static_metrics(design, mesh, alpha_rad)?);
            mesh_check(&s, coupling.twist_period_rad()).map_err(unphysical)?;
            Ok(s)
        }
    }
}

/// The sign checks of [`crate::model::static_check::check_static`] on mesh-level metrics.
fn mesh_check(s: &StaticMetrics, period_rad: f64) -> Result<(), String> {
    if s.stiffness_nm_per_rad < 0.0 {
        return Err(format!(
            "not restoring at small twist: stiffness {:.4e} N·m/rad < 0 (mesh level)",
            s.stiffness_nm_per_rad
        ));
    }
    if s.slip_torque_nm <= 0.0 {
        return Err(format!(
            "slip torque {:.4e} N·m is not positive (mesh level)",
            s.slip_torque_nm
        ));
    }
    let pull = s.pullout_twist_deg.to_radians();
    if !(pull > 0.0 && pull <= 0.5 * period_rad * (1.0 + 1e-9)) {
        return Err(format!(
            "pull-out at {:.4} deg twist, outside (0, {:.4}] deg: the torque restores the other way (mesh level)",
            s.pullout_twist_deg,
            (0.5 * period_rad).to_degrees()
        ));
    }
    Ok(())
}

/// `s` if every value is finite, else an error naming the metric.
pub fn finite(s: StaticMetrics) -> Result<StaticMetrics, Error> {
    for (name, v) in [
        ("stiffness_nm_per_rad", s.stiffness_nm_per_rad),
        ("slip_torque_nm", s.slip_torque_nm),
        ("pullout_twist_deg", s.pullout_twist_deg),
        ("torque_ripple_pct", s.torque_ripple_pct),
    ] {
        if !v.is_finite() {
            return Err(Error::Unavailable(Unavailable::NonFinite {
                metric: name,
                value: v,
            }));
        }
    }
    Ok(s)
}

/// What one pull-out search looks for.
#[derive(Debug, Clone, Copy)]
struct Search {
    theta_h: f64,
    /// +1: max of T_h; −1: max of −T_h (the pull-out at −θh, its twist negated).
    sign: f64,
    /// The bracket's centre and half-width, the best scan value there.
    centre: f64,
    half_width: f64,
    best: f64,
}

/// The static metrics of any law from the pose budget of the module doc (the mesh level's
/// estimator; `studies audit` applies it to both levels so that they differ by the model only).
pub fn budget_static_metrics(law: &dyn CouplingLaw, alpha_rad: f64) -> StaticMetrics {
    let period = law.twist_period_rad();
    let h = period / STIFFNESS_STEPS;
    let tilted = alpha_rad != 0.0;
    // (θh, stiffness weight, full scan?)
    let columns: Vec<(f64, f64, bool)> = if tilted {
        vec![
            (0.0, 0.25, false),
            (0.25 * period, 0.5, true),
            (0.5 * period, 0.25, false),
        ]
    } else {
        vec![(0.0, 1.0, false)]
    };
    let half = SCAN_STEPS / 2;
    let mut poses: Vec<(f64, f64)> = Vec::new();
    for &(th, _, full) in &columns {
        poses.push((h, th));
        poses.push((-h, th));
        if full {
            let dh = period / SCAN_STEPS as f64;
            poses.extend((0..SCAN_STEPS).map(|i| (-0.5 * period + (i as f64 + 0.5) * dh, th)));
        } else {
            let dh = 0.5 * period / half as f64;
            poses.extend((0..half).map(|i| ((i as f64 + 0.5) * dh, th)));
        }
    }
    let t = |d: f64, th: f64| law.propeller_torque_nm(&AngleState::from_twist(d, th, alpha_rad));
    let values: Vec<f64> = poses.par_iter().map(|&(d, th)| t(d, th)).collect();
    let mut stiffness = 0.0;
    let mut searches = Vec::new();
    let mut k = 0;
    for &(th, w, full) in &columns {
        stiffness += w * (values[k] - values[k + 1]) / (2.0 * h);
        k += 2;
        let n = if full { SCAN_STEPS } else { half };
        let scan: Vec<(f64, f64)> = poses[k..k + n]
            .iter()
            .map(|p| p.0)
            .zip(values[k..k + n].iter().copied())
            .collect();
        k += n;
        let dh = if full {
            period / SCAN_STEPS as f64
        } else {
            0.5 * period / half as f64
        };
        let best = |sign: f64| {
            scan.iter()
                .map(|&(d, v)| (d, sign * v))
                .fold(
                    (0.0, f64::NEG_INFINITY),
                    |a, b| if b.1 > a.1 { b } else { a },
                )
        };
        let search = |sign: f64, (centre, best): (f64, f64)| Search {
            theta_h: th,
            sign,
            centre,
            half_width: dh,
            best,
        };
        if full {
            searches.push(search(1.0, best(1.0)));
            searches.push(search(-1.0, best(-1.0)));
        } else {
            // T_h odd in δ: the period's maximum is the larger of max T_h and max −T_h over
            // (0, P/2), the latter reached at −δ
            let (p, m) = (best(1.0), best(-1.0));
            searches.push(if p.1 >= m.1 {
                search(1.0, p)
            } else {
                Search {
                    sign: 1.0,
                    centre: -m.0,
                    ..search(1.0, m)
                }
            });
        }
    }
    let pulls: Vec<(f64, f64)> = searches
        .par_iter()
        .map(|s| {
            let f = |d: f64| s.sign * t(d, s.theta_h);
            let (v, d) = golden(
                &f,
                s.centre - s.half_width,
                s.centre + s.half_width,
                (s.best, s.centre),
            );
            // the pull-out at −θh when sign = −1: value v at twist −d
            let d = if s.sign < 0.0 { -d } else { d };
            (v, d - period * ((d / period) + 0.5).floor())
        })
        .collect();
    // four pull-out torques per pitch at α ≠ 0 (θh = 0, P/4, −P/4, P/2); one at α = 0
    let slip = pulls
        .iter()
        .copied()
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap_or((f64::NAN, f64::NAN));
    let hi = pulls.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    let mean = pulls.iter().map(|p| p.0).sum::<f64>() / pulls.len() as f64;
    StaticMetrics {
        stiffness_nm_per_rad: stiffness,
        slip_torque_nm: slip.0,
        pullout_twist_deg: slip.1.to_degrees(),
        torque_ripple_pct: if tilted {
            100.0 * (hi - slip.0) / mean
        } else {
            0.0
        },
    }
}

/// Golden-section maximisation of `f` on [a, b] with [`GOLDEN_EVALUATIONS`] evaluations: the
/// best evaluated (value, twist), or `start` when it is higher.
fn golden(f: &dyn Fn(f64) -> f64, a: f64, b: f64, start: (f64, f64)) -> (f64, f64) {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (a, b);
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    let mut best = start;
    for (v, x) in [(fc, c), (fd, d)] {
        if v > best.0 {
            best = (v, x);
        }
    }
    for _ in 2..GOLDEN_EVALUATIONS {
        if fc > fd {
            b = d;
            (d, fd) = (c, fc);
            c = b - g * (b - a);
            fc = f(c);
            if fc > best.0 {
                best = (fc, c);
            }
        } else {
            a = c;
            (c, fc) = (d, fd);
            d = a + g * (b - a);
            fd = f(d);
            if fd > best.0 {
                best = (fd, d);
            }
        }
    }
    best
}

/// Central-difference stiffness at (θh, α) with the step h = P/[`STIFFNESS_STEPS`].
pub fn stiffness_at(law: &dyn CouplingLaw, theta_h_rad: f64, alpha_rad: f64) -> f64 {
    let h = law.twist_period_rad() / STIFFNESS_STEPS;
    let v: Vec<f64> = [h, -h]
        .par_iter()
        .map(|&d| law.propeller_torque_nm(&AngleState::from_twist(d, theta_h_rad, alpha_rad)))
        .collect();
    (v[0] - v[1]) / (2.0 * h)
}

#[cfg(test)]
mod tests;
