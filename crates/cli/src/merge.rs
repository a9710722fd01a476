//! `studies merge DIR... --out DIR` (placeholder until the study runner lands).

use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `studies merge`.
#[derive(clap::Args, Debug)]
pub struct MergeArgs {
    /// Shard output directories.
    dirs: Vec<PathBuf>,
}

pub fn execute(a: &MergeArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!(
        "merging {} directories: the study runner is not in this build",
        a.dirs.len()
    )
}
