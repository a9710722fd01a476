//! From a list of poses to a tensor grid: checks (finite, no duplicate, one tensor grid,
//! sorted rows, enough nodes per period) and the symmetry extensions.
//!
//! Accepted shapes (P = 2π/N, the twist and θh period):
//! - **α**: nodes 0 = α_0 < α_1 < … < α_max < 90°. Negative α follows from the symmetry of an
//!   even-N coupling under a half turn about z0: U(θm, θh, −α) = U(θm, θh, α), so motor and
//!   propeller torques are even in α and the fork torque odd.
//! - **θh**: a single node (the law is then θh-independent: exact at α = 0, an approximation at
//!   α ≠ 0 that drops the nonhomokinetic θh variation), or at least 4 nodes covering one period
//!   (a last node at first + P is a repeat: the two are averaged).
//! - **twist**: at least 4 nodes covering one period (a repeat at first + P is averaged), or,
//!   when θh has a single node at 0 or P/2 (mod P), the half period [0, P/2] (both ends given,
//!   at least 3 nodes), extended by the mirror symmetry T(−δ, −θh, α) = −T(δ, θh, α) for the
//!   motor and propeller torques and F(−δ, −θh, α) = F(δ, θh, α) for the fork torque. At θh ≡ 0
//!   and θh ≡ P/2, −θh ≡ θh, so the mirror stays in the slice.
//! - A "period" is covered when no gap between consecutive nodes, including the closing gap from
//!   the last node to first + P, is wider than the widest interior gap.

use crate::error::Error;
use crate::TablePose;
use std::f64::consts::PI;

/// Two coordinates closer than this are the same node [rad] (5.7e-8°).
pub const NODE_TOL_RAD: f64 = 1e-9;
/// Most α or θh nodes a table may have.
pub const MAX_NODES: usize = 64;
/// Most twist nodes per (α, θh) slice a table may have (as given, before a half-period mirror):
/// 0.0055° steps at N = 2, far finer than any field solution; the twist splines cost O(n) each
/// (`crate::spline`), so a slice of this size is set up in milliseconds.
pub const MAX_TWIST_NODES: usize = 65_536;

/// Largest |torque| a table may hold [N·m]: 10³ times the largest coupling a design may
/// describe (eq. 15's amplitude is bounded by 10³ N·m), and far below where the splines'
/// sums of node values could overflow.
pub const MAX_TORQUE_NM: f64 = 1e6;

/// A node of the full grid: which source nodes it averages, and the sign for odd columns.
pub(crate) type NodeSource = Vec<(usize, f64)>;

/// The validated grid: node coordinates and, per full node, its source nodes.
#[derive(Debug, Clone)]
pub(crate) struct Grid {
    pub alpha_rad: Vec<f64>,
    pub theta_h_rad: Vec<f64>,
    pub theta_src: Vec<NodeSource>,
    pub twist_rad: Vec<f64>,
    pub twist_src: Vec<NodeSource>,
    /// Source rows: row index of (α i, source θh j, source twist k).
    pub rows: Vec<Vec<Vec<usize>>>,
    /// Whether the twist was mirrored from a half period.
    pub half_period: bool,
}

fn deg(x: f64) -> String {
    let d = x.to_degrees();
    let r = (d * 1e6).round() / 1e6;
    format!("{r}")
}

fn list(xs: &[f64]) -> String {
    if xs.len() > 8 {
        let head: Vec<String> = xs[..3].iter().map(|x| deg(*x)).collect();
        format!(
            "[{}, …, {}] deg ({} nodes)",
            head.join(", "),
            deg(xs[xs.len() - 1]),
            xs.len()
        )
    } else {
        let all: Vec<String> = xs.iter().map(|x| deg(*x)).collect();
        format!("[{}] deg", all.join(", "))
    }
}

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= NODE_TOL_RAD
}

fn same_nodes(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| same(*x, *y))
}

