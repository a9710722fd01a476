//! The parallel runner: `Runner::new(&study, out_dir).jobs(n).shard(s).resume(true)
//! .stop_flag(flag).observer(obs).run()`.
//!
//! Workers (a rayon pool of `jobs` threads) take design points in index order from a shared
//! counter; the calling thread writes each row as soon as every earlier row is written, and
//! flushes it. Rows therefore appear in design-point order whatever `jobs`, and at any moment
//! the files hold a prefix of the final ones. On stop (Ctrl-C) workers take no new point,
//! finish the ones in hand, and those are written too: the files stay a clean prefix, which
//! `resume` continues.
//!
//! Memory does not grow with the number of points: a worker takes point `i` only once every
//! row before `i − WINDOW` is written (`WINDOW` = 8 per worker, at least 64), so a slow point
//! holds back at most that many finished rows. The run holds the output directory's lock
//! ([`crate::run::lock`]) from start to end.

use crate::error::Error;
use crate::evaluate::{evaluate, PointResult};
use crate::output::export::{
    csv_header, csv_line, files, jsonl::json_line, study_json::study_json, write_reports,
    ResultsTable,
};
use crate::run::lock::DirLock;
use crate::run::shard::Shard;
use crate::spec::study::{DesignPoint, Study};
use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{mpsc, Arc, Condvar, Mutex};
use std::time::Duration;

/// Rows a worker may run ahead of the writer, per worker (see the module doc).
const WINDOW_PER_JOB: usize = 8;

/// Receives progress from the runner (on the calling thread). The library never prints: the
/// command line implements this with a progress bar or plain lines.
pub trait Observer {
    /// Before the first row: `total` points in this run's slice, `already_done` kept by resume.
    fn started(&mut self, _total: usize, _already_done: usize) {}
    /// After each row is written; `done` counts rows in the files (resumed ones included).
    fn row_written(&mut self, _row: &PointResult, _done: usize, _total: usize) {}
    /// During `[verify]`, before its first point and after each: `done` of the `total` points
    /// re-evaluated at the mesh level (those kept from an interrupted verify included).
    fn verify_progress(&mut self, _done: usize, _total: usize) {}
    /// At the end.
    fn finished(&mut self, _summary: &RunSummary) {}
}

/// An observer that ignores everything.
#[derive(Debug, Default, Clone, Copy)]
pub struct Silent;
impl Observer for Silent {}

/// What a run did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// Directory written (the shard sub-directory for a shard).
    pub out_dir: PathBuf,
    /// Points in this run's slice.
    pub points: usize,
    /// Rows kept from a previous partial run.
    pub resumed: usize,
    /// Rows evaluated by this run.
    pub evaluated: usize,
    /// Rows in the files with an error (resumed ones included).
    pub failed: usize,
    /// Stopped before the last point.
    pub interrupted: bool,
}

impl RunSummary {
    /// Every point of the slice has a row.
    pub fn complete(&self) -> bool {
        self.resumed + self.evaluated == self.points
    }
}

/// Runs a study into an output directory.
pub struct Runner<'a> {
    study: &'a Study,
    out_dir: PathBuf,
    jobs: usize,
    shard: Option<Shard>,
    resume: bool,
    overwrite: bool,
    stop: Arc<AtomicBool>,
    observer: Box<dyn Observer + 'a>,
}

