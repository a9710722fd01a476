//! The error type of rmct-magnet.

/// What can go wrong when building or solving a reluctance network.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The design (or its `[magnetics]` section) is invalid.
    #[error("design: {0}")]
    Design(#[from] rmct_core::Error),
    /// The design has no `[magnetics]` section.
    #[error("the design has no [magnetics] section: the reluctance network needs its geometry")]
    NoMagnetics,
    /// The network matrix is not positive definite (a floating node, a zero permeance).
    #[error("singular reluctance network: {cause}")]
    Singular {
        /// What was found.
        cause: Singularity,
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
        what: &'static str,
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

/// Why a reluctance network's nodal system has no reliable solution.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Singularity {
    /// The Cholesky factorisation met a pivot ≤ 0: a node is not connected.
    #[error("nodal matrix not positive definite (pivot {pivot:e}): a node is not connected")]
    Pivot {
        /// The pivot met.
        pivot: f64,
    },
    /// The solution's nodal residual exceeds 10⁻⁸ of the largest source (a near-singular
    /// matrix that passed the factorisation with a tiny pivot).
    #[error("nodal residual {residual_wb:e} Wb for sources of {sources_wb:e} Wb")]
    Residual {
        /// Largest nodal residual [Wb].
        residual_wb: f64,
        /// Largest source [Wb].
        sources_wb: f64,
    },
    /// A branch's permeance is not finite.
    #[error("branch {from}-{to} has permeance {permeance}")]
    Permeance {
        /// Node the branch leaves.
        from: usize,
        /// Node it enters.
        to: usize,
        /// Its permeance [Wb/A].
        permeance: f64,
    },
}
