//! [`TableLaw`]: the coupling law interpolated from a table.

use crate::error::Error;
use crate::grid::{build_grid, Grid, MAX_NODES};
use crate::spline::{Segment, Spline};
use crate::TablePose;
use rmct_core::{AngleState, CouplingLaw, CouplingTorques};
use std::sync::atomic::{AtomicU64, Ordering};

/// Queries with |α| above the table's range, clamped to it (see [`TableLaw::out_of_range`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OutOfRange {
    /// How many queries were clamped.
    pub queries: u64,
    /// The largest |α| asked for [rad] (0 when none).
    pub worst_alpha_rad: f64,
}

/// Node values and second derivatives along twist of one (α, θh) slice.
#[derive(Debug, Clone)]
struct Slice {
    motor: [Vec<f64>; 2],
    propeller: [Vec<f64>; 2],
    fork: [Vec<f64>; 2],
    /// ∫ from the first twist node to each node of (T_h − mean) [J].
    cumulative_j: Vec<f64>,
    /// Mean propeller torque over the period [N·m].
    mean_nm: f64,
    /// The integral at twist 0 (so that U = 0 at twist 0) [J].
    at_zero_j: f64,
}

/// A coupling law interpolated from a table of torques (name `table`).
///
/// **Interpolation** (tensor product, every factor linear in the node values):
/// - twist δ: periodic cubic spline of period P = 2π/N;
/// - θh: periodic cubic spline of period P, or constant for a single-θh table;
/// - α: natural cubic spline in u = α² (linear in α² for two α nodes) for the motor and
///   propeller torques, smooth even functions of α; for the fork torque, odd in α and zero at
///   α = 0 by symmetry, a natural cubic spline in α through the odd extension of the nodes
///   (−α_max … α_max), which is odd itself (linear in α for two α nodes, consistent with an
///   energy linear in α²).
///
/// The law reproduces the table at its nodes (to rounding). Between nodes its error is the
/// splines': (5/384)·h⁴·max|∂⁴T| per periodic direction (docs/models.md gives the numbers).
///
/// **Range.** |α| above the largest α node is outside the table: [`CouplingLaw::max_alpha_rad`]
/// says so, so that the callers (the study edge) refuse such runs up front; a query there all the
/// same (a servo overshooting the last node) is evaluated at the clamped |α| and counted
/// ([`TableLaw::out_of_range`]).
///
/// **Energy.** U(δ, θh, α) = ∫₀^δ (T_h − T̄_h) dδ′, the interpolated propeller torque integrated
/// over twist at fixed θh and α (T̄_h its mean over a period, zero for a table of a conservative
/// field). The table's three torques come from independent solutions, not from U, so the law is
/// **not** energy-consistent ([`CouplingLaw::energy_consistent`] is false).
#[derive(Debug)]
pub struct TableLaw {
    pole_count: u32,
    alpha: Spline,
    /// Natural spline in α over the odd extension −α_max..α_max of the α nodes (fork torque).
    alpha_odd: Option<Spline>,
    theta: Option<Spline>,
    twist: Spline,
    slices: Vec<Slice>,
    has_fork: bool,
    half_period: bool,
    alpha_max_rad: f64,
    clamped: AtomicU64,
    worst_bits: AtomicU64,
}