impl<'a> Runner<'a> {
    /// A runner writing into `out_dir`. Defaults: all cores, whole study, fresh files, no stop
    /// flag, silent.
    pub fn new(study: &'a Study, out_dir: impl Into<PathBuf>) -> Self {
        Self {
            study,
            out_dir: out_dir.into(),
            jobs: std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1),
            shard: None,
            resume: false,
            overwrite: false,
            stop: Arc::new(AtomicBool::new(false)),
            observer: Box::new(Silent),
        }
    }
    /// Worker threads (at least 1).
    pub fn jobs(mut self, jobs: usize) -> Self {
        self.jobs = jobs.max(1);
        self
    }
    /// Run only one shard; it writes into `out_dir/shard-I-of-N/`.
    pub fn shard(mut self, shard: Option<Shard>) -> Self {
        self.shard = shard;
        self
    }
    /// Continue a partial output directory of the same study.
    pub fn resume(mut self, resume: bool) -> Self {
        self.resume = resume;
        self
    }
    /// Replace another study's results in the output directory (refused otherwise; see
    /// [`crate::run::guard`]).
    pub fn overwrite(mut self, overwrite: bool) -> Self {
        self.overwrite = overwrite;
        self
    }
    /// A flag that stops the run cleanly when set (e.g. by a Ctrl-C handler).
    pub fn stop_flag(mut self, stop: Arc<AtomicBool>) -> Self {
        self.stop = stop;
        self
    }
    /// Progress observer.
    pub fn observer(mut self, observer: impl Observer + 'a) -> Self {
        self.observer = Box::new(observer);
        self
    }

    /// The directory this runner writes.
    pub fn target_dir(&self) -> PathBuf {
        match self.shard {
            Some(s) => self.out_dir.join(s.dir_name()),
            None => self.out_dir.clone(),
        }
    }

    /// Runs (see the module doc).
    pub fn run(mut self) -> Result<RunSummary, Error> {
        let dir = self.target_dir();
        std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
        let _lock = DirLock::acquire(&dir)?;
        let sj = study_json(self.study);
        let sj_path = dir.join(files::STUDY_JSON);
        crate::run::guard::check_dir(&dir, &sj, self.resume, self.overwrite)?;
        // this run's slice: points first, first + step, … (computed one at a time)
        let (first, step) = self.shard.map_or((0, 1), |s| (s.index, s.count));
        let n_all = self.study.point_count();
        let len = if n_all > first {
            (n_all - first).div_ceil(step)
        } else {
            0
        };
        let study_ref = self.study;
        let at = move |j: usize| study_ref.point(first + j * step);
        let csv_path = dir.join(files::RESULTS_CSV);
        let jsonl_path = dir.join(files::RESULTS_JSONL);
        let header = csv_header(self.study);
        // checked before anything is rewritten: a refused resume leaves the directory as it was
        let (kept, failed_kept) = if self.resume {
            keep_prefix(self.study, &csv_path, &jsonl_path, &header, len, &at)?
        } else {
            (0, 0)
        };
        // reports describe a complete table only: drop stale ones before rows change
        let _ = std::fs::remove_file(dir.join(files::SUMMARY_MD));
        crate::run::verify::clear_outputs(&dir, self.resume);
        let _ = std::fs::remove_dir_all(dir.join(files::PLOTS_DIR));
        write_file(&sj_path, &sj)?;
        if let Some(s) = self.shard {
            let text = serde_json::to_string_pretty(
                &serde_json::json!({ "index": s.index + 1, "count": s.count }),
            )
            .expect("json")
                + "\n";
            write_file(&dir.join(files::SHARD_JSON), &text)?;
        }
        if kept == 0 {
            write_file(&csv_path, &header)?;
            write_file(&jsonl_path, "")?;
        }
        let mut csv = append(&csv_path)?;
        let mut jsonl = append(&jsonl_path)?;
        self.observer.started(len, kept);
        let mut failed = failed_kept;
        let mut written = 0usize;
        let mut io_error: Option<Error> = None;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(self.jobs)
            .build()?;
        let next = AtomicUsize::new(0);
        // rows written so far, for the workers' look-ahead window
        let progress = (Mutex::new(0usize), Condvar::new());
        let window = (WINDOW_PER_JOB * self.jobs).max(64);
        let (tx, rx) = mpsc::channel::<(usize, PointResult)>();
        let (study, stop, jobs, at) = (self.study, &self.stop, self.jobs, &at);
        std::thread::scope(|scope| {
            let next = &next;
            let progress = &progress;
            scope.spawn(move || {
                pool.scope(|s| {
                    for _ in 0..jobs {
                        let tx = tx.clone();
                        s.spawn(move |_| loop {
                            if stop.load(Ordering::SeqCst) {
                                break;
                            }
                            let i = next.fetch_add(1, Ordering::SeqCst);
                            if kept + i >= len {
                                break;
                            }
                            if !wait_for_window(progress, i, window, stop) {
                                break;
                            }
                            if tx.send((i, evaluate(study, &at(kept + i)))).is_err() {
                                break;
                            }
                        });
                    }
                });
                drop(tx);
            });
            let mut pending = BTreeMap::new();
            for (i, row) in rx {
                pending.insert(i, row);
                while let Some(row) = pending.remove(&written) {
                    if io_error.is_none() {
                        let res = write_row(&mut csv, &csv_path, &csv_line(&row)).and_then(|_| {
                            write_row(&mut jsonl, &jsonl_path, &json_line(study, &row))
                        });
                        if let Err(e) = res {
                            io_error = Some(e);
                            stop.store(true, Ordering::SeqCst);
                        }
                    }
                    failed += row.error.is_some() as usize;
                    written += 1;
                    *progress.0.lock().unwrap_or_else(|e| e.into_inner()) = written;
                    progress.1.notify_all();
                    self.observer.row_written(&row, kept + written, len);
                }
            }
        });
        if let Some(e) = io_error {
            return Err(e);
        }
        let mut summary = RunSummary {
            out_dir: dir.clone(),
            points: len,
            resumed: kept,
            evaluated: written,
            failed,
            interrupted: kept + written < len,
        };
        if summary.complete() && self.shard.is_none() {
            let table = ResultsTable::read(&csv_path)?;
            // `[verify]`: the mesh level on the best rows, before the reports that show it
            let observer = &mut self.observer;
            let mut progress = |done: usize, total: usize| observer.verify_progress(done, total);
            if crate::run::verify::run_verify(
                self.study,
                &dir,
                &table,
                self.jobs,
                &self.stop,
                &mut progress,
            )? {
                write_reports(
                    &dir,
                    &self.study.name,
                    crate::output::export::curves::CurveLaws::Study(self.study),
                    &table,
                )?;
            } else {
                summary.interrupted = true;
            }
        }
        self.observer.finished(&summary);
        Ok(summary)
    }
}

