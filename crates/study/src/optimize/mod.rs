//! `studies optimize`: multi-objective design optimisation over a study's models and metrics.
//! [`spec`] (the file) → [`driver`] (generations as batches of [`batch`] evaluations through
//! [`crate::evaluate`], [`checkpoint`] after each) → [`report`], [`plots`], [`designs`], each reading
//! the [`record`]s.

pub mod batch;
pub mod checkpoint;
pub mod designs;
pub mod driver;
pub mod plots;
pub mod record;
pub mod report;
pub mod spec;
pub mod verify_front;

pub use driver::{optimize, OptimizeObserver, OptimizeOptions, OptimizeSummary, Quiet, Record};
pub use spec::OptimizeStudy;
