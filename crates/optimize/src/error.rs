//! The crate's error: a configuration the algorithms refuse.

/// A refused problem or configuration.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A variable's bounds are unusable.
    #[error("variable {index}: {why}")]
    Variable {
        /// Position of the variable.
        index: usize,
        /// What is wrong.
        why: String,
    },
    /// A configuration value out of range.
    #[error("{field}: {why}")]
    Config {
        /// Which setting.
        field: &'static str,
        /// What is wrong.
        why: String,
    },
    /// An evaluation batch of the wrong shape.
    #[error("evaluation: {0}")]
    Evaluation(String),
}
