//! One result row as a JSON object on one line:
//! `{"point":0,"params":{…},"metrics":{…},"error":null}`, keys in column order, undefined
//! metrics as `null`.

use super::rows::fmt_f64;
use crate::evaluate::PointResult;
use crate::spec::study::Study;

fn json_str(s: &str) -> String {
    serde_json::to_string(s).expect("strings serialize")
}

fn json_num(x: f64) -> String {
    let s = fmt_f64(x);
    if s.is_empty() {
        "null".into()
    } else {
        s
    }
}

fn json_value(v: &toml::Value) -> String {
    match v {
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => json_num(*f),
        toml::Value::String(s) => json_str(s),
        toml::Value::Boolean(b) => b.to_string(),
        other => json_str(&other.to_string()),
    }
}

/// The row as one JSON line (with the newline).
pub fn json_line(study: &Study, row: &PointResult) -> String {
    let params: Vec<String> = study
        .columns
        .iter()
        .zip(&row.values)
        .map(|(k, v)| format!("{}:{}", json_str(k), json_value(v)))
        .collect();
    let metrics: Vec<String> = study
        .metrics
        .iter()
        .zip(&row.metrics)
        .map(|(k, v)| {
            format!(
                "{}:{}",
                json_str(k.name()),
                v.map(json_num).unwrap_or_else(|| "null".into())
            )
        })
        .collect();
    let error = row
        .error
        .as_deref()
        .map(json_str)
        .unwrap_or_else(|| "null".into());
    // a note only when there is one, so that other rows keep their bytes
    let note = row
        .note
        .as_deref()
        .map(|n| format!(",\"note\":{}", json_str(n)))
        .unwrap_or_default();
    format!(
        "{{\"point\":{},\"params\":{{{}}},\"metrics\":{{{}}},\"error\":{}{}}}\n",
        row.point,
        params.join(","),
        metrics.join(","),
        error,
        note
    )
}
