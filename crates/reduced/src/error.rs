//! The error type of rmct-reduced: invalid inputs, integrator failures, identification failures.

/// An error from building, running or identifying the reduced model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The design or the scenario is invalid (carries the core error with its key and line).
    #[error("invalid input: {0}")]
    Input(#[from] rmct_core::Error),
    /// An option of [`crate::ReducedOptions`] is out of range.
    #[error("invalid option `{name}`: {message}")]
    InvalidOption {
        /// Name of the option (e.g. `rk4.dt_s`).
        name: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// The adaptive integrator needed a step below its floor (stiff or discontinuous system).
    #[error("step size too small at t = {t_s} s (step {step_s:e} s)")]
    StepSizeTooSmall {
        /// Time reached \[s\].
        t_s: f64,
        /// The rejected step \[s\].
        step_s: f64,
    },
    /// The adaptive integrator used up its step budget ([`crate::step_budget`]): the run
    /// asks for steps far below the model's time scales (a voltage or load far beyond the
    /// motor's, or an extremely long run).
    #[error("the integration stopped at t = {t_s} s after {steps} steps (its budget): the scenario drives the model far beyond its time scales (voltage, load or duration)")]
    StepBudget {
        /// Time reached \[s\].
        t_s: f64,
        /// The budget \[steps\].
        steps: u64,
    },
    /// The state or its derivative became NaN or infinite.
    #[error("non-finite state at t = {t_s} s")]
    NonFinite {
        /// Time of the last finite state \[s\].
        t_s: f64,
    },
    /// Identification data are too few or degenerate for the requested fit.
    #[error("identification: {what} needs {needed} independent points, got {got}")]
    InsufficientData {
        /// Which fit.
        what: &'static str,
        /// Independent points needed.
        needed: usize,
        /// Points (or independent points) given.
        got: usize,
    },
    /// A scalar identification (inertia from the rise time) did not converge.
    #[error("identification did not converge after {iters} iterations (residual {residual:e})")]
    NotConverged {
        /// Iterations made.
        iters: usize,
        /// Last residual (e.g. rise-time error \[s\]).
        residual: f64,
    },
    /// A simulated response never reached the level a measurement needs.
    #[error("the response never reaches {fraction} of its final value")]
    NoRise {
        /// The fraction of the final value looked for.
        fraction: f64,
    },
}
