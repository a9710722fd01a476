//! Helpers shared by the CLI test binaries: the built `studies` binary run from the repository
//! root (Slurm array variables removed, so no test inherits a shard), and study files written
//! over the prototype design.
#![allow(dead_code)] // each test binary uses its own subset

use assert_cmd::Command;
use std::path::{Path, PathBuf};

/// The repository root.
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The `studies` binary of the root package.
pub fn studies_path() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_studies"))
}

/// `studies`, run in the repository root, without the shard variables of the environment.
pub fn studies() -> Command {
    let mut c = Command::new(studies_path());
    c.current_dir(repo());
    for v in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_MIN",
        "JOB_COMPLETION_INDEX",
    ] {
        c.env_remove(v);
    }
    c
}

/// A file's text; panics naming the file.
pub fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Writes `dir/NAME.toml`: `name`, `base_design` = the prototype, then `body`.
pub fn study_file(dir: &Path, name: &str, body: &str) -> PathBuf {
    let p = dir.join(format!("{name}.toml"));
    let design = repo().join("geometry/chocron2014.toml");
    let text = format!(
        "name = \"{name}\"\nbase_design = \"{}\"\n{body}",
        design.display()
    );
    std::fs::write(&p, text).unwrap();
    p
}

/// Writes the design `text` to a temporary file, runs `studies check` on it, and asserts one
/// line on stderr, exit 2, naming the file, `key` and the line of the first line starting with
/// `line_prefix`.
pub fn check_refuses(text: &str, line_prefix: &str, key: &str) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("design.toml");
    std::fs::write(&path, text).unwrap();
    let out = studies().arg("check").arg(&path).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    let line = text
        .lines()
        .position(|l| l.starts_with(line_prefix))
        .expect("the line is in the text")
        + 1;
    assert!(
        err.contains(&path.display().to_string())
            && err.contains(key)
            && err.contains(&format!("line {line}")),
        "{err}"
    );
}
