//! The error type of rmct-rigid.

/// An error from building or running the rigid-body model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The design is invalid (range checks of rmct-core).
    #[error("invalid design: {0}")]
    Design(#[from] rmct_core::Error),
    /// The scenario is invalid (duration, sampling, α range).
    #[error("invalid scenario: {0}")]
    Scenario(rmct_core::Error),
    /// An option of [`crate::RigidOptions`] is out of range.
    #[error("invalid option {name} = {value}: {reason}")]
    InvalidOption {
        /// Option name, e.g. `dt_s`.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// The simulation produced a non-finite or runaway state.
    #[error("simulation diverged at t = {t_s} s: {quantity} = {value}")]
    Diverged {
        /// Simulated time [s].
        t_s: f64,
        /// Which quantity.
        quantity: &'static str,
        /// Its value.
        value: f64,
    },
}
