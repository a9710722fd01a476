//! Everything between the `studies` command line and the models: design files, the `simulate`
//! and `torque` commands' computations, CSV and SVG writers, and the study runner.
//!
//! Study runner: a study file (`studies/*.toml`) → design points → metrics → parallel,
//! resumable, shardable run → `results.csv`, `results.jsonl`, `study.json`, `summary.md`, SVG
//! plots; and the merge of shard outputs.
//!
//! ```no_run
//! use rmct_study::{Runner, Study};
//! let study = Study::load(std::path::Path::new("studies/fem_fit_demo.toml"))?;
//! let summary = Runner::new(&study, study.default_out_dir()).jobs(2).run()?;
//! assert!(summary.complete());
//! # Ok::<(), rmct_study::Error>(())
//! ```
//!
//! Grouped by concern, each group depending only on those before it (ARCHITECTURE.md):
//! - [`model`]: [`model::models`] (the one place models are built), [`model::metrics`] (the
//!   metric table; static metrics from any coupling law), [`model::dynamic`] (from a time
//!   series), [`model::servo`] (servo sizing from an α move), [`model::health`],
//!   [`model::hydro`] (the propeller in water: table file, load, slip check, hydro metrics),
//!   [`model::precision`], [`model::table_file`], [`model::data_files`];
//! - [`spec`]: [`spec::study_file`] (raw file) → [`spec::study`] (resolved: base design,
//!   [`spec::sweep`] expanded), [`spec::params`], [`spec::limits`], [`spec::design_file`],
//!   [`spec::rng`];
//! - [`evaluate`] (one row: a [`evaluate::PointContext`] and the metric groups);
//! - [`output`]: [`output::export`] (file formats), [`output::plot`];
//! - [`run`]: [`run::runner`] (parallel, ordered, resumable), [`run::shard`], [`run::merge`],
//!   [`run::lock`];
//! - [`optimize`]: the `studies optimize` search ([`optimize::spec`] → [`optimize::driver`] →
//!   [`optimize::report`]), evaluating through [`evaluate`];
//! - [`commands`]: [`commands::simulate`], [`commands::torque`], [`commands::compare`],
//!   [`commands::csv_out`].
//!
//! This crate (with the binary) is the only one that reads and writes files; it never prints
//! (progress goes to a [`run::runner::Observer`]).
#![warn(missing_docs)]

pub mod commands;
pub mod error;
pub mod evaluate;
pub mod model;
pub mod number;
pub mod optimize;
pub mod output;
pub mod run;
pub mod spec;

pub use error::Error;
pub use evaluate::{evaluate, PointResult};
pub use model::metrics::{Metric, StaticMetrics, StaticOptions};
pub use run::lock::DirLock;
pub use run::merge::{merge, MergeSummary};
pub use run::runner::{Observer, RunSummary, Runner, Silent};
pub use run::shard::Shard;
pub use spec::limits::Limits;
pub use spec::study::{DesignPoint, LoadOptions, Study};
pub use spec::study_file::{find_study, DynamicChoice, StudyFile};