/// Blocks until point `i` (of the remaining ones) is within `window` of the rows written;
/// `false` if the run is stopped meanwhile.
fn wait_for_window(
    progress: &(Mutex<usize>, Condvar),
    i: usize,
    window: usize,
    stop: &AtomicBool,
) -> bool {
    let mut written = progress.0.lock().unwrap_or_else(|e| e.into_inner());
    while i >= *written + window {
        if stop.load(Ordering::SeqCst) {
            return false;
        }
        written = progress
            .1
            .wait_timeout(written, Duration::from_millis(100))
            .unwrap_or_else(|e| e.into_inner())
            .0;
    }
    true
}

fn write_file(path: &Path, text: &str) -> Result<(), Error> {
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}

fn append(path: &Path) -> Result<File, Error> {
    OpenOptions::new()
        .append(true)
        .open(path)
        .map_err(|e| Error::io(path, e))
}

fn write_row(f: &mut File, path: &Path, line: &str) -> Result<(), Error> {
    f.write_all(line.as_bytes())
        .and_then(|_| f.flush())
        .map_err(|e| Error::io(path, e))
}

/// Complete lines of a file (a partial last line, from a kill mid-write, is dropped).
fn complete_lines(text: &str) -> Vec<&str> {
    let mut v: Vec<&str> = text.split_inclusive('\n').collect();
    if v.last().is_some_and(|l| !l.ends_with('\n')) {
        v.pop();
    }
    v
}

/// Leading `point` field of a CSV / JSON line.
pub(crate) fn point_of_csv(line: &str) -> Option<usize> {
    line.split(',').next()?.trim().parse().ok()
}

