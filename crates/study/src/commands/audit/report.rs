//! `audit.md`: the error of the fast network against the mesh level (the reference), as
//! percentiles over the designs that both levels evaluated.
//!
//! Error of a design: 100·(network − mesh)/|mesh| [%] for the torques and stiffnesses, network −
//! mesh [deg] for the pull-out twist; percentiles are nearest-rank over |error|. The pass share
//! counts the designs within the tolerance of the network's acceptance (stiffness 15 %, slip
//! torque 10 %, fork torque 20 %, θh ripple 0.02 N·m or 20 %). The sign over the half period is
//! reported per level: the count of designs of one sign, and the percentiles of the largest
//! reversal with the count above the study runner's tolerance
//! ([`REVERSAL_TOLERANCE`], 5 % of the peak).

use super::{Audit, AuditRow, QUANTITIES};
use crate::model::static_check::REVERSAL_TOLERANCE;
use rmct_core::Named;

/// Nearest-rank percentile `p` (0–100) of sorted values.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let k = ((p / 100.0 * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[k - 1]
}

/// (unit of the error, tolerance test on (network, mesh)) of quantity `q`.
/// A tolerance test on (network, mesh).
type Tolerance = fn(f64, f64) -> bool;

fn rule(q: &str) -> (&'static str, Option<Tolerance>) {
    fn rel(n: f64, m: f64) -> f64 {
        (n - m).abs() / m.abs()
    }
    match q {
        "stiffness_a0_nm_per_rad" | "stiffness_a30_nm_per_rad" => {
            ("%", Some(|n, m| rel(n, m) <= 0.15))
        }
        "slip_torque_nm" => ("%", Some(|n, m| rel(n, m) <= 0.10)),
        "fork_torque_a30_nm" => ("%", Some(|n, m| rel(n, m) <= 0.20)),
        "theta_h_ripple_a30_nm" => ("%", Some(|n, m| (n - m).abs() <= 0.02 || rel(n, m) <= 0.20)),
        "pullout_twist_deg" => ("deg", None),
        _ => ("", None),
    }
}

/// The text of `audit.md`.
pub fn audit_markdown(a: &Audit, rows: &[AuditRow]) -> String {
    let ok: Vec<&AuditRow> = rows.iter().filter(|r| r.error.is_none()).collect();
    let mut s = format!(
        "# Fidelity audit `{}`\n\nFast reluctance network against the mesh level (`{}` mesh, the reference) on a Latin hypercube of {} designs (seed {}); {} evaluated at both levels, {} failed (`audit.csv`, column `error`).\n\n",
        a.name,
        a.mesh.name(),
        rows.len(),
        a.seed,
        ok.len(),
        rows.len() - ok.len()
    );
    s.push_str("| quantity | error unit | p50 | p90 | p95 | max | within tolerance |\n|---|---|---|---|---|---|---|\n");
    for (qi, q) in QUANTITIES.iter().enumerate() {
        if *q == "one_sign_a0" || *q == "reversal_a0_pct" {
            continue;
        }
        let (unit, tol) = rule(q);
        let mut errs: Vec<f64> = ok
            .iter()
            .map(|r| r.values[qi])
            .filter(|(n, m)| n.is_finite() && m.is_finite())
            .map(|(n, m)| {
                if unit == "deg" {
                    (n - m).abs()
                } else {
                    100.0 * (n - m).abs() / m.abs()
                }
            })
            .filter(|e| e.is_finite())
            .collect();
        errs.sort_by(f64::total_cmp);
        let pass = tol.map_or("–".to_string(), |t| {
            let k = ok
                .iter()
                .filter(|r| t(r.values[qi].0, r.values[qi].1))
                .count();
            format!(
                "{k} / {} ({:.1} %)",
                ok.len(),
                100.0 * k as f64 / ok.len().max(1) as f64
            )
        });
        s.push_str(&format!(
            "| `{q}` | {unit} | {:.1} | {:.1} | {:.1} | {:.1} | {pass} |\n",
            percentile(&errs, 50.0),
            percentile(&errs, 90.0),
            percentile(&errs, 95.0),
            percentile(&errs, 100.0),
        ));
    }
    let qi = QUANTITIES
        .iter()
        .position(|q| *q == "one_sign_a0")
        .expect("listed");
    let net = ok.iter().filter(|r| r.values[qi].0 == 1.0).count();
    let mesh = ok.iter().filter(|r| r.values[qi].1 == 1.0).count();
    s.push_str(&format!(
        "\nPropeller torque of one sign over the half period at α = 0 (8 twists): {net} / {n} designs with the fast network, {mesh} / {n} at the mesh level.\n",
        n = ok.len()
    ));
    let ri = QUANTITIES
        .iter()
        .position(|q| *q == "reversal_a0_pct")
        .expect("listed");
    let level = |pick: fn(&(f64, f64)) -> f64| {
        let mut v: Vec<f64> = ok
            .iter()
            .map(|r| pick(&r.values[ri]))
            .filter(|v| v.is_finite())
            .collect();
        v.sort_by(f64::total_cmp);
        let over = v
            .iter()
            .filter(|&&x| x > 100.0 * REVERSAL_TOLERANCE)
            .count();
        format!(
            "p50 {:.1}, p90 {:.1}, max {:.1} %; above {:.0} % on {over}",
            percentile(&v, 50.0),
            percentile(&v, 90.0),
            percentile(&v, 100.0),
            100.0 * REVERSAL_TOLERANCE
        )
    };
    s.push_str(&format!(
        "Largest reversal at those twists, in % of the largest |T_h| there: fast network {}; mesh level {}.\n",
        level(|p| p.0),
        level(|p| p.1)
    ));
    s
}

#[cfg(test)]
mod tests {
    use super::percentile;

    #[test]
    fn nearest_rank_percentiles() {
        let v: Vec<f64> = (1..=20).map(f64::from).collect();
        assert_eq!(percentile(&v, 50.0), 10.0);
        assert_eq!(percentile(&v, 95.0), 19.0);
        assert_eq!(percentile(&v, 100.0), 20.0);
        assert_eq!(percentile(&v, 0.0), 1.0);
        assert!(percentile(&[], 50.0).is_nan());
    }
}