impl TableLaw {
    /// The law of `poses` (any row order is checked, see [`crate::grid`] for the shapes
    /// accepted) for an N = `pole_count` coupling.
    pub fn new(poses: &[TablePose], pole_count: u32) -> Result<Self, Error> {
        let g: Grid = build_grid(poses, pole_count)?;
        let period = 2.0 * std::f64::consts::PI / pole_count as f64;
        let twist = Spline::periodic(g.twist_rad.clone(), period);
        let theta =
            (g.theta_h_rad.len() > 1).then(|| Spline::periodic(g.theta_h_rad.clone(), period));
        let alpha = Spline::natural(g.alpha_rad.iter().map(|a| a * a).collect());
        let na = g.alpha_rad.len();
        let alpha_odd = (na > 1).then(|| {
            let mut x: Vec<f64> = g.alpha_rad[1..].iter().rev().map(|a| -a).collect();
            x.extend_from_slice(&g.alpha_rad);
            Spline::natural(x)
        });
        let has_fork = poses[0].fork_nm.is_some();
        let mut slices = Vec::with_capacity(g.alpha_rad.len() * g.theta_h_rad.len());
        for (i, rows_i) in g.rows.iter().enumerate() {
            for tsrc in &g.theta_src {
                // average over the source θh nodes (a repeat) and source twist nodes
                let column = |get: &dyn Fn(&TablePose) -> f64, odd: bool| -> Vec<f64> {
                    g.twist_src
                        .iter()
                        .map(|ksrc| {
                            let mut acc = 0.0;
                            let mut count = 0.0;
                            for &(j, _) in tsrc {
                                for &(k, sign) in ksrc {
                                    let v = get(&poses[rows_i[j][k]]);
                                    acc += if odd { sign * v } else { v };
                                    count += 1.0;
                                }
                            }
                            acc / count
                        })
                        .collect()
                };
                let motor = column(&|p| p.motor_nm, true);
                let propeller = column(&|p| p.propeller_nm, true);
                // zero at α = 0 by symmetry (the table's values there are not used)
                let fork = if i == 0 {
                    vec![0.0; g.twist_rad.len()]
                } else {
                    column(&|p| p.fork_nm.unwrap_or(0.0), false)
                };
                slices.push(Slice::new(&twist, motor, propeller, fork, period));
            }
        }
        Ok(Self {
            pole_count,
            alpha,
            alpha_odd,
            theta,
            twist,
            slices,
            has_fork,
            half_period: g.half_period,
            alpha_max_rad: *g.alpha_rad.last().expect("non-empty"),
            clamped: AtomicU64::new(0),
            worst_bits: AtomicU64::new(0),
        })
    }

    /// Whether the table gives the fork torque (otherwise `fork_nm` is 0).
    pub fn has_fork_torque(&self) -> bool {
        self.has_fork
    }

    /// Whether the twist was given over half a period and mirrored.
    pub fn half_period(&self) -> bool {
        self.half_period
    }

    /// Whether the table has a single θh node (the law is θh-independent).
    pub fn theta_h_independent(&self) -> bool {
        self.theta.is_none()
    }

    /// The α nodes [rad].
    pub fn alpha_nodes_rad(&self) -> Vec<f64> {
        self.alpha.nodes().iter().map(|u| u.sqrt()).collect()
    }

    /// Queries clamped to the α range so far.
    pub fn out_of_range(&self) -> OutOfRange {
        OutOfRange {
            queries: self.clamped.load(Ordering::Relaxed),
            worst_alpha_rad: f64::from_bits(self.worst_bits.load(Ordering::Relaxed)),
        }
    }

