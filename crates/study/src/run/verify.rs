//! The `[verify]` step: after a complete (unsharded or merged-then-resumed) network run, the
//! best `top` rows of each verified metric are evaluated again at the mesh level, and
//! `verify.csv` compares the two levels (value, difference and rank at each level).
//!
//! - Selection: per metric, the rows with a value and no error, best first by the metric's
//!   direction, ties by point index; the first `top` of them.
//! - Each selected design point is evaluated once at the mesh level
//!   ([`crate::model::fidelity::mesh_static_metrics`] at its α, `[models] mesh`), in parallel
//!   (`jobs` threads); every finished point is appended to `verify.jsonl` at once, so an
//!   interrupted verify keeps its work and `--resume` evaluates only the missing points. At the
//!   end `verify.jsonl` is rewritten in point order, and `verify.csv` is written: both are
//!   functions of the rows and the study, whatever `jobs`, sharding or interruptions.
//! - Ranks: `rank_network` is the position among the selected rows by the network value
//!   (1 = best), `rank_mesh` the position among the same rows by the mesh value (empty when the
//!   mesh evaluation failed).

use crate::error::Error;
use crate::model::fidelity::mesh_static_metrics;
use crate::model::metrics::{natural_freq_hz, Metric};
use crate::output::export::verify::{VERIFY_CSV, VERIFY_JSONL};
use crate::output::export::{fmt_f64, ResultsTable};
use crate::spec::study::Study;
use rmct_core::units::deg_to_rad;
use rmct_core::Named;
use std::collections::{BTreeMap, BTreeSet};
use std::io::Write;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

/// Per verified metric: the selected rows (point index, table row, network value), best first.
type Selection = BTreeMap<Metric, Vec<(usize, usize, f64)>>;

/// One design point at the mesh level: its verified metrics, or why it failed.
type MeshRow = Result<BTreeMap<Metric, Option<f64>>, String>;

