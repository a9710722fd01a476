//! `summary.md`: counts, then the best three design points for each metric that has a
//! direction (ties broken by point index, so the text is deterministic). Headers carry their
//! units and values 4 significant digits ([`super::labels`]); `results.csv` keeps every digit.
//! `torque_ripple_pct` ranks only rows at α ≠ 0: at α = 0 the coupling does not depend on θh
//! (axial symmetry), so its ripple is 0 by symmetry, not by design.

use super::labels::{label, param4, sig4};
use super::table::ResultsTable;
use crate::model::metrics::Metric;

/// Number of designs listed per metric.
pub const BEST_PER_METRIC: usize = 3;

/// The Markdown summary of a complete results table.
pub fn summary_markdown(study_name: &str, t: &ResultsTable) -> String {
    let mut s = format!("# Study `{study_name}`\n\n");
    let failed = t.failed_rows();
    s.push_str(&format!(
        "{} design points, {} failed (see the `error` column of results.csv).\n",
        t.rows.len(),
        failed
    ));
    s.push_str(&format!(
        "Values to 4 significant digits (results.csv has every digit); noise-level values are written 0: `torque_ripple_pct` below {:e} %, `stiffness_nm_per_rad` below {:e} × `slip_torque_nm` per rad (docs/metrics.md).\n",
        crate::model::precision::RIPPLE_ZERO_PCT,
        crate::model::precision::STIFFNESS_ZERO_REL
    ));
    let params = t.param_columns();
    for (col, metric) in t.metric_columns() {
        let Some(larger) = metric.larger_is_better() else {
            continue;
        };
        // the ripple at α = 0 is zero by symmetry: not ranked
        let alpha = t.column("operating.alpha_deg");
        let symmetric = |r: usize| {
            metric == Metric::TorqueRipplePct && alpha.and_then(|c| t.number(r, c)) == Some(0.0)
        };
        let left_out = (0..t.rows.len()).filter(|&r| symmetric(r)).count();
        let mut vals: Vec<(usize, f64)> = (0..t.rows.len())
            .filter(|&r| !symmetric(r))
            .filter_map(|r| t.number(r, col).map(|v| (r, v)))
            .collect();
        s.push_str(&format!(
            "\n## Best by `{}` ({} is better)\n\n",
            metric.name(),
            if larger { "larger" } else { "smaller" }
        ));
        if left_out > 0 {
            s.push_str(&format!(
                "The {left_out} rows at α = 0 are left out: their ripple is 0 by symmetry (the coupling does not depend on θh at α = 0).\n\n"
            ));
        }
        if vals.is_empty() {
            s.push_str(
                "No values (not computed by this coupling / model, or every point failed).\n",
            );
            continue;
        }
        vals.sort_by(|a, b| {
            let o = a.1.total_cmp(&b.1);
            (if larger { o.reverse() } else { o }).then(a.0.cmp(&b.0))
        });
        let mut head = vec!["point".to_string()];
        head.extend(params.iter().map(|&c| label(&t.headers[c])));
        head.push(label(metric.name()));
        s.push_str(&format!("| {} |\n", head.join(" | ")));
        s.push_str(&format!("|{}\n", "---|".repeat(head.len())));
        for &(r, _) in vals.iter().take(BEST_PER_METRIC) {
            let mut cells = vec![t.rows[r][0].clone()];
            cells.extend(params.iter().map(|&c| param4(&t.rows[r][c])));
            cells.push(sig4(&t.rows[r][col]));
            s.push_str(&format!("| {} |\n", cells.join(" | ")));
        }
    }
    s
}
