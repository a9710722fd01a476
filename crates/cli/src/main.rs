//! `studies`: minimal front for the study branch (the lead's main.rs replaces it; all the glue
//! lives in run.rs and merge.rs).
use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod merge;
mod run;

#[derive(Parser)]
#[command(name = "studies", version, about = "RMCT design studies")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a study.
    Run(run::RunArgs),
    /// Merge shard outputs.
    Merge(merge::MergeArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Run(a) => run::execute(a),
        Command::Merge(a) => merge::execute(a),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