    /// (motor, propeller, fork, energy) at `s`.
    fn eval(&self, s: &AngleState, energy: bool) -> [f64; 4] {
        let mut a = s.alpha_rad.abs();
        if a > self.alpha_max_rad * (1.0 + 1e-12) {
            self.clamped.fetch_add(1, Ordering::Relaxed);
            // positive floats order like their bits
            self.worst_bits.fetch_max(a.to_bits(), Ordering::Relaxed);
            a = self.alpha_max_rad;
        }
        let sign = if s.alpha_rad < 0.0 { -1.0 } else { 1.0 };
        let mut wa = [0.0; MAX_NODES];
        let na = self.alpha.len();
        self.alpha.weights(a * a, &mut wa);
        // odd weights of the fork torque: w(|α|, α_i) − w(|α|, −α_i), node i ↔ index n−1 ± i
        let mut wf = [0.0; MAX_NODES];
        if let Some(odd) = &self.alpha_odd {
            let mut w = [0.0; 2 * MAX_NODES];
            odd.weights(a, &mut w);
            for i in 1..na {
                wf[i] = w[na - 1 + i] - w[na - 1 - i];
            }
        }
        let mut wt = [0.0; MAX_NODES];
        let nt = match &self.theta {
            Some(t) => {
                t.weights(s.theta_h_rad, &mut wt);
                t.len()
            }
            None => {
                wt[0] = 1.0;
                1
            }
        };
        let twist = s.twist_rad();
        let seg = self.twist.locate(twist);
        let mut out = [0.0; 4];
        for (i, (&w_a, &w_f)) in wa[..na].iter().zip(&wf[..na]).enumerate() {
            for (j, &w_t) in wt[..nt].iter().enumerate() {
                let sl = &self.slices[i * nt + j];
                let w = w_a * w_t;
                if w_f != 0.0 && self.has_fork {
                    out[2] += w_f * w_t * seg.value(&sl.fork[0], &sl.fork[1]);
                }
                if w == 0.0 {
                    continue;
                }
                out[0] += w * seg.value(&sl.motor[0], &sl.motor[1]);
                out[1] += w * seg.value(&sl.propeller[0], &sl.propeller[1]);
                if energy {
                    out[3] += w * (sl.integral(&seg) - sl.at_zero_j);
                }
            }
        }
        out[2] *= sign;
        out
    }
}

impl Slice {
    fn new(
        twist: &Spline,
        motor: Vec<f64>,
        propeller: Vec<f64>,
        fork: Vec<f64>,
        period: f64,
    ) -> Self {
        let pair = |y: Vec<f64>| {
            let m = twist.second_derivatives(&y);
            [y, m]
        };
        let (motor, propeller, fork) = (pair(motor), pair(propeller), pair(fork));
        let x = twist.nodes();
        let n = x.len();
        // integrals of the full segments
        let seg_int: Vec<f64> = (0..n)
            .map(|k| {
                let mut s = twist.locate(x[k]);
                s.a = 0.0;
                s.b = 1.0;
                s.partial_integral(&propeller[0], &propeller[1])
            })
            .collect();
        let total: f64 = seg_int.iter().sum();
        let mean_nm = total / period;
        let mut cumulative_j = vec![0.0; n];
        for k in 1..n {
            cumulative_j[k] = cumulative_j[k - 1] + seg_int[k - 1] - mean_nm * (x[k] - x[k - 1]);
        }
        let mut s = Self {
            motor,
            propeller,
            fork,
            cumulative_j,
            mean_nm,
            at_zero_j: 0.0,
        };
        s.at_zero_j = s.integral(&twist.locate(0.0));
        s
    }

    /// ∫ from the first twist node to δ of (T_h − mean), periodic in δ; `seg` locates δ.
    fn integral(&self, seg: &Segment) -> f64 {
        let p = &self.propeller;
        // δ wrapped into the segment is x_k0 + b·h
        self.cumulative_j[seg.k0] + seg.partial_integral(&p[0], &p[1])
            - self.mean_nm * seg.b * seg.h
    }
}

impl CouplingLaw for TableLaw {
    fn name(&self) -> &str {
        rmct_core::Named::name(&rmct_core::CouplingKind::Table)
    }

    fn pole_count(&self) -> u32 {
        self.pole_count
    }

    fn torques(&self, s: &AngleState) -> CouplingTorques {
        let [motor_nm, propeller_nm, fork_nm, _] = self.eval(s, false);
        CouplingTorques {
            motor_nm,
            propeller_nm,
            fork_nm,
            rotor_force_n: [0.0; 3],
        }
    }

    fn energy_j(&self, s: &AngleState) -> f64 {
        self.eval(s, true)[3]
    }

    fn energy_consistent(&self) -> bool {
        false
    }

    fn max_alpha_rad(&self) -> Option<f64> {
        Some(self.alpha_max_rad)
    }
}
