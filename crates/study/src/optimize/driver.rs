//! The search loop: generation 0 (a Latin hypercube), then offspring → one batch of
//! evaluations → survival, for each generation; a checkpoint after each one; the reports at
//! the end ([`super::report`]).
//!
//! Resume ([`OptimizeOptions::resume`]) replays the stored evaluations through the same steps
//! (the designs recomputed from the seed must equal the stored ones) and continues: the files
//! are the same bytes as those of a run never stopped, because every output is a function of
//! the evaluations and the evaluations are a function of the seed.

use crate::error::Error;
use crate::evaluate::PointResult;
use crate::optimize::batch::{design_point, evaluate_batch, to_evaluation};
use crate::optimize::checkpoint::{Checkpoint, StoredEvaluation};
use crate::optimize::report;
use crate::optimize::spec::OptimizeStudy;
use crate::run::lock::DirLock;
use rmct_optimize::{Evaluation, Member, Optimizer};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

pub use crate::optimize::record::Record;

/// How to run.
#[derive(Debug, Clone)]
pub struct OptimizeOptions {
    /// Worker threads (the files do not depend on it).
    pub jobs: usize,
    /// Continue from the directory's checkpoint.
    pub resume: bool,
    /// Write one design file per front member into `designs/`.
    pub export_designs: bool,
    /// Set to stop after the generation in progress (its checkpoint is written).
    pub stop: Arc<AtomicBool>,
}

/// Receives progress (on the calling thread).
pub trait OptimizeObserver {
    /// After generation `generation` of `last` is checkpointed; `evaluations` so far.
    fn generation_done(&mut self, _generation: u64, _last: u64, _evaluations: usize) {}
}

/// An observer that ignores everything.
#[derive(Debug, Default, Clone, Copy)]
pub struct Quiet;
impl OptimizeObserver for Quiet {}

/// What a run did.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizeSummary {
    /// Directory written.
    pub out_dir: PathBuf,
    /// Generations replayed from the checkpoint (0: a fresh run).
    pub resumed_generations: u64,
    /// Every evaluated design.
    pub evaluations: usize,
    /// Feasible evaluated designs.
    pub feasible: usize,
    /// Designs on the final front.
    pub front_size: usize,
    /// Stopped before the last generation (continue with resume).
    pub interrupted: bool,
}

/// The records and the population after a whole number of generations.
struct State {
    records: Vec<Record>,
    population: Vec<Member>,
}

impl State {
    /// Adds generation `g`'s evaluated designs and runs the survival.
    fn step(
        &mut self,
        os: &OptimizeStudy,
        opt: &Optimizer,
        xs: Vec<Vec<f64>>,
        rows: Vec<Vec<PointResult>>,
        g: u64,
    ) -> Result<(), Error> {
        let first = self.records.len();
        for (j, (x, r)) in xs.into_iter().zip(rows).enumerate() {
            self.records.push(Record {
                id: first + j,
                generation: g,
                eval: to_evaluation(os, &r),
                x,
                rows: r,
                rank: 0,
                crowding: 0.0,
                survived: false,
            });
        }
        let np = self.population.len();
        let set: Vec<(Vec<f64>, Evaluation)> = self
            .population
            .iter()
            .map(|m| (m.x.clone(), m.eval.clone()))
            .chain(
                self.records[first..]
                    .iter()
                    .map(|r| (r.x.clone(), r.eval.clone())),
            )
            .collect();
        let s = opt.survive(set, g)?;
        for (j, rec) in self.records[first..].iter_mut().enumerate() {
            rec.rank = s.ranks[np + j];
            rec.crowding = s.crowding[np + j];
            rec.survived = s.survived[np + j];
        }
        self.population = s.population;
        Ok(())
    }

    fn checkpoint(&self, fingerprint: &str, g: u64) -> Checkpoint {
        Checkpoint {
            format: 1,
            fingerprint: fingerprint.to_string(),
            generation: g,
            evaluations: self
                .records
                .iter()
                .map(|r| StoredEvaluation::new(r.generation, &r.x, &r.rows))
                .collect(),
        }
    }
}

/// The designs generation `g` evaluates.
fn designs(opt: &Optimizer, pop: &[Member], g: u64) -> Vec<Vec<f64>> {
    if g == 0 {
        opt.initial()
    } else {
        opt.offspring(pop, g)
    }
}

