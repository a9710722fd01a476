//! Everything between the `studies` command line and the models: design files, the `simulate`
//! and `torque` commands' computations, CSV and SVG writers, and the study runner.
//!
//! This crate (with the binary) is the only one that reads and writes files.
#![warn(missing_docs)]

pub mod csv_out;
pub mod design_file;
pub mod error;
pub mod models;
pub mod plot;
pub mod simulate;
pub mod torque;

pub use error::Error;
