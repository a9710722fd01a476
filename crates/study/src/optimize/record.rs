//! [`Record`]: one evaluated design of a search, as the driver keeps it and the reports read it.

use crate::evaluate::PointResult;
use rmct_optimize::Evaluation;

/// One evaluated design.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Design number (0-based, in order of evaluation).
    pub id: usize,
    /// Generation it was bred in.
    pub generation: u64,
    /// Genes.
    pub x: Vec<f64>,
    /// Its rows, one per angle.
    pub rows: Vec<PointResult>,
    /// The optimiser's view (minimised objectives, total violation).
    pub eval: Evaluation,
    /// Non-dominated rank in its generation's survival (population ∪ offspring).
    pub rank: usize,
    /// Crowding distance within its front there.
    pub crowding: f64,
    /// Whether it survived into its generation's population.
    pub survived: bool,
}
