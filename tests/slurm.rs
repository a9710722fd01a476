//! Real single-node Slurm: a 3-task array of `studies run` shards plus a dependent
//! `studies merge` job give the same bytes as a local run. Runs `.ci/slurm-test.sh` (installs
//! slurm-wlm + munge with apt, starts the daemons without systemd; needs root). Gated by
//! `RMCT_SLURM_TEST=1`; skipped otherwise.
use std::path::PathBuf;

#[test]
fn slurm_array_and_dependent_merge_match_the_local_run() {
    if std::env::var("RMCT_SLURM_TEST").as_deref() != Ok("1") {
        eprintln!("skipped: set RMCT_SLURM_TEST=1 to run .ci/slurm-test.sh (root, apt-get, slurm-wlm, munge)");
        return;
    }
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let status = std::process::Command::new("bash")
        .arg(repo.join(".ci/slurm-test.sh"))
        .current_dir(&repo)
        // the binary cargo built for these tests: no second (dev-profile) build inside the test
        .env("STUDIES_BIN", env!("CARGO_BIN_EXE_studies"))
        .status()
        .expect("bash runs");
    assert!(status.success(), ".ci/slurm-test.sh failed");
}
