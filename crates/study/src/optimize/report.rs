//! The optimisation's files: `history.csv` (every evaluation), `front.csv`, `convergence.csv`,
//! `summary.md` (knee and extremes), the SVGs ([`super::plots`]) and, on request, one design
//! file per front member in `designs/`.
//!
//! The front is the feasible non-dominated set of every evaluation (not only of the last
//! population). Hypervolumes are of the objectives normalised by the final front:
//! f̂ = (f − f_ideal)/(f_nadir − f_ideal) in the minimised sense (a maximised metric negated),
//! with the reference point 1.1 in each objective; the analytic maximum is 1.1^M − (the part
//! the front does not dominate), and 1.21 − ½ for a straight 2-D front.

use crate::error::Error;
use crate::number::{fmt_f64, fmt_value};
use crate::optimize::batch::metric_value;
use crate::optimize::plots;
use crate::optimize::record::Record;
use crate::optimize::spec::OptimizeStudy;
use rmct_optimize::{hypervolume, pareto_filter};
use std::path::Path;

/// `history.csv`.
pub const HISTORY_CSV: &str = "history.csv";
/// `front.csv`.
pub const FRONT_CSV: &str = "front.csv";
/// `convergence.csv`.
pub const CONVERGENCE_CSV: &str = "convergence.csv";
/// `convergence.svg`.
pub const CONVERGENCE_SVG: &str = "convergence.svg";
/// `pareto.svg`.
pub const PARETO_SVG: &str = "pareto.svg";
/// `summary.md`.
pub const SUMMARY_MD: &str = "summary.md";
/// `designs/`.
pub const DESIGNS_DIR: &str = "designs";
/// `front_mesh.csv`: the front at the mesh level ([`crate::optimize::verify_front`]).
pub const FRONT_MESH_CSV: &str = "front_mesh.csv";

/// Removes the end-of-search reports (a run in progress has only history and checkpoint).
pub fn remove_reports(dir: &Path) {
    for f in [
        FRONT_CSV,
        FRONT_MESH_CSV,
        CONVERGENCE_CSV,
        CONVERGENCE_SVG,
        PARETO_SVG,
        SUMMARY_MD,
    ] {
        let _ = std::fs::remove_file(dir.join(f));
    }
    let _ = std::fs::remove_dir_all(dir.join(DESIGNS_DIR));
}

pub(crate) fn write(path: &Path, text: &str) -> Result<(), Error> {
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}

fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

pub use crate::optimize::record::{metric_column, ConvergenceRow};

/// The variables' and metrics' columns of a record, and their header.
pub(crate) fn design_columns(os: &OptimizeStudy) -> Vec<String> {
    let mut h: Vec<String> = os.variables.iter().map(|v| v.key.clone()).collect();
    for a in &os.alphas_deg {
        for m in &os.study.metrics {
            h.push(metric_column(m.name(), *a));
        }
    }
    h
}

pub(crate) fn design_values(os: &OptimizeStudy, r: &Record) -> Vec<String> {
    let mut out: Vec<String> = os
        .variables
        .iter()
        .zip(&r.x)
        .map(|(v, x)| quote(&fmt_value(&v.value(*x))))
        .collect();
    for row in &r.rows {
        for m in &row.metrics {
            out.push(m.map(fmt_f64).unwrap_or_default());
        }
    }
    out
}

pub(crate) fn error_of(r: &Record) -> String {
    let mut errs: Vec<&str> = Vec::new();
    for e in r.rows.iter().filter_map(|x| x.error.as_deref()) {
        if !errs.contains(&e) {
            errs.push(e);
        }
    }
    quote(&errs.join("; "))
}

/// `history.csv`: every evaluation with its generation, rank and crowding distance in its
/// generation's survival, feasibility, total violation and whether it survived.
pub fn history_csv(os: &OptimizeStudy, records: &[Record]) -> String {
    let mut s = String::from("design,generation,rank,crowding,feasible,violation,survived,");
    s.push_str(&design_columns(os).join(","));
    s.push_str(",error\n");
    for r in records {
        let crowd = if r.crowding.is_infinite() {
            "inf".to_string()
        } else {
            fmt_f64(r.crowding)
        };
        let viol = if r.eval.violation.is_infinite() {
            "inf".to_string()
        } else {
            fmt_f64(r.eval.violation)
        };
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{},{}\n",
            r.id,
            r.generation,
            r.rank,
            crowd,
            r.eval.is_feasible() as u8,
            viol,
            r.survived as u8,
            design_values(os, r).join(","),
            error_of(r)
        ));
    }
    s
}

/// Writes `history.csv`.
pub fn write_history(os: &OptimizeStudy, records: &[Record], dir: &Path) -> Result<(), Error> {
    write(&dir.join(HISTORY_CSV), &history_csv(os, records))
}

