//! `studies compare`: two coupling laws, or a law against a torque table, side by side.
//!
//! The poses compared are a table's own poses when either side is a table file (the other side,
//! a law, is evaluated exactly there: no interpolation), otherwise a grid (α list × θh list ×
//! twist 0 … 180°/N). The first side is the **reference**. [`Comparison`] holds every metric, so
//! that a test can assert thresholds on it ([`compare_design_with_table`] is the one-call form):
//!
//! - `rms_propeller_pct`: RMS over all poses of the propeller-torque difference, in % of the
//!   reference peak (largest |T_h| of the reference over the poses);
//! - `peaks`: at α = 0 and at the largest α (θh = the curve's θh nearest 0), the propeller-torque
//!   peak and its twist on each side, from the largest sample refined by the parabola through it
//!   and its two neighbours (same estimator on both sides);
//! - `stiffness`: secant stiffness (T_h(5°) − T_h(0°)) / 5° at α = 0 and at the largest α;
//! - `alpha_ratio`: motor-torque peak (|T_m|, same estimator) at the largest α over α = 0;
//! - `theta_h`: at the largest α, the propeller torque at each θh of the twist (nearest 10°) where
//!   θh varies;
//! - `fork`: the fork torque at every α ≠ 0 pose, error in % of the reference value.

mod report;

pub use report::{plot_overlay, to_markdown, write_points_csv};

use crate::error::{Error, Unavailable};
use crate::model::table_file::{read_table, TableFile};
use rmct_core::{AngleState, CouplingLaw};
use std::path::Path;
use std::sync::Arc;

/// Two coordinates closer than this are the same [rad].
const TOL_RAD: f64 = 1e-9;

/// Radians to degrees for outputs, rounded to 1e-9° (30°, not 29.999999999999996°).
pub fn out_deg(x: f64) -> f64 {
    (x.to_degrees() * 1e9).round() / 1e9
}

/// One side of a comparison.
#[derive(Debug, Clone)]
pub enum Side {
    /// A coupling law, evaluated anywhere.
    Law {
        /// Label in outputs (design name and coupling).
        label: String,
        /// The law.
        law: Arc<dyn CouplingLaw>,
    },
    /// A table file, known only at its poses.
    Table {
        /// Label in outputs (file name).
        label: String,
        /// The table.
        table: TableFile,
    },
}

/// A pose [rad].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// α [rad].
    pub alpha_rad: f64,
    /// θh [rad].
    pub theta_h_rad: f64,
    /// Twist [rad].
    pub twist_rad: f64,
}

/// The torques of one side at one pose [N·m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseTorques {
    /// Motor torque.
    pub motor_nm: f64,
    /// Propeller torque.
    pub propeller_nm: f64,
    /// Fork torque, where the side has one.
    pub fork_nm: Option<f64>,
}

/// Both sides at one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComparePoint {
    /// The pose.
    pub pose: Pose,
    /// Reference side.
    pub reference: PoseTorques,
    /// Candidate side.
    pub candidate: PoseTorques,
}

/// Propeller-torque peak of one curve on both sides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakCompare {
    /// α of the curve [°].
    pub alpha_deg: f64,
    /// θh of the curve [°].
    pub theta_h_deg: f64,
    /// Reference peak [N·m] and its twist [°].
    pub reference_nm: f64,
    /// Twist of the reference peak [°].
    pub reference_twist_deg: f64,
    /// Candidate peak [N·m].
    pub candidate_nm: f64,
    /// Twist of the candidate peak [°].
    pub candidate_twist_deg: f64,
    /// (candidate − reference) / reference [%].
    pub error_pct: f64,
    /// Candidate twist − reference twist [°].
    pub twist_error_deg: f64,
}

/// Secant stiffness over twist 0–5° on both sides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessCompare {
    /// α [°].
    pub alpha_deg: f64,
    /// Reference [N·m/rad].
    pub reference_nm_per_rad: f64,
    /// Candidate [N·m/rad].
    pub candidate_nm_per_rad: f64,
    /// (candidate − reference) / reference [%].
    pub error_pct: f64,
}

/// Motor-torque peak at the largest α over α = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlphaRatio {
    /// The largest α [°].
    pub alpha_deg: f64,
    /// Reference ratio.
    pub reference: f64,
    /// Candidate ratio.
    pub candidate: f64,
}

/// One θh point (or one fork-torque pose) on both sides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointCompare {
    /// α [°].
    pub alpha_deg: f64,
    /// θh [°].
    pub theta_h_deg: f64,
    /// Twist [°].
    pub twist_deg: f64,
    /// Reference [N·m].
    pub reference_nm: f64,
    /// Candidate [N·m].
    pub candidate_nm: f64,
    /// Candidate − reference [N·m].
    pub difference_nm: f64,
    /// (candidate − reference) / |reference| [%].
    pub error_pct: f64,
}

