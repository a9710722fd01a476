//! Between a design point and the model crates: [`models`] (the one place coupling laws and
//! dynamic models are built), the static [`metrics`], the [`dynamic`] and [`servo`] metrics of a
//! time series, [`hydro`] (the propeller in water), [`mass`] (masses, envelope, cost), [`health`] checks,
//! [`precision`] (the metrics' noise floor), [`static_check`] (the physical check of a static result),
//! [`table_file`] (the torque table of the `table` law) and [`data_files`] (each data file read
//! once per study). Computes and
//! reads the two data files the laws need (torque table, K_T/K_Q table); writes nothing.

pub mod data_files;
pub mod drive_bounds;
pub mod dynamic;
pub mod fidelity;
pub mod health;
pub mod hydro;
pub mod input_file;
pub mod mass;
pub mod metrics;
pub mod models;
pub mod precision;
pub mod servo;
pub mod static_check;
pub mod table_file;
