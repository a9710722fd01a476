//! One result row as a CSV line and the CSV header.

use crate::evaluate::PointResult;
use crate::spec::study::Study;

pub use crate::number::{fmt_f64, fmt_value};

/// CSV field quoting (RFC 4180): quoted when it holds a comma, quote or line break.
pub fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// `point,<parameter columns>,<metric columns>,error` and a newline.
pub fn csv_header(study: &Study) -> String {
    let mut cols = vec!["point".to_string()];
    cols.extend(study.columns.iter().cloned());
    cols.extend(study.metrics.iter().map(|m| m.name().to_string()));
    cols.push("error".into());
    cols.iter().map(|c| quote(c)).collect::<Vec<_>>().join(",") + "\n"
}

/// One row and a newline.
pub fn csv_line(row: &PointResult) -> String {
    let mut f = vec![row.point.to_string()];
    f.extend(row.values.iter().map(fmt_value));
    f.extend(
        row.metrics
            .iter()
            .map(|m| m.map(fmt_f64).unwrap_or_default()),
    );
    f.push(row.error.clone().unwrap_or_default());
    f.iter().map(|c| quote(c)).collect::<Vec<_>>().join(",") + "\n"
}
