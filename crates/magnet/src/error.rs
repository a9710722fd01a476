//! The error type of rmct-magnet.

/// What can go wrong when building or solving a reluctance network.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// The design (or its `[magnetics]` section) is invalid.
    #[error("design: {0}")]
    Design(#[from] rmct_core::Error),
    /// The design has no `[magnetics]` section.
    #[error("the design has no [magnetics] section: the reluctance network needs its geometry")]
    NoMagnetics,
    /// The network matrix is not positive definite (a floating node, a zero permeance).
    #[error("singular reluctance network: {detail}")]
    Singular {
        /// What was found.
        detail: String,
    },
    /// The saturation (μr(B)) iteration did not converge.
    #[error("saturation iteration did not converge: {iters} iterations, residual {residual:e}")]
    NotConverged {
        /// Iterations done.
        iters: usize,
        /// Last residual max |ln(μr(B)/μr)| over the steel branches.
        residual: f64,
    },
    /// A result came out NaN or infinite.
    #[error("non-finite {what}")]
    NonFinite {
        /// Which quantity.
        what: String,
    },
    /// A valid design the fast network cannot represent (the mesh level can,
    /// [`crate::MeshModel`]): `key` names the design field.
    #[error("the fast reluctance network cannot represent this design ({key}): {reason}")]
    OutsideNetwork {
        /// The design field.
        key: String,
        /// Why.
        reason: String,
    },
    /// A torque-map option is out of range.
    #[error("torque-map option `{key}`: {message}")]
    InvalidOption {
        /// The option's name.
        key: String,
        /// What is wrong.
        message: String,
    },
}
