//! What the driver keeps and the reports and plots read: [`Record`] (one evaluated design),
//! [`ConvergenceRow`], and the [`metric_column`] names.

use crate::evaluate::PointResult;
use crate::number::fmt_f64;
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

/// `<metric>@<α>deg`: a metric column of one angle.
pub fn metric_column(metric: &str, alpha_deg: f64) -> String {
    format!("{metric}@{}deg", fmt_f64(alpha_deg))
}

/// One row of `convergence.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergenceRow {
    /// Generation.
    pub generation: u64,
    /// Evaluations up to and including it.
    pub evaluations: usize,
    /// Feasible ones among them.
    pub feasible: usize,
    /// Normalised hypervolume of the feasible evaluations so far (module doc).
    pub hypervolume: f64,
}