/// Every metric of a comparison (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// Reference label.
    pub reference: String,
    /// Candidate label.
    pub candidate: String,
    /// Number of poses compared.
    pub pose_count: usize,
    /// Largest |propeller torque| of the reference over the poses [N·m].
    pub reference_peak_nm: f64,
    /// RMS of the propeller-torque difference [N·m].
    pub rms_propeller_nm: f64,
    /// The same in % of `reference_peak_nm`.
    pub rms_propeller_pct: f64,
    /// Peaks at α = 0 and at the largest α.
    pub peaks: Vec<PeakCompare>,
    /// Secant stiffness 0–5° at α = 0 and at the largest α (where both poses exist).
    pub stiffness: Vec<StiffnessCompare>,
    /// Motor-torque α ratio (when there are poses at α = 0 and α ≠ 0).
    pub alpha_ratio: Option<AlphaRatio>,
    /// θh variation points.
    pub theta_h: Vec<PointCompare>,
    /// Fork torque at the α ≠ 0 poses where both sides have it.
    pub fork: Vec<PointCompare>,
    /// Every pose.
    pub points: Vec<ComparePoint>,
}

impl Comparison {
    /// Largest |fork-torque error| [%] over the poses at α (°), `None` if there are none.
    pub fn fork_worst_pct_at(&self, alpha_deg: f64) -> Option<f64> {
        self.fork
            .iter()
            .filter(|f| (f.alpha_deg - alpha_deg).abs() < 1e-6)
            .map(|f| f.error_pct.abs())
            .reduce(f64::max)
    }

    /// The peak comparison at α (°).
    pub fn peak_at(&self, alpha_deg: f64) -> Option<&PeakCompare> {
        self.peaks
            .iter()
            .find(|p| (p.alpha_deg - alpha_deg).abs() < 1e-6)
    }

    /// The stiffness comparison at α (°).
    pub fn stiffness_at(&self, alpha_deg: f64) -> Option<&StiffnessCompare> {
        self.stiffness
            .iter()
            .find(|p| (p.alpha_deg - alpha_deg).abs() < 1e-6)
    }
}

impl Side {
    /// Label in outputs.
    pub fn label(&self) -> &str {
        match self {
            Side::Law { label, .. } | Side::Table { label, .. } => label,
        }
    }

    /// The torques at `p`; `None` for a table without that pose.
    pub fn at(&self, p: &Pose) -> Option<PoseTorques> {
        match self {
            Side::Law { law, .. } => {
                let t = law.torques(&AngleState::from_twist(
                    p.twist_rad,
                    p.theta_h_rad,
                    p.alpha_rad,
                ));
                Some(PoseTorques {
                    motor_nm: t.motor_nm,
                    propeller_nm: t.propeller_nm,
                    fork_nm: Some(t.fork_nm),
                })
            }
            Side::Table { table, .. } => table
                .poses
                .iter()
                .find(|q| {
                    (q.alpha_rad - p.alpha_rad).abs() < TOL_RAD
                        && (q.theta_h_rad - p.theta_h_rad).abs() < TOL_RAD
                        && (q.twist_rad - p.twist_rad).abs() < TOL_RAD
                })
                .map(|q| PoseTorques {
                    motor_nm: q.motor_nm,
                    propeller_nm: q.propeller_nm,
                    fork_nm: q.fork_nm,
                }),
        }
    }

    /// The table's poses, if this side is a table.
    pub fn poses(&self) -> Option<Vec<Pose>> {
        match self {
            Side::Law { .. } => None,
            Side::Table { table, .. } => Some(
                table
                    .poses
                    .iter()
                    .map(|q| Pose {
                        alpha_rad: q.alpha_rad,
                        theta_h_rad: q.theta_h_rad,
                        twist_rad: q.twist_rad,
                    })
                    .collect(),
            ),
        }
    }

    /// A table file as a side.
    pub fn table(path: &Path) -> Result<Side, Error> {
        let table = read_table(path)?;
        // one torque per pose: the comparison would otherwise depend on the rows' order
        table.check_distinct_poses()?;
        Ok(Side::Table {
            label: path.file_name().map_or_else(
                || path.display().to_string(),
                |f| f.to_string_lossy().into_owned(),
            ),
            table,
        })
    }
}

/// A file given to `studies compare` is a torque table when it ends in `.csv`.
pub fn is_table_file(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"))
}

