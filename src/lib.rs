//! Facade over the RMCT workspace: re-exports each model crate under a short name.
//!
//! The cross-crate tests (`tests/`) and the criterion benches (`benches/`) live in this package.
pub use rmct_core as core;
pub use rmct_magnet as magnet;
pub use rmct_optimize as optimize;
pub use rmct_reduced as reduced;
pub use rmct_rigid as rigid;
pub use rmct_study as study;