/// Replays a checkpoint; the next generation to run.
fn replay(
    os: &OptimizeStudy,
    opt: &Optimizer,
    cp: &Checkpoint,
    state: &mut State,
    dir: &Path,
) -> Result<u64, Error> {
    let bad = |m: String| Error::Output {
        path: dir.join(crate::optimize::checkpoint::CHECKPOINT_JSON),
        message: format!("--resume: {m}"),
    };
    let mut stored = cp.evaluations.iter().peekable();
    for g in 0..=cp.generation {
        let xs = designs(opt, &state.population, g);
        let mut rows = Vec::with_capacity(xs.len());
        for x in &xs {
            let s = stored
                .next()
                .filter(|s| s.generation == g)
                .ok_or_else(|| bad(format!("generation {g} is incomplete")))?;
            let genes = s.genes().ok_or_else(|| bad("corrupt genes".into()))?;
            if genes
                .iter()
                .map(|v| v.to_bits())
                .ne(x.iter().map(|v| v.to_bits()))
            {
                return Err(bad(format!(
                    "generation {g}'s designs differ from this study's search"
                )));
            }
            let id = state.records.len() + rows.len();
            let mut design_rows = Vec::with_capacity(os.alphas_deg.len());
            for k in 0..os.alphas_deg.len() {
                let p = design_point(os, id, x, k);
                let metrics = s
                    .row_metrics(k)
                    .filter(|m| m.len() == os.study.metrics.len())
                    .ok_or_else(|| bad("corrupt metric values".into()))?;
                design_rows.push(PointResult {
                    point: p.index,
                    values: p.values,
                    metrics,
                    error: s.errors.get(k).cloned().flatten(),
                    note: None,
                });
            }
            rows.push(design_rows);
        }
        state.step(os, opt, xs, rows, g)?;
    }
    if stored.peek().is_some() {
        return Err(bad("evaluations after the last complete generation".into()));
    }
    Ok(cp.generation + 1)
}

/// Runs (or resumes) the search of `os` into `out_dir` (module doc).
pub fn optimize(
    os: &OptimizeStudy,
    out_dir: &Path,
    options: &OptimizeOptions,
    observer: &mut dyn OptimizeObserver,
) -> Result<OptimizeSummary, Error> {
    std::fs::create_dir_all(out_dir).map_err(|e| Error::io(out_dir, e))?;
    let _lock = DirLock::acquire(out_dir)?;
    let opt = os.optimizer();
    let fingerprint = format!(
        "{} rmct {}",
        os.study.input_sha256(),
        env!("CARGO_PKG_VERSION")
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs.max(1))
        .build()?;
    let mut state = State {
        records: Vec::new(),
        population: Vec::new(),
    };
    let mut next = 0;
    if options.resume {
        if let Some(cp) = Checkpoint::read(out_dir)? {
            if cp.fingerprint != fingerprint {
                return Err(Error::Output {
                    path: out_dir.to_path_buf(),
                    message: "--resume: this directory holds another optimisation (the file, base design or tool version changed); use a fresh --out".into(),
                });
            }
            next = replay(os, &opt, &cp, &mut state, out_dir)?;
        }
    }
    let resumed_generations = next;
    // reports describe a finished search only
    report::remove_reports(out_dir);
    let mut interrupted = false;
    for g in next..=os.generations {
        if options.stop.load(Ordering::SeqCst) {
            interrupted = true;
            break;
        }
        let xs = designs(&opt, &state.population, g);
        let rows = evaluate_batch(os, &xs, state.records.len(), &pool);
        state.step(os, &opt, xs, rows, g)?;
        state.checkpoint(&fingerprint, g).write(out_dir)?;
        report::write_history(os, &state.records, out_dir)?;
        observer.generation_done(g, os.generations, state.records.len());
    }
    if state.records.is_empty() {
        return Ok(OptimizeSummary {
            out_dir: out_dir.to_path_buf(),
            resumed_generations,
            evaluations: 0,
            feasible: 0,
            front_size: 0,
            interrupted,
        });
    }
    report::write_history(os, &state.records, out_dir)?;
    let front = report::front(os, &state.records);
    if !interrupted {
        // the front at the mesh level first: its section ends summary.md
        let mesh_md = if os.verify_front {
            crate::optimize::verify_front::write_front_mesh(
                os,
                &state.records,
                &front,
                out_dir,
                &pool,
            )?
        } else {
            String::new()
        };
        report::write_reports(
            os,
            &state.records,
            &front,
            out_dir,
            options.export_designs,
            &mesh_md,
        )?;
    }
    Ok(OptimizeSummary {
        out_dir: out_dir.to_path_buf(),
        resumed_generations,
        evaluations: state.records.len(),
        feasible: state
            .records
            .iter()
            .filter(|r| r.eval.is_feasible())
            .count(),
        front_size: front.len(),
        interrupted,
    })
}
