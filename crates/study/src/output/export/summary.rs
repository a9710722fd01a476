//! `summary.md`: counts, then the best three design points for each metric that has a
//! direction (ties broken by point index, so the text is deterministic).

use super::table::ResultsTable;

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
        "Numbers are as computed; noise-level values are written 0: `torque_ripple_pct` below {:e} %, `stiffness_nm_per_rad` below {:e} × `slip_torque_nm` per rad (docs/metrics.md).\n",
        crate::model::precision::RIPPLE_ZERO_PCT,
        crate::model::precision::STIFFNESS_ZERO_REL
    ));
    let params = t.param_columns();
    for (col, metric) in t.metric_columns() {
        let Some(larger) = metric.larger_is_better() else {
            continue;
        };
        let mut vals: Vec<(usize, f64)> = (0..t.rows.len())
            .filter_map(|r| t.number(r, col).map(|v| (r, v)))
            .collect();
        s.push_str(&format!(
            "\n## Best by `{}` ({} is better)\n\n",
            metric.name(),
            if larger { "larger" } else { "smaller" }
        ));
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
        head.extend(params.iter().map(|&c| format!("`{}`", t.headers[c])));
        head.push(format!("`{}`", metric.name()));
        s.push_str(&format!("| {} |\n", head.join(" | ")));
        s.push_str(&format!("|{}\n", "---|".repeat(head.len())));
        for &(r, _) in vals.iter().take(BEST_PER_METRIC) {
            let mut cells = vec![t.rows[r][0].clone()];
            cells.extend(params.iter().map(|&c| t.rows[r][c].clone()));
            cells.push(t.rows[r][col].clone());
            s.push_str(&format!("| {} |\n", cells.join(" | ")));
        }
    }
    s
}
