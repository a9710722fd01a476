//! Output files, one exporter per format: `results.csv`, `results.jsonl`, `study.json`,
//! `summary.md`, SVG plots. Every number is written with Rust's shortest round-trip `f64`
//! formatting, so equal results give equal bytes and the CSV reads back to the same values.

pub mod curves;
pub mod jsonl;
pub mod labels;
pub mod rows;
pub mod slip_boundary;
pub mod study_json;
pub mod summary;
pub mod svg;
pub mod table;
pub mod verify;

pub use rows::{csv_header, csv_line, fmt_f64, fmt_value};
pub use table::ResultsTable;

/// File names inside an output directory.
pub mod files {
    /// One row per design point, parameters then metrics then `error`.
    pub const RESULTS_CSV: &str = "results.csv";
    /// The same rows as JSON objects, one per line.
    pub const RESULTS_JSONL: &str = "results.jsonl";
    /// The resolved study, tool version and input hashes.
    pub const STUDY_JSON: &str = "study.json";
    /// Which slice a shard directory holds (shards only).
    pub const SHARD_JSON: &str = "shard.json";
    /// Best designs per metric.
    pub const SUMMARY_MD: &str = "summary.md";
    /// Directory of SVG plots.
    pub const PLOTS_DIR: &str = "plots";
}

/// Writes the final reports (summary, plots, torque–twist curves) of a complete results table
/// into `dir` (with the `[verify]` section when `dir` holds a `verify.csv`); `laws` gives the
/// drawn rows' coupling laws.
pub fn write_reports(
    dir: &std::path::Path,
    study_name: &str,
    laws: curves::CurveLaws,
    table: &ResultsTable,
) -> Result<(), crate::error::Error> {
    let md = summary::summary_markdown(study_name, table)
        + &slip_boundary::boundary_markdown(table)
        + &verify::verify_markdown(dir);
    let p = dir.join(files::SUMMARY_MD);
    std::fs::write(&p, md).map_err(|e| crate::error::Error::io(&p, e))?;
    svg::write_plots(&dir.join(files::PLOTS_DIR), table)?;
    slip_boundary::write_boundary_plot(&dir.join(files::PLOTS_DIR), table)?;
    curves::write_torque_curves(&dir.join(files::PLOTS_DIR), laws, table)
}
