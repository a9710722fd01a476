//! The `[verify]` outputs: `verify.csv` (written by [`crate::run::verify`]) and its section of
//! `summary.md`, which names the designs whose rank changes between the fast network and the
//! mesh level.

use super::table::ResultsTable;
use std::path::Path;

/// Per verified metric and selected design: parameters, both levels, difference, both ranks.
pub const VERIFY_CSV: &str = "verify.csv";
/// The mesh-level evaluations of the verified design points, one JSON object per line.
pub const VERIFY_JSONL: &str = "verify.jsonl";

/// The `summary.md` section of `dir/verify.csv` (empty when there is none).
pub fn verify_markdown(dir: &Path) -> String {
    let Ok(t) = ResultsTable::read(&dir.join(VERIFY_CSV)) else {
        return String::new();
    };
    let col = |n: &str| t.column(n);
    let (Some(metric), Some(net), Some(mesh), Some(rn), Some(rm), Some(pct)) = (
        col("metric"),
        col("network"),
        col("mesh"),
        col("rank_network"),
        col("rank_mesh"),
        col("difference_pct"),
    ) else {
        return String::new();
    };
    let params: Vec<usize> = (1..metric).collect();
    let mut s = String::from("\n## Verified at the mesh level\n\n");
    s.push_str(
        "The best designs of each metric by the fast network, evaluated again at the mesh level \
         (`verify.csv`; ranks among the same designs, 1 = best; docs/metrics.md, \"Mesh level\").\n",
    );
    let mut metrics: Vec<String> = t.rows.iter().map(|r| r[metric].clone()).collect();
    metrics.dedup();
    for m in metrics {
        let rows: Vec<&Vec<String>> = t.rows.iter().filter(|r| r[metric] == m).collect();
        let changed: Vec<&&Vec<String>> = rows.iter().filter(|r| r[rn] != r[rm]).collect();
        let failed = rows.iter().filter(|r| r[mesh].is_empty()).count();
        let pcts: Vec<f64> = rows
            .iter()
            .filter_map(|r| r[pct].parse::<f64>().ok())
            .collect();
        let mean_abs = pcts.iter().map(|x| x.abs()).sum::<f64>() / pcts.len().max(1) as f64;
        s.push_str(&format!(
            "\n### `{m}`: top {}, {} change rank{}\n\n",
            rows.len(),
            changed.len(),
            if failed > 0 {
                format!(", {failed} failed at the mesh level")
            } else {
                String::new()
            }
        ));
        s.push_str(&format!(
            "Mean |mesh − network| {:.1} % of the network value; best design: point {} by the network, point {} by the mesh level.\n",
            mean_abs,
            rows.first().map_or("-", |r| r[0].as_str()),
            rows.iter()
                .find(|r| r[rm] == "1")
                .map_or("-", |r| r[0].as_str()),
        ));
        if changed.is_empty() {
            continue;
        }
        let mut head = vec!["point".to_string()];
        head.extend(params.iter().map(|&c| format!("`{}`", t.headers[c])));
        head.extend(["network", "mesh", "rank network", "rank mesh"].map(|x| x.to_string()));
        s.push_str(&format!(
            "\n| {} |\n|{}\n",
            head.join(" | "),
            "---|".repeat(head.len())
        ));
        for r in changed {
            let mut cells = vec![r[0].clone()];
            cells.extend(params.iter().map(|&c| r[c].clone()));
            cells.extend([
                r[net].clone(),
                r[mesh].clone(),
                r[rn].clone(),
                r[rm].clone(),
            ]);
            s.push_str(&format!("| {} |\n", cells.join(" | ")));
        }
    }
    s
}
