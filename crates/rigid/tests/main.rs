//! The rigid model's tests, one binary (modules by topic, shared fixtures in `common`).

mod common;

mod bushing;
mod cross_validation;
mod determinism;
mod energy;
mod field_load;
mod ground_joints;
mod identification;
mod params;
mod servo;
