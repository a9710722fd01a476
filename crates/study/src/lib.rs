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
//! - [`model`]: [`models`] (the one place models are built), [`metrics`] (static, from any
//!   coupling law), [`dynamic`] (from a time series), [`servo`] (servo sizing from an α move),
//!   [`health`], [`hydro`] (the propeller in water: table file, load, slip check, hydro
//!   metrics), [`precision`], [`table_file`];
//! - [`spec`]: [`study_file`] (raw file) → [`study`] (resolved: base design, [`sweep`] expanded),
//!   [`params`], [`limits`], [`design_file`], [`rng`];
//! - [`evaluate`] (one row);
//! - [`output`]: [`export`] (file formats), [`plot`];
//! - [`run`]: [`runner`] (parallel, ordered, resumable), [`shard`], [`merge`], [`lock`];
//! - [`optimize`]: the `studies optimize` search ([`optimize::spec`] → [`optimize::driver`] →
//!   [`optimize::report`]), evaluating through [`evaluate`];
//! - [`commands`]: [`simulate`], [`torque`], [`compare`], [`csv_out`].
//!
//! This crate (with the binary) is the only one that reads and writes files; it never prints
//! (progress goes to a [`runner::Observer`]).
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

// The modules' paths before they were grouped, kept as the crate's public API.
pub use commands::{compare, csv_out, simulate, torque};
pub use model::{dynamic, health, hydro, metrics, models, precision, servo, table_file};
pub use output::{export, plot};
pub use run::{lock, merge, runner, shard};
pub use spec::{design_file, limits, params, rng, study, study_file, sweep};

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
