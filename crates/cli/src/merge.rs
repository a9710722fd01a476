//! `studies merge DIR... --out DIR`: shard outputs → one set of files, byte-identical to a
//! single-machine run. A DIR holding `shard-*` sub-directories stands for all of them.

use anyhow::Context;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `studies merge`.
#[derive(clap::Args, Debug, Clone)]
pub struct MergeArgs {
    /// Shard output directories (or a directory holding shard-I-of-N sub-directories).
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Where to write the merged results.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// No final message.
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

/// Runs `studies merge`: exit 0, or 1 if some merged rows carry an error.
pub fn execute(args: &MergeArgs) -> anyhow::Result<ExitCode> {
    let s = rmct_study::merge(&args.dirs, &args.out)
        .with_context(|| format!("merging into {}", args.out.display()))?;
    if !args.quiet {
        eprintln!(
            "{}: merged {} points from {} shard directories, {} failed",
            args.out.display(),
            s.points,
            s.inputs.len(),
            s.failed
        );
    }
    Ok(if s.failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}
