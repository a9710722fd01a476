//! One result row as a CSV line and the CSV header.

use crate::evaluate::PointResult;
use crate::study::Study;

/// Shortest round-trip decimal of `x` (exponent form below 1e-4 and from 1e15 in magnitude);
/// empty for NaN / infinite (an undefined value).
pub fn fmt_f64(x: f64) -> String {
    if x.is_finite() {
        let a = x.abs();
        let s = if a != 0.0 && !(1e-4..1e15).contains(&a) {
            format!("{x:e}")
        } else {
            format!("{x}")
        };
        if s == "-0" {
            "0".into()
        } else {
            s
        }
    } else {
        String::new()
    }
}

/// A parameter value as written in CSV (numbers as in [`fmt_f64`], strings verbatim).
pub fn fmt_value(v: &toml::Value) -> String {
    match v {
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => fmt_f64(*f),
        toml::Value::String(s) => s.clone(),
        toml::Value::Boolean(b) => b.to_string(),
        other => other.to_string(),
    }
}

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
