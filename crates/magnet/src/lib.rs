//! Reluctance-network (magnetic equivalent circuit) coupling torque of an RMCT (issue 3).
#![warn(missing_docs)]

pub mod error;
pub mod flux_tube;
pub mod geometry;
pub mod material;

pub use error::Error;
