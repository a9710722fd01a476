//! The files of a study: [`export`] (`results.csv`, `results.jsonl`, `study.json`,
//! `summary.md`, SVG plots) and the one plotting module ([`plot`]).

pub mod export;
pub mod plot;
