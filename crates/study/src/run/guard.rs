//! What a run may do with the results already in its output directory, checked before anything
//! there is rewritten:
//! - `--resume` continues rows only when `study.json` proves they are this study's: a
//!   directory with rows but no `study.json` (deleted, or written by something else) is refused,
//!   since its rows could be of another study or another base design;
//! - a fresh run (no `--resume`) never truncates another study's results: a directory whose
//!   `study.json` differs from this study's, or that holds rows without a `study.json`, is
//!   refused unless `--overwrite` is given. The same study's results are rewritten (a run gives
//!   the same bytes).

use crate::error::Error;
use crate::output::export::files;
use std::path::Path;

/// Whether `dir` holds result rows (a `results.csv` or `results.jsonl` that is not empty).
fn holds_rows(dir: &Path) -> bool {
    [files::RESULTS_CSV, files::RESULTS_JSONL]
        .iter()
        .any(|f| std::fs::metadata(dir.join(f)).is_ok_and(|m| m.len() > 0))
}

/// Checks the directory `dir` against this study's `study.json` text `sj`.
pub(crate) fn check_dir(dir: &Path, sj: &str, resume: bool, overwrite: bool) -> Result<(), Error> {
    let old = std::fs::read_to_string(dir.join(files::STUDY_JSON)).ok();
    let refuse = |message: String| {
        Err(Error::Output {
            path: dir.to_path_buf(),
            message,
        })
    };
    match (resume, old) {
        (true, Some(old)) if old != sj => refuse(
            "--resume: this directory holds a different study (study.json differs: study, base design or tool version changed); use a fresh --out".into(),
        ),
        (true, None) if holds_rows(dir) => refuse(
            "--resume: this directory holds results but no study.json, so nothing shows they are of this study and base design; run again without --resume and with --overwrite to recompute every row, or use a fresh --out".into(),
        ),
        (false, Some(old)) if old != sj && !overwrite => refuse(
            "holds the results of a different study (study.json differs: study, base design or tool version); give --overwrite to replace them, --resume to continue the same study, or use a fresh --out".into(),
        ),
        (false, None) if holds_rows(dir) && !overwrite => refuse(
            "holds results without a study.json (of an unknown study); give --overwrite to replace them, or use a fresh --out".into(),
        ),
        _ => Ok(()),
    }
}