/// The front: feasible, non-dominated among every evaluation, one per distinct objective
/// vector (the first evaluated), sorted by the first objective (minimised sense).
pub fn front(_os: &OptimizeStudy, records: &[Record]) -> Vec<usize> {
    let feasible: Vec<&Record> = records.iter().filter(|r| r.eval.is_feasible()).collect();
    let pts: Vec<Vec<f64>> = feasible.iter().map(|r| r.eval.objectives.clone()).collect();
    let mut ids: Vec<usize> = pareto_filter(&pts)
        .into_iter()
        .map(|i| feasible[i].id)
        .collect();
    ids.sort_by(|&a, &b| {
        records[a].eval.objectives[0]
            .total_cmp(&records[b].eval.objectives[0])
            .then(a.cmp(&b))
    });
    ids.dedup_by(|a, b| records[*a].eval.objectives == records[*b].eval.objectives);
    ids
}

/// Ideal and nadir points of the front (minimised sense); a zero range becomes 1.
pub fn normalisation(records: &[Record], front: &[usize]) -> (Vec<f64>, Vec<f64>) {
    let m = records[front[0]].eval.objectives.len();
    let mut lo = vec![f64::INFINITY; m];
    let mut hi = vec![f64::NEG_INFINITY; m];
    for &i in front {
        for (k, f) in records[i].eval.objectives.iter().enumerate() {
            lo[k] = lo[k].min(*f);
            hi[k] = hi[k].max(*f);
        }
    }
    let range = lo
        .iter()
        .zip(&hi)
        .map(|(l, h)| if h > l { h - l } else { 1.0 })
        .collect();
    (lo, range)
}

/// The hypervolume after each generation (module doc).
pub fn convergence(records: &[Record], front: &[usize]) -> Vec<ConvergenceRow> {
    let last = records.last().map_or(0, |r| r.generation);
    let Some(&f0) = front.first() else {
        return Vec::new();
    };
    let (lo, range) = normalisation(records, front);
    let reference = vec![1.1; records[f0].eval.objectives.len()];
    let mut pts: Vec<Vec<f64>> = Vec::new();
    let mut out = Vec::new();
    let (mut n, mut feasible) = (0, 0);
    for g in 0..=last {
        for r in records.iter().filter(|r| r.generation == g) {
            n += 1;
            if r.eval.is_feasible() {
                feasible += 1;
                pts.push(normalise(&r.eval.objectives, &lo, &range));
            }
        }
        pts = pareto_filter(&pts)
            .into_iter()
            .map(|i| pts[i].clone())
            .collect();
        out.push(ConvergenceRow {
            generation: g,
            evaluations: n,
            feasible,
            hypervolume: hypervolume(&pts, &reference),
        });
    }
    out
}

fn normalise(f: &[f64], lo: &[f64], range: &[f64]) -> Vec<f64> {
    f.iter()
        .zip(lo)
        .zip(range)
        .map(|((f, l), r)| (f - l) / r)
        .collect()
}

/// The knee: the front member with the smallest sum of normalised objectives, the one
/// farthest below the line (plane) Σ f̂ = 1 through the extremes of a 2-D front; ties to
/// the first. `None` for an empty front.
pub fn knee(records: &[Record], front: &[usize]) -> Option<usize> {
    let (lo, range) = normalisation(records, front);
    front.iter().copied().min_by(|&a, &b| {
        let s = |i: usize| {
            normalise(&records[i].eval.objectives, &lo, &range)
                .iter()
                .sum::<f64>()
        };
        s(a).total_cmp(&s(b)).then(a.cmp(&b))
    })
}

/// Writes front.csv, convergence.csv and its SVG, the Pareto SVG, summary.md (with
/// `more_md` at its end) and (with `export_designs`) `designs/`.
pub fn write_reports(
    os: &OptimizeStudy,
    records: &[Record],
    front: &[usize],
    dir: &Path,
    export_designs: bool,
    more_md: &str,
) -> Result<(), Error> {
    let mut s = String::from("design,generation,");
    s.push_str(&design_columns(os).join(","));
    s.push('\n');
    for &i in front {
        let r = &records[i];
        s.push_str(&format!(
            "{},{},{}\n",
            r.id,
            r.generation,
            design_values(os, r).join(",")
        ));
    }
    write(&dir.join(FRONT_CSV), &s)?;
    let conv = convergence(records, front);
    let mut c = String::from("generation,evaluations,feasible,hypervolume\n");
    for row in &conv {
        c.push_str(&format!(
            "{},{},{},{}\n",
            row.generation,
            row.evaluations,
            row.feasible,
            fmt_f64(row.hypervolume)
        ));
    }
    write(&dir.join(CONVERGENCE_CSV), &c)?;
    plots::convergence_svg(&dir.join(CONVERGENCE_SVG), &conv)?;
    plots::pareto_svg(&dir.join(PARETO_SVG), os, records, front)?;
    let md = summary_md(os, records, front, &conv) + more_md;
    write(&dir.join(SUMMARY_MD), &md)?;
    if export_designs {
        crate::optimize::designs::export(os, records, front, &dir.join(DESIGNS_DIR))?;
    }
    Ok(())
}

