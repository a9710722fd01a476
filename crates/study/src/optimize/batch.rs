//! One generation's designs → rows → the optimiser's evaluations.
//!
//! A design is evaluated at each angle of [`OptimizeStudy::alphas_deg`], one row each, by
//! [`crate::evaluate::evaluate`]: the same rows as `studies run` gives for those values. A
//! generation is one batch, spread over a rayon pool of `jobs` threads and collected in order:
//! the rows do not depend on the thread count.

use crate::evaluate::{evaluate, PointResult};
use crate::optimize::spec::OptimizeStudy;
use crate::spec::study::{DesignPoint, ALPHA_COLUMN};
use rayon::prelude::*;
use rmct_optimize::Evaluation;

/// The design point of design `id` (gene vector `x`) at angle number `k`: values aligned with
/// the study's columns; the point index is `id·(angles) + k`.
pub fn design_point(os: &OptimizeStudy, id: usize, x: &[f64], k: usize) -> DesignPoint {
    let values = os
        .study
        .columns
        .iter()
        .map(|c| {
            if c == ALPHA_COLUMN {
                toml::Value::Float(os.alphas_deg[k])
            } else {
                let i = os
                    .variables
                    .iter()
                    .position(|v| &v.key == c)
                    .expect("every column but alpha is a variable");
                os.variables[i].value(x[i])
            }
        })
        .collect();
    DesignPoint {
        index: id * os.alphas_deg.len() + k,
        values,
    }
}

/// The rows of designs `xs` (ids from `first_id`), one `Vec` per design with one row per
/// angle, evaluated on `pool`.
pub fn evaluate_batch(
    os: &OptimizeStudy,
    xs: &[Vec<f64>],
    first_id: usize,
    pool: &rayon::ThreadPool,
) -> Vec<Vec<PointResult>> {
    let na = os.alphas_deg.len();
    let flat: Vec<PointResult> = pool.install(|| {
        (0..xs.len() * na)
            .into_par_iter()
            .map(|j| {
                let (d, k) = (j / na, j % na);
                evaluate(&os.study, &design_point(os, first_id + d, &xs[d], k))
            })
            .collect()
    });
    flat.chunks(na).map(|c| c.to_vec()).collect()
}

/// The value of `metric` at angle `alpha_deg` in a design's rows (`None`: failed or not
/// defined).
pub fn metric_value(
    os: &OptimizeStudy,
    rows: &[PointResult],
    metric: crate::model::metrics::Metric,
    alpha_deg: f64,
) -> Option<f64> {
    let k = os.alphas_deg.iter().position(|a| *a == alpha_deg)?;
    let m = os.study.metrics.iter().position(|x| *x == metric)?;
    let row = &rows[k];
    if row.error.is_some() {
        return None;
    }
    row.metrics[m].filter(|v| v.is_finite())
}

/// The optimiser's view of a design's rows: objectives minimised (a maximised metric
/// negated), constraints g ≤ 0 ([`crate::optimize::spec::Constraint::g`]); a failed row or an
/// undefined value makes a failed evaluation (worse than every other).
pub fn to_evaluation(os: &OptimizeStudy, rows: &[PointResult]) -> Evaluation {
    let n = os.objectives.len();
    let mut f = Vec::with_capacity(n);
    for o in &os.objectives {
        match metric_value(os, rows, o.metric, o.alpha_deg) {
            Some(v) => f.push(if o.maximize { -v } else { v }),
            None => return Evaluation::failed(n),
        }
    }
    let mut g = Vec::with_capacity(os.constraints.len());
    for c in &os.constraints {
        match metric_value(os, rows, c.metric, c.alpha_deg) {
            Some(v) => g.push(c.g(v)),
            None => return Evaluation::failed(n),
        }
    }
    Evaluation::constrained(f, &g)
}