/// Checks every value, then groups the rows into the grid.
pub(crate) fn build_grid(poses: &[TablePose], pole_count: u32) -> Result<Grid, Error> {
    if !(2..=24).contains(&pole_count) || !pole_count.is_multiple_of(2) {
        return Err(Error::PoleCount(pole_count));
    }
    if poses.is_empty() {
        return Err(Error::Empty);
    }
    let has_fork = poses[0].fork_nm.is_some();
    for (row, p) in poses.iter().enumerate() {
        let cols: [(&'static str, f64); 5] = [
            ("alpha_deg", p.alpha_rad),
            ("theta_h_deg", p.theta_h_rad),
            ("twist_deg", p.twist_rad),
            ("motor_torque_nm", p.motor_nm),
            ("propeller_torque_nm", p.propeller_nm),
        ];
        for (column, value) in cols {
            if !value.is_finite() {
                return Err(Error::NonFinite { row, column, value });
            }
        }
        match p.fork_nm {
            Some(value) if !value.is_finite() => {
                return Err(Error::NonFinite {
                    row,
                    column: "fork_torque_nm",
                    value,
                })
            }
            f if f.is_some() != has_fork => {
                return Err(Error::Coverage {
                    row,
                    column: "fork_torque_nm",
                    message: "given on some rows only".into(),
                })
            }
            _ => {}
        }
        let torques = [
            ("motor_torque_nm", Some(p.motor_nm)),
            ("propeller_torque_nm", Some(p.propeller_nm)),
            ("fork_torque_nm", p.fork_nm),
        ];
        for (column, value) in torques {
            if let Some(value) = value.filter(|v| v.abs() > MAX_TORQUE_NM) {
                return Err(Error::Magnitude {
                    row,
                    column,
                    value,
                    max: MAX_TORQUE_NM,
                });
            }
        }
    }
    let key = |p: &TablePose| (p.alpha_rad, p.theta_h_rad, p.twist_rad);
    let cmp = |a: (f64, f64, f64), b: (f64, f64, f64)| {
        let c = |x: f64, y: f64| {
            if same(x, y) {
                std::cmp::Ordering::Equal
            } else {
                x.total_cmp(&y)
            }
        };
        c(a.0, b.0).then(c(a.1, b.1)).then(c(a.2, b.2))
    };
    // duplicates, in any row order
    let mut order: Vec<usize> = (0..poses.len()).collect();
    order.sort_by(|&i, &j| cmp(key(&poses[i]), key(&poses[j])).then(i.cmp(&j)));
    for w in order.windows(2) {
        if cmp(key(&poses[w[0]]), key(&poses[w[1]])).is_eq() {
            return Err(Error::Duplicate {
                row: w[0].max(w[1]),
                first: w[0].min(w[1]),
            });
        }
    }
    // group (in sorted order) into α → θh → twist
    let mut alpha: Vec<f64> = Vec::new();
    let mut groups: Vec<Vec<(f64, Vec<usize>)>> = Vec::new();
    for &r in &order {
        let p = &poses[r];
        if alpha.last().is_none_or(|a| !same(*a, p.alpha_rad)) {
            alpha.push(p.alpha_rad);
            groups.push(Vec::new());
        }
        let g = groups.last_mut().expect("pushed");
        if g.last().is_none_or(|(h, _)| !same(*h, p.theta_h_rad)) {
            g.push((p.theta_h_rad, Vec::new()));
        }
        g.last_mut().expect("pushed").1.push(r);
    }
    let first_row = |rows: &[usize]| *rows.iter().min().expect("non-empty slice");
    let twist_of = |rows: &[usize]| rows.iter().map(|&r| poses[r].twist_rad).collect::<Vec<_>>();
    let period = 2.0 * PI / pole_count as f64;

    // α coverage
    let r0 = first_row(&groups[0][0].1);
    if !same(alpha[0], 0.0) {
        return Err(Error::Coverage {
            row: r0,
            column: "alpha_deg",
            message: format!(
                "the first alpha node must be 0 (negative alpha follows by symmetry), got {} deg",
                deg(alpha[0])
            ),
        });
    }
    alpha[0] = 0.0;
    let a_max = *alpha.last().expect("non-empty");
    if a_max >= PI / 2.0 || alpha.len() > MAX_NODES {
        return Err(Error::Coverage {
            row: first_row(&groups.last().expect("non-empty")[0].1),
            column: "alpha_deg",
            message: format!(
                "alpha nodes must be below 90 deg and at most {MAX_NODES}, got {}",
                list(&alpha)
            ),
        });
    }

    // θh and twist nodes of the first slice, then every slice against them
    let theta0: Vec<f64> = groups[0].iter().map(|(h, _)| *h).collect();
    let twist0 = twist_of(&groups[0][0].1);
    let (theta_h_rad, theta_src) = theta_nodes(&theta0, period, r0)?;
    let half_ok = theta0.len() == 1 && {
        let m = theta0[0].rem_euclid(period / 2.0);
        same(m, 0.0) || same(m, period / 2.0)
    };
    let (twist_rad, twist_src, half_period) = twist_nodes(&twist0, period, half_ok, r0)?;
    for (i, g) in groups.iter().enumerate() {
        let thetas: Vec<f64> = g.iter().map(|(h, _)| *h).collect();
        if !same_nodes(&thetas, &theta0) {
            return Err(Error::Ragged {
                row: first_row(&g[0].1),
                message: format!(
                    "alpha = {} deg has theta_h nodes {}, alpha = 0 deg has {}",
                    deg(alpha[i]),
                    list(&thetas),
                    list(&theta0)
                ),
            });
        }
        for (h, rows) in g {
            let tw = twist_of(rows);
            if !same_nodes(&tw, &twist0) {
                return Err(Error::Ragged {
                    row: first_row(rows),
                    message: format!(
                        "alpha = {} deg, theta_h = {} deg has twist nodes {}, alpha = 0 deg, theta_h = {} deg has {}",
                        deg(alpha[i]),
                        deg(*h),
                        list(&tw),
                        deg(theta0[0]),
                        list(&twist0)
                    ),
                });
            }
        }
    }
    // file order must be the sorted order
    for r in 1..poses.len() {
        let (a, b) = (key(&poses[r - 1]), key(&poses[r]));
        if cmp(a, b).is_gt() {
            let column = if !same(a.0, b.0) {
                "alpha_deg"
            } else if !same(a.1, b.1) {
                "theta_h_deg"
            } else {
                "twist_deg"
            };
            return Err(Error::Unsorted { row: r, column });
        }
    }
    let rows = groups
        .into_iter()
        .map(|g| g.into_iter().map(|(_, rows)| rows).collect())
        .collect();
    Ok(Grid {
        alpha_rad: alpha,
        theta_h_rad,
        theta_src,
        twist_rad,
        twist_src,
        rows,
        half_period,
    })
}

/// Checks that `x` covers one period: span below P, no gap wider than the widest interior one.
/// Returns the nodes with a repeat at first + P merged into the first.
fn periodic_nodes(
    x: &[f64],
    period: f64,
    row: usize,
    column: &'static str,
    what: &str,
) -> Result<(Vec<f64>, Vec<NodeSource>), Error> {
    let mut nodes: Vec<f64> = x.to_vec();
    let mut src: Vec<NodeSource> = (0..x.len()).map(|i| vec![(i, 1.0)]).collect();
    let span = x[x.len() - 1] - x[0];
    if same(span, period) && x.len() > 1 {
        nodes.pop();
        src.pop();
        src[0].push((x.len() - 1, 1.0));
    } else if span > period {
        return Err(Error::Coverage {
            row,
            column,
            message: format!(
                "{what} nodes {} span more than one period (360/N = {} deg)",
                list(x),
                deg(period)
            ),
        });
    }
    if nodes.len() < 4 {
        return Err(Error::Coverage {
            row,
            column,
            message: format!(
                "{} {what} point(s) per period {}, need at least 4 (period 360/N = {} deg)",
                nodes.len(),
                list(x),
                deg(period)
            ),
        });
    }
    let widest = nodes.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    let closing = nodes[0] + period - nodes[nodes.len() - 1];
    if closing > widest * (1.0 + 1e-6) + NODE_TOL_RAD {
        return Err(Error::Coverage {
            row,
            column,
            message: format!(
                "{what} nodes {} leave a gap of {} deg to the next period (widest step {} deg): cover a full period of 360/N = {} deg",
                list(x),
                deg(closing),
                deg(widest),
                deg(period)
            ),
        });
    }
    Ok((nodes, src))
}

fn theta_nodes(x: &[f64], period: f64, row: usize) -> Result<(Vec<f64>, Vec<NodeSource>), Error> {
    if x.len() == 1 {
        return Ok((x.to_vec(), vec![vec![(0, 1.0)]]));
    }
    if x.len() > MAX_NODES {
        return Err(Error::Coverage {
            row,
            column: "theta_h_deg",
            message: format!("at most {MAX_NODES} theta_h nodes, got {}", x.len()),
        });
    }
    periodic_nodes(x, period, row, "theta_h_deg", "theta_h")
}

fn twist_nodes(
    x: &[f64],
    period: f64,
    half_ok: bool,
    row: usize,
) -> Result<(Vec<f64>, Vec<NodeSource>, bool), Error> {
    let n = x.len();
    if n > MAX_TWIST_NODES {
        return Err(Error::Coverage {
            row,
            column: "twist_deg",
            message: format!("at most {MAX_TWIST_NODES} twist nodes per slice, got {n}"),
        });
    }
    let half = period / 2.0;
    if half_ok && n >= 3 && same(x[0], 0.0) && same(x[n - 1], half) {
        // mirror (0, P/2) to (−P/2, 0); the node P/2 ≡ −P/2 is kept once, as given
        let mut nodes = Vec::with_capacity(2 * n - 2);
        let mut src = Vec::with_capacity(2 * n - 2);
        for k in (1..n - 1).rev() {
            nodes.push(-x[k]);
            src.push(vec![(k, -1.0)]);
        }
        for (k, &t) in x.iter().enumerate() {
            nodes.push(t);
            src.push(vec![(k, 1.0)]);
        }
        nodes[n - 2] = 0.0;
        let (nodes, _) = periodic_nodes(&nodes, period, row, "twist_deg", "twist")?;
        return Ok((nodes, src, true));
    }
    let (nodes, src) = periodic_nodes(x, period, row, "twist_deg", "twist").map_err(|e| match e {
        Error::Coverage {
            row,
            column,
            message,
        } if x[n - 1] - x[0] <= half + NODE_TOL_RAD => Error::Coverage {
            row,
            column,
            message: format!(
                "{message}; or half a period [0, {}] deg at a single theta_h of 0 or {} deg (mirror symmetry)",
                deg(half),
                deg(half)
            ),
        },
        e => e,
    })?;
    Ok((nodes, src, false))
}