pub(crate) fn objective_label(os: &OptimizeStudy, k: usize) -> String {
    let o = &os.objectives[k];
    format!(
        "{} {}",
        if o.maximize { "max" } else { "min" },
        metric_column(o.metric.name(), o.alpha_deg)
    )
}

fn design_table(os: &OptimizeStudy, records: &[Record], rows: &[(String, usize)]) -> String {
    let mut s = String::from("| | design |");
    for v in &os.variables {
        s.push_str(&format!(" {} |", v.key));
    }
    for o in &os.objectives {
        s.push_str(&format!(
            " {} |",
            metric_column(o.metric.name(), o.alpha_deg)
        ));
    }
    for c in &os.constraints {
        s.push_str(&format!(
            " {} |",
            metric_column(c.metric.name(), c.alpha_deg)
        ));
    }
    s.push('\n');
    s.push_str(&"|---".repeat(2 + os.variables.len() + os.objectives.len() + os.constraints.len()));
    s.push_str("|\n");
    for (label, i) in rows {
        let r = &records[*i];
        s.push_str(&format!("| {label} | {} |", r.id));
        for (v, x) in os.variables.iter().zip(&r.x) {
            s.push_str(&format!(" {} |", fmt_value(&v.value(*x))));
        }
        let cell = |m, a| {
            metric_value(os, &r.rows, m, a)
                .map(fmt_f64)
                .unwrap_or_default()
        };
        for o in &os.objectives {
            s.push_str(&format!(" {} |", cell(o.metric, o.alpha_deg)));
        }
        for c in &os.constraints {
            s.push_str(&format!(" {} |", cell(c.metric, c.alpha_deg)));
        }
        s.push('\n');
    }
    s
}

/// `summary.md`: the search, the knee and the extremes with their parameters.
pub fn summary_md(
    os: &OptimizeStudy,
    records: &[Record],
    front: &[usize],
    conv: &[ConvergenceRow],
) -> String {
    let c = &os.config;
    let feasible = records.iter().filter(|r| r.eval.is_feasible()).count();
    let failed = records
        .iter()
        .filter(|r| r.eval.violation.is_infinite())
        .count();
    let mut s = format!("# Optimisation `{}`\n\n", os.study.name);
    if !os.study.description.is_empty() {
        s.push_str(&format!("{}\n\n", os.study.description));
    }
    s.push_str(&format!(
        "{}, population {}, {} generations after the first, seed {}: {} evaluations, {} feasible, {} failed; {} designs on the front.\n\n",
        match c.algorithm {
            rmct_optimize::Algorithm::Nsga2 => "NSGA-II",
            rmct_optimize::Algorithm::Nsga3 => "NSGA-III",
        }, c.population, os.generations, c.seed, records.len(), feasible, failed, front.len()
    ));
    s.push_str("Objectives: ");
    s.push_str(
        &(0..os.objectives.len())
            .map(|k| objective_label(os, k))
            .collect::<Vec<_>>()
            .join(", "),
    );
    s.push_str(".\n");
    if !os.constraints.is_empty() {
        s.push_str("Constraints: ");
        let cs: Vec<String> = os
            .constraints
            .iter()
            .map(|k| {
                format!(
                    "{} {} {}",
                    metric_column(k.metric.name(), k.alpha_deg),
                    if k.upper { "<=" } else { ">=" },
                    fmt_f64(k.bound)
                )
            })
            .collect();
        s.push_str(&cs.join(", "));
        s.push_str(".\n");
    }
    s.push('\n');
    let Some(knee) = knee(records, front) else {
        s.push_str("No feasible design was found.\n");
        return s;
    };
    if let Some(last) = conv.last() {
        s.push_str(&format!(
            "Hypervolume of the front (objectives normalised by the front, reference 1.1 each): {}.\n\n",
            fmt_f64(last.hypervolume)
        ));
    }
    let mut rows = vec![("knee".to_string(), knee)];
    for k in 0..os.objectives.len() {
        let best = front
            .iter()
            .copied()
            .min_by(|&a, &b| {
                records[a].eval.objectives[k]
                    .total_cmp(&records[b].eval.objectives[k])
                    .then(a.cmp(&b))
            })
            .expect("front not empty");
        rows.push((format!("best: {}", objective_label(os, k)), best));
    }
    s.push_str(
        "The knee (the smallest sum of normalised objectives) and the extremes of the front:\n\n",
    );
    s.push_str(&design_table(os, records, &rows));
    s
}
