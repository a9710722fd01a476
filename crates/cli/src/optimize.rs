//! `studies optimize FILE [--out DIR] [--jobs N [--oversubscribe]] [--resume]
//! [--export-designs] [--set KEY=VALUE]… [--force] [--quiet]`.
//!
//! Glue only: resolve the optimisation file, wire Ctrl-C to the search's stop flag (it stops
//! after the generation in progress, whose checkpoint is written), print one line per
//! generation, map the outcome to an exit code: 0 a front was found, 1 no feasible design,
//! 130 interrupted (continue with `--resume`).

use anyhow::Context;
use rmct_study::optimize::{optimize, OptimizeObserver, OptimizeOptions, OptimizeStudy};
use rmct_study::{find_study, Limits, LoadOptions};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Arguments of `studies optimize`.
#[derive(clap::Args, Debug, Clone)]
pub struct OptimizeArgs {
    /// Optimisation file, or a name looked up in studies/ (e.g. `optimize_coupling`).
    pub file: String,
    /// Output directory (default out/<name>/).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Worker threads (default: all CPUs; more than the CPUs only with --oversubscribe).
    /// Results do not depend on it.
    #[arg(long, short = 'j', value_name = "N")]
    pub jobs: Option<usize>,
    /// Allow --jobs above the number of CPUs (up to 1024).
    #[arg(long)]
    pub oversubscribe: bool,
    /// Continue from the output directory's checkpoint (same files as one uninterrupted run).
    #[arg(long)]
    pub resume: bool,
    /// Write one design file per front member into DIR/designs/.
    #[arg(long)]
    pub export_designs: bool,
    #[command(flatten)]
    pub set: crate::SetOptions,
    /// Lift the study size limits (docs/study-file.md).
    #[arg(long)]
    pub force: bool,
    /// No progress and no final message.
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

struct Lines {
    quiet: bool,
    start: Instant,
}

impl OptimizeObserver for Lines {
    fn generation_done(&mut self, g: u64, last: u64, evaluations: usize) {
        if !self.quiet {
            eprintln!(
                "generation {g}/{last}: {evaluations} evaluations, {:.1} s",
                self.start.elapsed().as_secs_f64()
            );
        }
    }
}

/// Runs `studies optimize`.
pub fn execute(args: &OptimizeArgs) -> anyhow::Result<ExitCode> {
    let path = find_study(&args.file)?;
    let jobs = crate::run::worker_count(args.jobs, args.oversubscribe)?;
    let os = OptimizeStudy::load(
        &path,
        &LoadOptions {
            overrides: args.set.overrides.clone(),
            limits: Limits { force: args.force },
        },
    )?;
    let out = args.out.clone().unwrap_or_else(|| os.default_out_dir());
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        let quiet = args.quiet;
        let _ = ctrlc::set_handler(move || {
            if !stop.swap(true, Ordering::SeqCst) && !quiet {
                eprintln!(
                    "\ninterrupted: finishing the generation in progress (continue with --resume)"
                );
            }
        });
    }
    let options = OptimizeOptions {
        jobs,
        resume: args.resume,
        export_designs: args.export_designs,
        stop,
    };
    let mut lines = Lines {
        quiet: args.quiet,
        start: Instant::now(),
    };
    let s = optimize(&os, &out, &options, &mut lines)
        .with_context(|| format!("optimising {}", path.display()))?;
    if !args.quiet {
        eprintln!(
            "{}: {} evaluations ({} generations resumed), {} feasible, {} on the front{}",
            s.out_dir.display(),
            s.evaluations,
            s.resumed_generations,
            s.feasible,
            s.front_size,
            if s.interrupted { ", interrupted" } else { "" }
        );
    }
    Ok(if s.interrupted {
        ExitCode::from(130)
    } else if s.front_size == 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}
