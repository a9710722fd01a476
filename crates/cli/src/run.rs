//! `studies run STUDY [--out DIR] [--jobs N [--oversubscribe]] [--shard I/N] [--shard-count N]
//! [--resume] [--set KEY=VALUE]… [--force] [--quiet]`.
//!
//! Glue only: resolve the study, pick the shard (flag, else Slurm / Kubernetes variables), wire
//! Ctrl-C to the runner's stop flag and the progress display to its observer, map the outcome
//! to an exit code: 0 all rows fine, 1 some rows failed, 130 interrupted (rows kept; continue
//! with `--resume`).

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use rmct_study::{
    find_study, Limits, LoadOptions, Observer, PointResult, RunSummary, Runner, Shard, Study,
};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Arguments of `studies run`.
#[derive(clap::Args, Debug, Clone)]
pub struct RunArgs {
    /// Study file, or a study name looked up in studies/ (e.g. `magnet_count`).
    pub study: String,
    /// Output directory (default out/<study name>/; a shard writes into DIR/shard-I-of-N/).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Worker threads (default: all CPUs; more than the CPUs only with --oversubscribe).
    /// Results do not depend on it.
    #[arg(long, short = 'j', value_name = "N")]
    pub jobs: Option<usize>,
    /// Allow --jobs above the number of CPUs (up to 1024).
    #[arg(long)]
    pub oversubscribe: bool,
    /// Run only shard I of N (1-based). Default: from SLURM_ARRAY_TASK_ID/_COUNT/_MIN, or
    /// JOB_COMPLETION_INDEX with --shard-count.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Number of shards, for JOB_COMPLETION_INDEX (Kubernetes Indexed Jobs) or to override
    /// SLURM_ARRAY_TASK_COUNT.
    #[arg(long, value_name = "N")]
    pub shard_count: Option<usize>,
    /// Continue a partial output directory of the same study (same final files as one run).
    #[arg(long)]
    pub resume: bool,
    /// Replace the results of another study (or of an unknown one) in the output directory;
    /// without it such a directory is refused.
    #[arg(long, conflicts_with = "resume")]
    pub overwrite: bool,
    #[command(flatten)]
    pub set: crate::SetOptions,
    /// Lift the study size limits (design points, theta_h_steps, twist_steps, duration_s; see
    /// docs/study-file.md).
    #[arg(long)]
    pub force: bool,
    /// No progress and no final message.
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

/// A manoeuvre study (`[manoeuvre]`): a handful of runs, written at once into `--out`
/// (default out/<name>/). Sweep options (shards, resume, --set) do not apply.
fn manoeuvre(args: &RunArgs, path: &std::path::Path) -> anyhow::Result<ExitCode> {
    for (given, flag) in [
        (
            args.shard.is_some() || args.shard_count.is_some(),
            "--shard",
        ),
        (args.resume, "--resume"),
        (!args.set.overrides.is_empty(), "--set"),
    ] {
        if given {
            return Err(rmct_study::Error::argument(
                flag,
                "does not apply to a manoeuvre study (set design values in its [manoeuvre] set list)",
            )
            .into());
        }
    }
    let study = rmct_study::commands::manoeuvre_study::ManoeuvreStudy::load(path)?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&study.name));
    let rows = study
        .run(&out)
        .with_context(|| format!("running {}", path.display()))?;
    if !args.quiet {
        eprintln!("{}: {} manoeuvres written", out.display(), rows.len());
    }
    Ok(ExitCode::SUCCESS)
}

/// Most threads accepted even with --oversubscribe.
pub const MAX_JOBS: usize = 1024;

/// The worker count: `--jobs`, capped at the CPUs unless `--oversubscribe` (with a note).
fn jobs(args: &RunArgs) -> anyhow::Result<usize> {
    worker_count(args.jobs, args.oversubscribe)
}

/// `--jobs` / `--oversubscribe` → the worker count (shared by `run` and `optimize`).
pub(crate) fn worker_count(jobs: Option<usize>, oversubscribe: bool) -> anyhow::Result<usize> {
    let cpus = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    match jobs {
        None => Ok(cpus),
        Some(0) => Err(rmct_study::Error::argument("--jobs", "must be at least 1").into()),
        Some(j) if j > cpus && !oversubscribe => {
            eprintln!(
                "note: --jobs {j} capped at {cpus}, the number of CPUs (give --oversubscribe to run more threads than CPUs)"
            );
            Ok(cpus)
        }
        Some(j) if j > MAX_JOBS => Err(rmct_study::Error::argument(
            "--jobs",
            format!("{j} is above the limit of {MAX_JOBS} threads, even with --oversubscribe"),
        )
        .into()),
        Some(j) => Ok(j),
    }
}