impl Side {
    /// The side of a file: a torque table (`.csv`, [`Side::table`]), or the design at `path`
    /// with the coupling law `kind`; a `reluctance` one at the mesh level `mesh` (what it
    /// solves and the level's name for the label) when given.
    pub fn from_file(
        path: &Path,
        kind: crate::model::models::CouplingKind,
        mesh: Option<(rmct_magnet::MeshLevelSpec, &str)>,
    ) -> Result<Side, Error> {
        use crate::model::models::{build_coupling, build_mesh_coupling, CouplingKind};
        if is_table_file(path) {
            return Side::table(path);
        }
        let loaded = crate::spec::design_file::load_design(path, &[])?;
        if let (Some((level, name)), CouplingKind::Reluctance) = (mesh, kind) {
            return Ok(Side::Law {
                label: format!("{} (reluctance, mesh level {name})", loaded.design.name),
                law: build_mesh_coupling(&loaded.design, level)?,
            });
        }
        Ok(Side::Law {
            label: format!("{} ({})", loaded.design.name, kind.as_str()),
            law: build_coupling(&loaded.design, kind)?,
        })
    }
}

/// The grid of a comparison whose sides are both laws.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// α [deg].
    pub alpha_deg: Vec<f64>,
    /// θh [deg].
    pub theta_h_deg: Vec<f64>,
    /// Twist step [deg] (twist from 0 to 180°/N).
    pub step_deg: f64,
}

/// The poses of a comparison: the poses of the first table among `sides`, else `grid()` (asked
/// only then) over the first law's pitch, its α within every law's range (`alpha_flag` names
/// the α list in errors).
pub fn poses_of(
    sides: &[&Side],
    grid: &dyn Fn() -> Result<Grid, Error>,
    alpha_flag: &str,
) -> Result<Vec<Pose>, Error> {
    if let Some(p) = sides.iter().find_map(|s| s.poses()) {
        return Ok(p);
    }
    let laws: Vec<&Arc<dyn CouplingLaw>> = sides
        .iter()
        .filter_map(|s| match s {
            Side::Law { law, .. } => Some(law),
            Side::Table { .. } => None,
        })
        .collect();
    let first = laws
        .first()
        .ok_or_else(|| Error::argument(alpha_flag, "a comparison needs a law or a table"))?;
    let g = grid()?;
    for &a in &g.alpha_deg {
        for law in &laws {
            crate::model::models::check_alpha_range(law.as_ref(), a.to_radians(), alpha_flag)?;
        }
    }
    grid_poses(&g.alpha_deg, &g.theta_h_deg, g.step_deg, first.pole_count())
}

/// Grid poses: every α × θh × twist from 0 to 180°/N in `step_deg` (twist 0 and 5° always in).
pub fn grid_poses(
    alphas_deg: &[f64],
    thetas_h_deg: &[f64],
    step_deg: f64,
    pole_count: u32,
) -> Result<Vec<Pose>, Error> {
    let mut twists: Vec<f64> = crate::commands::torque::twist_grid_deg(pole_count, step_deg)?
        .into_iter()
        .filter(|t| *t >= -1e-9)
        .collect();
    let half = 180.0 / pole_count as f64;
    for t in [0.0, 5.0] {
        if t <= half && !twists.iter().any(|x| (x - t).abs() < 1e-9) {
            twists.push(t);
        }
    }
    twists.sort_by(f64::total_cmp);
    let mut out = Vec::new();
    for &a in alphas_deg {
        for &h in thetas_h_deg {
            for &t in &twists {
                out.push(Pose {
                    alpha_rad: a.to_radians(),
                    theta_h_rad: h.to_radians(),
                    twist_rad: t.to_radians(),
                });
            }
        }
    }
    Ok(out)
}

fn pose_text(p: &Pose) -> String {
    format!(
        "(alpha, theta_h, twist) = ({}, {}, {}) deg",
        out_deg(p.alpha_rad),
        out_deg(p.theta_h_rad),
        out_deg(p.twist_rad)
    )
}

/// Compares `candidate` with `reference` at `poses` (each must exist on both sides).
pub fn compare(reference: &Side, candidate: &Side, poses: &[Pose]) -> Result<Comparison, Error> {
    compare_observed(reference, candidate, poses, &mut |_, _| {})
}