/// For `--resume`: how many leading rows of the existing files are the first design points of
/// the slice, in order, in both files. Truncates both files to that prefix; returns
/// (rows kept, failed rows among them).
fn keep_prefix(
    study: &Study,
    csv_path: &Path,
    jsonl_path: &Path,
    header: &str,
    len: usize,
    at: &dyn Fn(usize) -> DesignPoint,
) -> Result<(usize, usize), Error> {
    let (Ok(csv), Ok(jsonl)) = (
        std::fs::read_to_string(csv_path),
        std::fs::read_to_string(jsonl_path),
    ) else {
        return Ok((0, 0));
    };
    let lines = complete_lines(&csv);
    if lines.first() != Some(&header) {
        return Err(Error::Output {
            path: csv_path.to_path_buf(),
            message: "--resume: the header differs from this study's columns".into(),
        });
    }
    let rows = &lines[1..];
    let jlines = complete_lines(&jsonl);
    let mut k = 0;
    while k < rows.len() && k < jlines.len() && k < len {
        let p = at(k);
        let jp = serde_json::from_str::<serde_json::Value>(jlines[k])
            .ok()
            .and_then(|v| v["point"].as_u64());
        if point_of_csv(rows[k]) != Some(p.index) || jp != Some(p.index as u64) {
            break;
        }
        if let Err(why) = rows_agree(study, &p, rows[k], jlines[k]) {
            return Err(
                Error::Inconsistent(crate::error::Inconsistency::ResumeRowsDisagree {
                    point: p.index,
                    why,
                })
                .with_line(k + 2)
                .with_path(csv_path),
            );
        }
        k += 1;
    }
    let csv_text: String = std::iter::once(header)
        .chain(rows[..k].iter().copied())
        .collect();
    let jsonl_text: String = jlines[..k].concat();
    write_file(csv_path, &csv_text)?;
    write_file(jsonl_path, &jsonl_text)?;
    let failed = ResultsTable::parse(&csv_text, csv_path)?.failed_rows();
    Ok((k, failed))
}

/// Whether a kept CSV row and JSONL line are exactly what this study writes for design point
/// `p`: the parameters are the point's, the metrics and error are read from the CSV row, and
/// both lines must then be reproduced byte for byte. `Err` says where they first differ.
fn rows_agree(study: &Study, p: &DesignPoint, csv_row: &str, json_row: &str) -> Result<(), String> {
    let cells: Vec<String> = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(csv_row.as_bytes())
        .records()
        .next()
        .and_then(|r| r.ok())
        .map(|r| r.iter().map(String::from).collect())
        .ok_or("results.csv row is not CSV")?;
    let (np, nm) = (study.columns.len(), study.metrics.len());
    if cells.len() != 2 + np + nm {
        return Err(format!(
            "results.csv row has {} cells, expected {}",
            cells.len(),
            2 + np + nm
        ));
    }
    let mut metrics = Vec::with_capacity(nm);
    for (m, cell) in study.metrics.iter().zip(&cells[1 + np..1 + np + nm]) {
        metrics.push(if cell.is_empty() {
            None
        } else {
            Some(
                cell.parse::<f64>().map_err(|_| {
                    format!("results.csv `{}` = `{cell}` is not a number", m.name())
                })?,
            )
        });
    }
    let error = &cells[1 + np + nm];
    let row = PointResult {
        point: p.index,
        values: p.values.clone(),
        metrics,
        error: (!error.is_empty()).then(|| error.clone()),
        note: None,
    };
    let expected = csv_line(&row);
    if expected != csv_row {
        let names = std::iter::once("point")
            .chain(study.columns.iter().map(String::as_str))
            .chain(study.metrics.iter().map(|m| m.name()))
            .chain(std::iter::once("error"));
        let exp: Vec<String> = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(expected.as_bytes())
            .records()
            .next()
            .and_then(|r| r.ok())
            .map(|r| r.iter().map(String::from).collect())
            .unwrap_or_default();
        let col = names
            .zip(cells.iter().zip(&exp))
            .find(|(_, (a, b))| a != b)
            .map(|(n, (a, b))| format!("results.csv `{n}` = `{a}`, the study gives `{b}`"));
        return Err(col.unwrap_or_else(|| "results.csv row is not as written".into()));
    }
    if json_line(study, &row) != json_row {
        let got: serde_json::Value = serde_json::from_str(json_row).unwrap_or_default();
        let want: serde_json::Value =
            serde_json::from_str(&json_line(study, &row)).unwrap_or_default();
        let key = study
            .metrics
            .iter()
            .map(|m| ("metrics", m.name()))
            .chain(study.columns.iter().map(|c| ("params", c.as_str())))
            .find(|(s, k)| got[s][k] != want[s][k])
            .map(|(s, k)| {
                format!(
                    "`{k}` is {} in results.jsonl, {} in results.csv",
                    got[s][k], want[s][k]
                )
            });
        return Err(key.unwrap_or_else(|| "the results.jsonl line differs".into()));
    }
    Ok(())
}
