//! The crate's error: a configuration the algorithms refuse.

/// A refused problem or configuration.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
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
    /// An evaluation batch with another number of evaluations than designs.
    #[error("evaluation: {designs} designs, {evaluations} evaluations")]
    BatchSize {
        /// Designs asked for.
        designs: usize,
        /// Evaluations returned.
        evaluations: usize,
    },
    /// A design or its evaluation of the wrong shape.
    #[error("evaluation: expected {genes} genes and {objectives} objectives, got {got_genes} and {got_objectives}")]
    Shape {
        /// Genes of the problem.
        genes: usize,
        /// Objectives of the problem.
        objectives: usize,
        /// Genes of the design.
        got_genes: usize,
        /// Objectives of its evaluation.
        got_objectives: usize,
    },
}