/// Runs the verify step of `study` over the complete results `table` in `dir`. `Ok(false)`: it
/// was stopped by `stop` (the finished points are kept in `verify.jsonl`). `progress(done, total)`
/// is called before the first point and after each, on the calling thread.
pub fn run_verify(
    study: &Study,
    dir: &Path,
    table: &ResultsTable,
    jobs: usize,
    stop: &AtomicBool,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<bool, Error> {
    let Some(v) = &study.verify else {
        return Ok(true);
    };
    let selected = select(study, table)?;
    let needed: BTreeSet<usize> = selected.values().flatten().map(|s| s.0).collect();
    let level = study.models.mesh.name();
    let jsonl = dir.join(VERIFY_JSONL);
    // points already verified (a previous, interrupted verify of this study)
    let mut done: BTreeMap<usize, MeshRow> = BTreeMap::new();
    if let Ok(text) = std::fs::read_to_string(&jsonl) {
        for line in text.lines() {
            if let Some((p, row)) = parse_line(line, level, &v.metrics) {
                if needed.contains(&p) {
                    done.insert(p, row);
                }
            }
        }
    }
    let todo: Vec<usize> = needed
        .iter()
        .copied()
        .filter(|p| !done.contains_key(p))
        .collect();
    // the cache as kept, then every new point appended as it finishes
    write(
        &jsonl,
        &done
            .iter()
            .map(|(p, r)| line(*p, level, r))
            .collect::<String>(),
    )?;
    let mut file = std::fs::OpenOptions::new()
        .append(true)
        .open(&jsonl)
        .map_err(|e| Error::io(&jsonl, e))?;
    progress(done.len(), needed.len());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()?;
    let (tx, rx) = mpsc::channel::<(usize, MeshRow)>();
    let next = AtomicUsize::new(0);
    let mut io_error = None;
    std::thread::scope(|scope| {
        let (todo, next) = (&todo, &next);
        scope.spawn(move || {
            pool.scope(|s| {
                for _ in 0..jobs.max(1) {
                    let tx = tx.clone();
                    s.spawn(move |_| loop {
                        if stop.load(Ordering::SeqCst) {
                            break;
                        }
                        let i = next.fetch_add(1, Ordering::SeqCst);
                        let Some(&p) = todo.get(i) else { break };
                        if tx.send((p, mesh_row(study, p))).is_err() {
                            break;
                        }
                    });
                }
            });
            drop(tx);
        });
        for (p, row) in rx {
            if io_error.is_none() {
                let l = line(p, level, &row);
                if let Err(e) = file.write_all(l.as_bytes()).and_then(|_| file.flush()) {
                    io_error = Some(Error::io(&jsonl, e));
                    stop.store(true, Ordering::SeqCst);
                }
            }
            done.insert(p, row);
            progress(done.len(), needed.len());
        }
    });
    if let Some(e) = io_error {
        return Err(e);
    }
    if done.len() < needed.len() {
        return Ok(false);
    }
    write(
        &jsonl,
        &done
            .iter()
            .map(|(p, r)| line(*p, level, r))
            .collect::<String>(),
    )?;
    write(
        &dir.join(VERIFY_CSV),
        &verify_csv(study, table, &selected, &done),
    )?;
    Ok(true)
}

/// Per verified metric: the selected rows (point index, table row, network value), best first.
fn select(study: &Study, table: &ResultsTable) -> Result<Selection, Error> {
    let v = study.verify.as_ref().expect("verify");
    let err = table.column("error");
    let mut out = BTreeMap::new();
    for &m in &v.metrics {
        let col = table.column(m.name()).ok_or_else(|| {
            Error::Inconsistent(crate::error::Inconsistency::MissingColumn {
                what: "verify",
                column: m.name().to_string(),
            })
        })?;
        let larger = m.larger_is_better().unwrap_or(true);
        let mut rows: Vec<(usize, usize, f64)> = (0..table.rows.len())
            .filter(|&r| err.is_none_or(|e| table.rows[r][e].is_empty()))
            .filter_map(|r| {
                let p = table.rows[r][0].parse::<usize>().ok()?;
                Some((p, r, table.number(r, col)?))
            })
            .collect();
        rows.sort_by(|a, b| {
            let o = a.2.total_cmp(&b.2);
            (if larger { o.reverse() } else { o }).then(a.0.cmp(&b.0))
        });
        rows.truncate(v.top);
        out.insert(m, rows);
    }
    Ok(out)
}

/// Design point `p` at the mesh level: the verified metrics.
fn mesh_row(study: &Study, p: usize) -> MeshRow {
    let run = || -> Result<BTreeMap<Metric, Option<f64>>, Error> {
        let inp = study.point_inputs(&study.point(p))?;
        let design = study
            .point_design(&inp.overrides)
            .map_err(Error::InvalidDesign)?;
        let s = crate::model::precision::clean(mesh_static_metrics(
            &design,
            study.models.mesh,
            deg_to_rad(inp.alpha_deg),
        )?);
        let mut out = BTreeMap::new();
        for &m in &study.verify.as_ref().expect("verify").metrics {
            out.insert(
                m,
                match m {
                    Metric::StiffnessNmPerRad => Some(s.stiffness_nm_per_rad),
                    Metric::SlipTorqueNm => Some(s.slip_torque_nm),
                    Metric::TorqueRipplePct => Some(s.torque_ripple_pct),
                    Metric::NaturalFreqHz => natural_freq_hz(
                        s.stiffness_nm_per_rad,
                        design.propeller.inertia_z_kg_m2.value,
                    ),
                    _ => None,
                },
            );
        }
        Ok(out)
    };
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(run)) {
        Ok(Ok(m)) => Ok(m),
        Ok(Err(e)) => Err(one_line(&e.report())),
        Err(_) => Err("mesh level panicked".into()),
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// One `verify.jsonl` line.
fn line(p: usize, level: &str, row: &MeshRow) -> String {
    let v = match row {
        Ok(m) => serde_json::json!({
            "point": p,
            "mesh": level,
            // numbers as their shortest round-trip text: read back bit for bit on --resume
            "metrics": m.iter().map(|(k, v)| (k.name().to_string(), serde_json::json!(v.map(|x| x.to_string())))).collect::<serde_json::Map<_, _>>(),
            "error": null,
        }),
        Err(e) => serde_json::json!({ "point": p, "mesh": level, "metrics": {}, "error": e }),
    };
    v.to_string() + "\n"
}

/// A `verify.jsonl` line of this mesh level holding every verified metric.
fn parse_line(l: &str, level: &str, metrics: &[Metric]) -> Option<(usize, MeshRow)> {
    let v: serde_json::Value = serde_json::from_str(l).ok()?;
    if v["mesh"].as_str()? != level {
        return None;
    }
    let p = v["point"].as_u64()? as usize;
    if let Some(e) = v["error"].as_str() {
        return Some((p, Err(e.to_string())));
    }
    let mut out = BTreeMap::new();
    for &m in metrics {
        let x = v["metrics"].get(m.name())?;
        out.insert(
            m,
            if x.is_null() {
                None
            } else {
                Some(x.as_str()?.parse::<f64>().ok()?)
            },
        );
    }
    Some((p, Ok(out)))
}

/// The text of `verify.csv`.
fn verify_csv(
    study: &Study,
    table: &ResultsTable,
    selected: &Selection,
    done: &BTreeMap<usize, MeshRow>,
) -> String {
    let params = table.param_columns();
    let mut head = vec!["point".to_string()];
    head.extend(params.iter().map(|&c| table.headers[c].clone()));
    head.extend(
        [
            "metric",
            "network",
            "mesh",
            "difference",
            "difference_pct",
            "rank_network",
            "rank_mesh",
            "error",
        ]
        .map(String::from),
    );
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&head).expect("in memory");
    let v = study.verify.as_ref().expect("verify");
    for m in &v.metrics {
        let rows = &selected[m];
        let mesh = |p: usize| {
            done.get(&p)
                .and_then(|r| r.as_ref().ok()?.get(m).copied().flatten())
        };
        let larger = m.larger_is_better().unwrap_or(true);
        let mut by_mesh: Vec<(usize, f64)> = rows
            .iter()
            .filter_map(|r| Some((r.0, mesh(r.0)?)))
            .collect();
        by_mesh.sort_by(|a, b| {
            let o = a.1.total_cmp(&b.1);
            (if larger { o.reverse() } else { o }).then(a.0.cmp(&b.0))
        });
        for (rank, &(p, r, net)) in rows.iter().enumerate() {
            let mut cells = vec![p.to_string()];
            cells.extend(params.iter().map(|&c| table.rows[r][c].clone()));
            cells.push(m.name().to_string());
            cells.push(fmt_f64(net));
            let x = mesh(p);
            let f = |o: Option<f64>| o.map_or(String::new(), fmt_f64);
            cells.push(f(x));
            cells.push(f(x.map(|x| x - net)));
            cells.push(f(x
                .filter(|_| net != 0.0)
                .map(|x| 100.0 * (x - net) / net.abs())));
            cells.push((rank + 1).to_string());
            cells.push(
                by_mesh
                    .iter()
                    .position(|q| q.0 == p)
                    .map_or(String::new(), |i| (i + 1).to_string()),
            );
            cells.push(match done.get(&p) {
                Some(Err(e)) => e.clone(),
                _ => String::new(),
            });
            w.write_record(&cells).expect("in memory");
        }
    }
    String::from_utf8(w.into_inner().expect("in memory")).expect("utf-8")
}

fn write(path: &Path, text: &str) -> Result<(), Error> {
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}

/// Removes the `[verify]` outputs of `dir` before its rows change: `verify.csv` always, and the
/// mesh evaluations of `verify.jsonl` unless `resume` (a resumed run is the same study: its
/// cached mesh values still hold).
pub fn clear_outputs(dir: &Path, resume: bool) {
    let _ = std::fs::remove_file(dir.join(VERIFY_CSV));
    if !resume {
        let _ = std::fs::remove_file(dir.join(VERIFY_JSONL));
    }
}
