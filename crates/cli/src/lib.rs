//! `studies`: the command line of the RMCT design-exploration engine. Glue only: parse flags,
//! call rmct-study, print, map errors to exit codes (0 ok, 1 some design points failed, 2 bad input).
//!
//! The binary itself is the root package's `src/bin/studies.rs`, one line calling [`main`], so that
//! `cargo run --release -- …` works from the repository root and the root `tests/` can run it.

mod audit;
mod check;
mod compare;
mod merge;
mod optimize;
mod paths;
mod progress;
mod run;
mod simulate;
mod torque;

use anyhow::Context;
use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Design exploration for reconfigurable magnetic-coupling thrusters (Chocron et al. 2014).
#[derive(Parser, Debug)]
#[command(
    name = "studies",
    version,
    about = "Design exploration for reconfigurable magnetic-coupling thrusters: sweep, simulate and compare designs",
    long_about = None
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a study file: sweep designs in parallel, write results.csv/jsonl, study.json, plots.
    Run(run::RunArgs),
    /// Simulate one design over time (step response, reconfiguration) and write a CSV time series.
    Simulate(simulate::SimulateArgs),
    /// Static torque–twist curves of a design's coupling law.
    Torque(torque::TorqueArgs),
    /// Multi-objective design optimisation (NSGA-II / NSGA-III) over a study's models and
    /// metrics: history.csv, front.csv, convergence, Pareto plot, summary.md; resumable.
    Optimize(optimize::OptimizeArgs),
    /// Merge shard outputs of `studies run --shard` into one result set.
    Merge(merge::MergeArgs),
    /// Validate a design or study file and print the resolved values.
    Check(check::CheckArgs),
    /// Compare two coupling laws, or a law against a torque table (CSV): RMS, peak, stiffness,
    /// α ratio, θh variation, fork torque; CSV, markdown and an SVG overlay.
    Compare(compare::CompareArgs),
    /// The fast reluctance network against its mesh level on a seeded Latin hypercube of
    /// designs (studies/fidelity_audit.toml): per design and as error percentiles.
    Audit(audit::AuditArgs),
}

/// Parses the command line and runs the command; the process exit code.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Run(a) => run::execute(a),
        Command::Simulate(a) => simulate::execute(a),
        Command::Torque(a) => torque::execute(a),
        Command::Optimize(a) => optimize::execute(a),
        Command::Merge(a) => merge::execute(a),
        Command::Check(a) => check::execute(a),
        Command::Compare(a) => compare::execute(a),
        Command::Audit(a) => audit::execute(a),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {}", rmct_study::error::report(e.as_ref()));
            ExitCode::from(2)
        }
    }
}

/// `--set KEY=VALUE`: overrides of a design's values, shared by every command that loads a
/// design or a study.
#[derive(clap::Args, Debug, Clone, Default)]
pub(crate) struct SetOptions {
    /// Override a design value: --set motor.resistance_ohm=1.6 (repeatable; in a study, of the
    /// base design for every point, and a swept key cannot be set).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<String>,
}

/// `--out FILE` and `--plot FILE`: the CSV and the SVG of `simulate` and `torque`.
#[derive(clap::Args, Debug, Clone, Default)]
pub(crate) struct FileOutputs {
    /// CSV output file (default: standard output; `simulate` on a terminal prints only its
    /// summary).
    #[arg(long)]
    pub out: Option<std::path::PathBuf>,
    /// SVG plot (simulate: speeds, current and torques; torque: the curves, with the FEM fit,
    /// eq. 15, overlaid when the coupling is not the FEM fit).
    #[arg(long)]
    pub plot: Option<std::path::PathBuf>,
}

/// Parses a comma-separated list of numbers (`0,15,30`).
pub(crate) fn parse_list(flag: &str, text: &str) -> anyhow::Result<Vec<f64>> {
    text.split(',')
        .map(|t| {
            t.trim().parse::<f64>().map_err(|_| {
                anyhow::anyhow!("{flag}: `{t}` is not a number (expected a list like 0,15,30)")
            })
        })
        .collect()
}

/// Writes through `write` to the file `path` (parent directories created) or, when `None`, to
/// standard output; errors name the file.
pub(crate) fn write_output(
    path: Option<&std::path::Path>,
    write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> anyhow::Result<()> {
    match path {
        Some(path) => {
            ensure_parent(path)?;
            let file = std::fs::File::create(path).with_context(|| path.display().to_string())?;
            write(&mut std::io::BufWriter::new(file)).with_context(|| path.display().to_string())
        }
        None => Ok(write(&mut std::io::stdout().lock())?),
    }
}

/// Creates the parent directory of an output file.
pub(crate) fn ensure_parent(path: &std::path::Path) -> anyhow::Result<()> {
    if let Some(p) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(p).with_context(|| p.display().to_string())?;
    }
    Ok(())
}