/// [`compare`], calling `on_pose(done, total)` after each pose is evaluated on both sides (a
/// mesh-level side takes seconds a pose: the command line shows a progress bar).
pub fn compare_observed(
    reference: &Side,
    candidate: &Side,
    poses: &[Pose],
    on_pose: &mut dyn FnMut(usize, usize),
) -> Result<Comparison, Error> {
    use rayon::prelude::*;
    // the poses are independent: evaluated in parallel a block at a time (one pose per worker),
    // collected in pose order, so the result does not depend on the thread count
    let block = rayon::current_num_threads().max(1);
    let mut points = Vec::with_capacity(poses.len());
    for chunk in poses.chunks(block) {
        let got: Vec<Result<ComparePoint, Error>> = chunk
            .par_iter()
            .map(|p| {
                let get = |s: &Side| {
                    s.at(p).ok_or_else(|| {
                        Error::Unavailable(Unavailable::MissingPose {
                            side: s.label().to_string(),
                            pose: pose_text(p),
                        })
                    })
                };
                Ok(ComparePoint {
                    pose: *p,
                    reference: get(reference)?,
                    candidate: get(candidate)?,
                })
            })
            .collect();
        for point in got {
            points.push(point?);
        }
        on_pose(points.len(), poses.len());
    }
    if points.is_empty() {
        return Err(Error::Unavailable(Unavailable::NoPose));
    }
    let n = points.len() as f64;
    let reference_peak_nm = points
        .iter()
        .map(|c| c.reference.propeller_nm.abs())
        .fold(0.0, f64::max);
    let rms_propeller_nm = (points
        .iter()
        .map(|c| (c.candidate.propeller_nm - c.reference.propeller_nm).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    let rms_propeller_pct = 100.0 * rms_propeller_nm / reference_peak_nm;
    let a_max = points
        .iter()
        .map(|c| c.pose.alpha_rad.abs())
        .fold(0.0, f64::max);
    let alphas: Vec<f64> = if a_max > TOL_RAD {
        vec![0.0, a_max]
    } else {
        vec![0.0]
    };
    let mut peaks = Vec::new();
    let mut stiffness = Vec::new();
    let mut motor_peaks = Vec::new();
    for &a in &alphas {
        let Some(curve) = curve(&points, a) else {
            motor_peaks.push(None);
            continue;
        };
        let pk = |f: &dyn Fn(&ComparePoint) -> f64| peak(&curve, f);
        let (r, rt) = pk(&|c| c.reference.propeller_nm);
        let (c, ct) = pk(&|c| c.candidate.propeller_nm);
        peaks.push(PeakCompare {
            alpha_deg: out_deg(a),
            theta_h_deg: out_deg(curve[0].pose.theta_h_rad),
            reference_nm: r,
            reference_twist_deg: out_deg(rt),
            candidate_nm: c,
            candidate_twist_deg: out_deg(ct),
            error_pct: 100.0 * (c - r) / r,
            twist_error_deg: out_deg(ct - rt),
        });
        motor_peaks.push(Some((
            pk(&|c| c.reference.motor_nm.abs()).0,
            pk(&|c| c.candidate.motor_nm.abs()).0,
        )));
        let at = |deg: f64| {
            curve
                .iter()
                .find(|c| (c.pose.twist_rad - deg.to_radians()).abs() < TOL_RAD)
        };
        if let (Some(p0), Some(p5)) = (at(0.0), at(5.0)) {
            let d = 5f64.to_radians();
            let r = (p5.reference.propeller_nm - p0.reference.propeller_nm) / d;
            let c = (p5.candidate.propeller_nm - p0.candidate.propeller_nm) / d;
            stiffness.push(StiffnessCompare {
                alpha_deg: out_deg(a),
                reference_nm_per_rad: r,
                candidate_nm_per_rad: c,
                error_pct: 100.0 * (c - r) / r,
            });
        }
    }
    let alpha_ratio = match (motor_peaks.first(), motor_peaks.get(1)) {
        (Some(Some((r0, c0))), Some(Some((r1, c1)))) => Some(AlphaRatio {
            alpha_deg: out_deg(a_max),
            reference: r1 / r0,
            candidate: c1 / c0,
        }),
        _ => None,
    };
    Ok(Comparison {
        reference: reference.label().to_string(),
        candidate: candidate.label().to_string(),
        pose_count: points.len(),
        reference_peak_nm,
        rms_propeller_nm,
        rms_propeller_pct,
        peaks,
        stiffness,
        alpha_ratio,
        theta_h: theta_h_points(&points, a_max),
        fork: fork_points(&points),
        points,
    })
}

fn point(c: &ComparePoint, r: f64, k: f64) -> PointCompare {
    PointCompare {
        alpha_deg: out_deg(c.pose.alpha_rad),
        theta_h_deg: out_deg(c.pose.theta_h_rad),
        twist_deg: out_deg(c.pose.twist_rad),
        reference_nm: r,
        candidate_nm: k,
        difference_nm: k - r,
        error_pct: 100.0 * (k - r) / r.abs(),
    }
}

/// The curve at |α| = `a` and the θh nearest 0 (twist ≥ 0, sorted by twist), ≥ 3 poses.
fn curve(points: &[ComparePoint], a: f64) -> Option<Vec<ComparePoint>> {
    let at_a: Vec<&ComparePoint> = points
        .iter()
        .filter(|c| (c.pose.alpha_rad.abs() - a).abs() < TOL_RAD)
        .collect();
    let h = at_a
        .iter()
        .map(|c| c.pose.theta_h_rad)
        .min_by(|x, y| x.abs().total_cmp(&y.abs()))?;
    let mut out: Vec<ComparePoint> = at_a
        .into_iter()
        .filter(|c| (c.pose.theta_h_rad - h).abs() < TOL_RAD && c.pose.twist_rad >= -TOL_RAD)
        .copied()
        .collect();
    out.sort_by(|x, y| x.pose.twist_rad.total_cmp(&y.pose.twist_rad));
    (out.len() >= 3).then_some(out)
}

/// Largest value of `f` on `curve` and its twist, refined by the parabola through the largest
/// sample and its neighbours (when both exist and are equally spaced).
fn peak(curve: &[ComparePoint], f: &dyn Fn(&ComparePoint) -> f64) -> (f64, f64) {
    let v: Vec<f64> = curve.iter().map(f).collect();
    let m = (0..v.len())
        .max_by(|&i, &j| v[i].total_cmp(&v[j]))
        .unwrap_or(0);
    let x = |i: usize| curve[i].pose.twist_rad;
    if m == 0 || m + 1 == v.len() {
        return (v[m], x(m));
    }
    let (h0, h1) = (x(m) - x(m - 1), x(m + 1) - x(m));
    let curv = v[m - 1] - 2.0 * v[m] + v[m + 1];
    if (h0 - h1).abs() > 1e-6 * h0 || curv >= 0.0 {
        return (v[m], x(m));
    }
    let s = 0.5 * (v[m - 1] - v[m + 1]) / curv;
    (v[m] - 0.25 * (v[m - 1] - v[m + 1]) * s, x(m) + s * h0)
}

/// At |α| = `a_max`: the poses of the twist nearest 10° among those where θh varies.
fn theta_h_points(points: &[ComparePoint], a_max: f64) -> Vec<PointCompare> {
    let at: Vec<&ComparePoint> = points
        .iter()
        .filter(|c| a_max > TOL_RAD && (c.pose.alpha_rad.abs() - a_max).abs() < TOL_RAD)
        .collect();
    let varies = |t: f64| {
        let mut hs: Vec<f64> = at
            .iter()
            .filter(|c| (c.pose.twist_rad - t).abs() < TOL_RAD)
            .map(|c| c.pose.theta_h_rad)
            .collect();
        hs.dedup_by(|x, y| (*x - *y).abs() < TOL_RAD);
        hs.len() >= 2
    };
    let target = 10f64.to_radians();
    let Some(twist) = at
        .iter()
        .map(|c| c.pose.twist_rad)
        .filter(|&t| varies(t))
        .min_by(|x, y| (x - target).abs().total_cmp(&(y - target).abs()))
    else {
        return Vec::new();
    };
    let mut out: Vec<PointCompare> = at
        .iter()
        .filter(|c| (c.pose.twist_rad - twist).abs() < TOL_RAD)
        .map(|c| point(c, c.reference.propeller_nm, c.candidate.propeller_nm))
        .collect();
    out.sort_by(|x, y| x.theta_h_deg.total_cmp(&y.theta_h_deg));
    out
}

fn fork_points(points: &[ComparePoint]) -> Vec<PointCompare> {
    points
        .iter()
        .filter(|c| c.pose.alpha_rad.abs() > TOL_RAD)
        .filter_map(|c| match (c.reference.fork_nm, c.candidate.fork_nm) {
            (Some(r), Some(k)) => Some(point(c, r, k)),
            _ => None,
        })
        .collect()
}

/// A design's coupling law (`kind`) against a table file, at the table's poses: the call the
/// acceptance tests make.
pub fn compare_design_with_table(
    table: &Path,
    design: &Path,
    kind: crate::model::models::CouplingKind,
) -> Result<Comparison, Error> {
    let reference = Side::table(table)?;
    let candidate = Side::from_file(design, kind, None)?;
    let poses = poses_of(
        &[&reference, &candidate],
        &|| unreachable!("a table side"),
        "",
    )?;
    compare(&reference, &candidate, &poses)
}
