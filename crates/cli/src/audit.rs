//! `studies audit FILE [--samples N] [--seed S] [--mesh LEVEL] [--out DIR] [--jobs N]
//! [--resume]`: the fast network against its mesh level on a seeded Latin hypercube of designs
//! (`rmct_study::commands::audit`). Exit 0 when every design was evaluated, 1 when some failed,
//! 130 when interrupted (continue with --resume).

use rmct_study::commands::audit::{run_audit, Audit, AuditOptions, AUDIT_MD};
use rmct_study::model::fidelity::MeshLevel;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Arguments of `studies audit`.
#[derive(clap::Args, Debug, Clone)]
pub struct AuditArgs {
    /// Audit file (e.g. studies/fidelity_audit.toml).
    pub file: PathBuf,
    /// Designs drawn (default: the file's `audit.samples`).
    #[arg(long, value_name = "N")]
    pub samples: Option<usize>,
    /// Seed of the Latin hypercube (default: the file's; another seed is a held-out sample).
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Mesh resolution: coarse (a quick check), medium or fine (default: the file's).
    #[arg(long, value_enum)]
    pub mesh: Option<Level>,
    /// Output directory (default out/<name>/, out/<name>-seed-S/ with --seed).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Worker threads (default: all CPUs). Results do not depend on it.
    #[arg(long, short = 'j', value_name = "N")]
    pub jobs: Option<usize>,
    /// Keep the designs already evaluated in DIR/audit.jsonl.
    #[arg(long)]
    pub resume: bool,
}

/// `--mesh` values.
#[derive(clap::ValueEnum, Debug, Clone, Copy)]
pub enum Level {
    /// Coarse mesh.
    Coarse,
    /// Medium mesh.
    Medium,
    /// Fine mesh.
    Fine,
    /// The extrapolation of the medium mesh refined by 3/2 and by 9/4.
    Extrapolated,
}

/// Runs `studies audit`.
pub fn execute(args: &AuditArgs) -> anyhow::Result<ExitCode> {
    let jobs = match args.jobs {
        Some(0) => return Err(rmct_study::Error::argument("--jobs", "must be at least 1").into()),
        Some(j) => j.min(1024),
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let opts = AuditOptions {
        samples: args.samples,
        seed: args.seed,
        mesh: args.mesh.map(|l| match l {
            Level::Coarse => MeshLevel::Coarse,
            Level::Medium => MeshLevel::Medium,
            Level::Fine => MeshLevel::Fine,
            Level::Extrapolated => MeshLevel::Extrapolated,
        }),
        jobs,
        resume: args.resume,
    };
    let audit = Audit::load(&args.file, &opts)?;
    let out = args.out.clone().unwrap_or_else(|| {
        let name = match args.seed {
            Some(s) => format!("{}-seed-{s}", audit.name),
            None => audit.name.clone(),
        };
        PathBuf::from("out").join(name)
    });
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::SeqCst));
    }
    let t0 = std::time::Instant::now();
    let s = run_audit(&audit, &out, &opts, &stop)?;
    eprintln!(
        "audit: {} designs, {} evaluated now, {} failed, {:.1} s{}",
        s.designs,
        s.evaluated,
        s.failed,
        t0.elapsed().as_secs_f64(),
        if s.interrupted {
            ", interrupted (continue with --resume)"
        } else {
            ""
        }
    );
    if s.interrupted {
        return Ok(ExitCode::from(130));
    }
    print!(
        "{}",
        std::fs::read_to_string(out.join(AUDIT_MD)).unwrap_or_default()
    );
    Ok(if s.failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}
