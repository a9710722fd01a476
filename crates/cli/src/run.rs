//! `studies run STUDY` (placeholder until the study runner lands).

use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `studies run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// Study file, or a study name looked up in studies/.
    study: PathBuf,
}

pub fn execute(a: &RunArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!(
        "{}: the study runner is not in this build",
        a.study.display()
    )
}