/// Runs `studies run`.
pub fn execute(args: &RunArgs) -> anyhow::Result<ExitCode> {
    let path = find_study(&args.study)?;
    if let Ok(text) = rmct_study::model::input_file::read_capped(
        &path,
        rmct_study::model::input_file::MAX_TOML_BYTES,
        "a study file",
    ) {
        if rmct_study::commands::manoeuvre_study::is_manoeuvre_study(&text) {
            return manoeuvre(args, &path);
        }
    }
    let jobs = jobs(args)?;
    let study = Study::load_with(
        &path,
        &LoadOptions {
            overrides: args.set.overrides.clone(),
            limits: Limits { force: args.force },
        },
    )?;
    let shard = match &args.shard {
        Some(spec) => Some(Shard::parse(spec)?),
        None => Shard::from_env(args.shard_count)?,
    };
    let out = args.out.clone().unwrap_or_else(|| study.default_out_dir());
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        let quiet = args.quiet;
        // A second handler cannot be installed (e.g. in tests calling execute twice): ignore.
        let _ = ctrlc::set_handler(move || {
            if !stop.swap(true, Ordering::SeqCst) && !quiet {
                eprintln!("\ninterrupted: finishing the points in progress, keeping every finished row (continue with --resume)");
            }
        });
    }
    let runner = Runner::new(&study, out)
        .shard(shard)
        .resume(args.resume)
        .overwrite(args.overwrite)
        .stop_flag(stop)
        .jobs(jobs);
    let target = runner.target_dir();
    let runner = if args.quiet {
        runner
    } else if std::io::stderr().is_terminal() {
        runner.observer(BarObserver::default())
    } else {
        runner.observer(LineObserver::new())
    };
    let summary = runner
        .run()
        .with_context(|| format!("running {}", path.display()))?;
    if !args.quiet {
        eprintln!(
            "{}: {} of {} points written ({} resumed), {} failed{}",
            target.display(),
            summary.resumed + summary.evaluated,
            summary.points,
            summary.resumed,
            summary.failed,
            if summary.interrupted {
                ", interrupted"
            } else {
                ""
            }
        );
    }
    Ok(exit_code(&summary))
}

/// 0 complete without failures, 1 some rows failed, 130 interrupted.
pub fn exit_code(s: &RunSummary) -> ExitCode {
    if s.interrupted {
        ExitCode::from(130)
    } else if s.failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

/// indicatif bar with rate and ETA (terminals).
#[derive(Default)]
struct BarObserver {
    bar: Option<ProgressBar>,
    verify: Option<ProgressBar>,
    failed: usize,
}

impl Observer for BarObserver {
    fn started(&mut self, total: usize, done: usize) {
        let bar = ProgressBar::new(total as u64);
        bar.set_style(
            ProgressStyle::with_template(
                "{bar:40.cyan/blue} {pos}/{len} points  {per_sec}  ETA {eta}  {msg}",
            )
            .expect("valid template"),
        );
        bar.set_position(done as u64);
        bar.reset_eta();
        self.bar = Some(bar);
    }
    fn row_written(&mut self, row: &PointResult, done: usize, _total: usize) {
        self.failed += row.error.is_some() as usize;
        if let Some(b) = &self.bar {
            b.set_position(done as u64);
            if self.failed > 0 {
                b.set_message(format!("{} failed", self.failed));
            }
        }
    }
    fn verify_progress(&mut self, done: usize, total: usize) {
        if self.verify.is_none() {
            if let Some(b) = self.bar.take() {
                b.finish_and_clear();
            }
            let bar = ProgressBar::new(total as u64);
            bar.set_style(
                ProgressStyle::with_template(
                    "{bar:40.green/blue} {pos}/{len} points verified at the mesh level  ETA {eta}",
                )
                .expect("valid template"),
            );
            self.verify = Some(bar);
        }
        if let Some(b) = &self.verify {
            b.set_position(done as u64);
        }
    }
    fn finished(&mut self, _s: &RunSummary) {
        for b in [self.bar.take(), self.verify.take()].into_iter().flatten() {
            b.finish_and_clear();
        }
    }
}

/// Plain periodic lines (logs, Slurm output files): every 10 s and at the end.
struct LineObserver {
    start: Instant,
    last: Instant,
    first_done: usize,
    failed: usize,
    verify_start: Option<Instant>,
}

impl LineObserver {
    fn new() -> Self {
        Self {
            start: Instant::now(),
            last: Instant::now(),
            first_done: 0,
            failed: 0,
            verify_start: None,
        }
    }
}

impl Observer for LineObserver {
    fn started(&mut self, total: usize, done: usize) {
        self.first_done = done;
        eprintln!("progress: {done}/{total} points ({} to run)", total - done);
    }
    fn row_written(&mut self, row: &PointResult, done: usize, total: usize) {
        self.failed += row.error.is_some() as usize;
        if self.last.elapsed() < Duration::from_secs(10) && done < total {
            return;
        }
        self.last = Instant::now();
        let secs = self.start.elapsed().as_secs_f64().max(1e-9);
        let rate = (done - self.first_done) as f64 / secs;
        let eta = if rate > 0.0 {
            (total - done) as f64 / rate
        } else {
            f64::NAN
        };
        eprintln!(
            "progress: {done}/{total} points ({:.0}%), {} failed, {rate:.1} points/s, ETA {eta:.0} s",
            100.0 * done as f64 / total.max(1) as f64,
            self.failed
        );
    }
    fn verify_progress(&mut self, done: usize, total: usize) {
        // the first call (before any point), then every 10 s and at the end
        let first = self.verify_start.is_none();
        let start = *self.verify_start.get_or_insert_with(Instant::now);
        if !first && self.last.elapsed() < Duration::from_secs(10) && done < total {
            return;
        }
        self.last = Instant::now();
        eprintln!(
            "progress: verify: {done}/{total} points at the mesh level, {:.0} s",
            start.elapsed().as_secs_f64()
        );
    }
}
