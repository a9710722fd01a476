//! `study.json`: the resolved study (models, sweep, metrics, operating point, base design after
//! parsing), the tool version and the SHA-256 of the inputs. Paths are reduced to file names so
//! that runs from different directories (a laptop, a cluster node) write the same bytes.

use crate::spec::study::Study;
use serde_json::json;
use sha2::{Digest, Sha256};

fn file_name(p: &std::path::Path) -> String {
    p.file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

fn sha(text: &str) -> String {
    Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The text of `study.json` (pretty-printed, keys sorted, trailing newline).
pub fn study_json(study: &Study) -> String {
    let v = json!({
        "tool": { "name": "rmct-study", "version": env!("CARGO_PKG_VERSION") },
        "study": {
            "name": study.name,
            "description": study.description,
            "file": file_name(&study.path),
            "sha256": sha(&study.source),
        },
        "base_design": {
            "file": file_name(&study.base_design_path),
            "sha256": sha(&study.base_source),
            "design": study.base_design,
        },
        "inputs_sha256": study.input_sha256(),
        "models": study.models,
        "sweep": study.sweep,
        "metrics": study.metrics.iter().map(|m| m.name()).collect::<Vec<_>>(),
        "operating": study.operating,
        "static_options": study.static_options,
        "columns": study.columns,
        "points": study.point_count(),
    });
    let mut v = v;
    if let Some(verify) = &study.verify {
        // only when given, so that other runs keep their bytes
        v["verify"] = json!(verify);
    }
    if !study.overrides.is_empty() {
        // `run --set`: only when given, so that other runs keep their bytes
        v["base_design"]["overrides"] = study
            .overrides
            .iter()
            .map(|(k, val)| json!([k, val]))
            .collect();
    }
    serde_json::to_string_pretty(&v).expect("study serializes") + "\n"
}
