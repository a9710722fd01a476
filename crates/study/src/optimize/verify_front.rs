//! The front at the mesh level (`[optimize] verify_front = true`): the search runs on the
//! fast network; at its end every member of the final front is evaluated again, each of its
//! rows, with the study's static metrics at the mesh level (`[models] mesh`, the level of
//! `[models] fidelity = "mesh"`: [`crate::model::fidelity::static_metrics_at`]); the other
//! metrics (mass, magnet health, dynamic and servo runs) are the same models as in the search.
//!
//! `front_mesh.csv` has front.csv's columns with the mesh-level rows' values, then
//! `feasible` (the constraints at the mesh level), `on_front` (feasible and non-dominated
//! among the re-evaluated members: the front the mesh level keeps) and `error`. summary.md
//! gets a section: how many members stay on the front, the objectives at both levels, and the
//! members that drop off.
//!
//! The re-evaluation is one parallel batch, collected in order: the same bytes at any
//! `--jobs`. It runs only after the last generation; a run resumed after an interruption
//! during it evaluates the front again (its rows are a function of the designs).

use crate::error::Error;
use crate::evaluate::{evaluate, PointResult};
use crate::model::fidelity::Fidelity;
use crate::optimize::batch::{design_point, metric_value, to_evaluation};
use crate::optimize::record::Record;
use crate::optimize::report::{
    design_columns, design_values, error_of, objective_label, write, FRONT_MESH_CSV,
};
use crate::optimize::spec::OptimizeStudy;
use rayon::prelude::*;
use rmct_core::Named;
use rmct_optimize::pareto_filter;
use std::path::Path;

/// The front's members re-evaluated at the mesh level, in the order of `front`.
pub fn evaluate_front(
    os: &OptimizeStudy,
    records: &[Record],
    front: &[usize],
    pool: &rayon::ThreadPool,
) -> Vec<Record> {
    let mut mesh_study = os.study.clone();
    mesh_study.models.fidelity = Fidelity::Mesh;
    let na = os.alphas_deg.len();
    let flat: Vec<PointResult> = pool.install(|| {
        (0..front.len() * na)
            .into_par_iter()
            .map(|j| {
                let r = &records[front[j / na]];
                evaluate(&mesh_study, &design_point(os, r.id, &r.x, j % na))
            })
            .collect()
    });
    front
        .iter()
        .zip(flat.chunks(na))
        .map(|(&i, rows)| {
            let mut r = records[i].clone();
            r.rows = rows.to_vec();
            r.eval = to_evaluation(os, &r.rows);
            r
        })
        .collect()
}

/// Which of `mesh` (re-evaluated members) are feasible and non-dominated among themselves.
pub fn on_mesh_front(mesh: &[Record]) -> Vec<bool> {
    let feasible: Vec<usize> = (0..mesh.len())
        .filter(|&i| mesh[i].eval.is_feasible())
        .collect();
    let pts: Vec<Vec<f64>> = feasible
        .iter()
        .map(|&i| mesh[i].eval.objectives.clone())
        .collect();
    let mut on = vec![false; mesh.len()];
    for k in pareto_filter(&pts) {
        on[feasible[k]] = true;
    }
    on
}

/// `front_mesh.csv` (module doc).
pub fn front_mesh_csv(os: &OptimizeStudy, mesh: &[Record]) -> String {
    let on = on_mesh_front(mesh);
    let mut s = String::from("design,generation,");
    s.push_str(&design_columns(os).join(","));
    s.push_str(",feasible,on_front,error\n");
    for (r, on) in mesh.iter().zip(on) {
        s.push_str(&format!(
            "{},{},{},{},{},{}\n",
            r.id,
            r.generation,
            design_values(os, r).join(","),
            r.eval.is_feasible(),
            on,
            error_of(r)
        ));
    }
    s
}

/// summary.md's section on the front at the mesh level (module doc).
pub fn summary_section(os: &OptimizeStudy, network: &[Record], mesh: &[Record]) -> String {
    let on = on_mesh_front(mesh);
    let kept = on.iter().filter(|x| **x).count();
    let level = os.study.models.mesh.name();
    let mut s = format!(
        "\n## The front at the mesh level\n\nThe {} designs of the front, evaluated again with \
         their static metrics at the {level} mesh level ({FRONT_MESH_CSV}): {kept} stay \
         feasible and non-dominated among them.\n\n| design |",
        mesh.len()
    );
    for k in 0..os.objectives.len() {
        s.push_str(&format!(" {} network | mesh | Δ |", objective_label(os, k)));
    }
    s.push_str(" on the front at the mesh level |\n|---|");
    s.push_str(&"---|---|---|".repeat(os.objectives.len()));
    s.push_str("---|\n");
    for ((n, m), on) in network.iter().zip(mesh).zip(&on) {
        s.push_str(&format!("| {} |", n.id));
        for o in &os.objectives {
            let a = metric_value(os, &n.rows, o.metric, o.alpha_deg);
            let b = metric_value(os, &m.rows, o.metric, o.alpha_deg);
            let d = match (a, b) {
                (Some(a), Some(b)) if a != 0.0 => format!("{:+.1} %", 100.0 * (b - a) / a.abs()),
                _ => String::new(),
            };
            let f = |v: Option<f64>| v.map(|v| format!("{v:.4}")).unwrap_or_default();
            s.push_str(&format!(" {} | {} | {d} |", f(a), f(b)));
        }
        let why = if *on {
            "yes".to_string()
        } else if !m.eval.is_feasible() {
            let e = error_of(m);
            if e.is_empty() {
                "no: infeasible".into()
            } else {
                format!("no: {}", e.trim_matches('"'))
            }
        } else {
            "no: dominated".into()
        };
        s.push_str(&format!(" {why} |\n"));
    }
    s
}

/// Evaluates the front at the mesh level and writes `front_mesh.csv`; returns summary.md's
/// section.
pub fn write_front_mesh(
    os: &OptimizeStudy,
    records: &[Record],
    front: &[usize],
    dir: &Path,
    pool: &rayon::ThreadPool,
) -> Result<String, Error> {
    let mesh = evaluate_front(os, records, front, pool);
    write(&dir.join(FRONT_MESH_CSV), &front_mesh_csv(os, &mesh))?;
    let network: Vec<Record> = front.iter().map(|&i| records[i].clone()).collect();
    Ok(summary_section(os, &network, &mesh))
}
