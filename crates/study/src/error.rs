//! The error type of rmct-study.

use std::path::PathBuf;

/// An error of a study-runner operation; its message names the file and, where known, the line.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read or written.
    #[error("{}: {error}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        error: std::io::Error,
    },
    /// A design file is invalid (syntax, unknown key, value out of range).
    #[error("{}: {error}", path.display())]
    Design {
        /// The design file.
        path: PathBuf,
        /// What is wrong, with line and key.
        error: rmct_core::Error,
    },
    /// A value is out of range: a command-line option (`--duration`) or a design point's
    /// operating value (`operating.alpha_deg`).
    #[error("{key}: {message}")]
    Argument {
        /// The option or key, e.g. `--duration`.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// The reluctance network failed (singular network, no convergence…); the cause is the
    /// [`source`](std::error::Error::source).
    #[error("reluctance network")]
    Magnet(#[from] rmct_magnet::Error),
    /// The reduced model failed (step size too small, non-finite state…).
    #[error("reduced model")]
    Reduced(#[from] rmct_reduced::Error),
    /// The rigid-body model failed.
    #[error("rigid model")]
    Rigid(#[from] rmct_rigid::Error),
    /// The open-water propeller model failed (rmct-hydro).
    #[error("open-water propeller")]
    Hydro(#[from] rmct_hydro::Error),
    /// A design point's design is invalid (an override out of its physical range).
    #[error("invalid design")]
    InvalidDesign(#[source] rmct_core::Error),
    /// A design point's scenario is invalid.
    #[error("scenario")]
    Scenario(#[source] rmct_core::Error),
    /// A dynamic run gave no sample in the end window of the measurements.
    #[error("dynamic run returned no samples in the end window of {window_s} s")]
    EmptyWindow {
        /// `metrics.window_s` [s].
        window_s: f64,
    },
    /// The optimiser refused a configuration or a batch.
    #[error("optimiser")]
    Optimize(#[from] rmct_optimize::Error),
    /// The worker pool could not be started.
    #[error("thread pool")]
    ThreadPool(#[from] rayon::ThreadPoolBuildError),
    /// A static result fails the physical check of every coupling
    /// ([`crate::model::static_check`]): the reason.
    #[error("unphysical static result at alpha = {alpha_deg} deg: {reason}")]
    Unphysical {
        /// The row's α [deg].
        alpha_deg: f64,
        /// Which check failed, with the numbers.
        reason: String,
    },
    /// The requested model is not available for this design (e.g. no `[magnetics]` section).
    #[error(transparent)]
    Unavailable(Unavailable),
    /// Another process holds the output directory's lock (see [`crate::run::lock`]).
    #[error("{}: in use by another studies process{}; wait for it to finish, or write elsewhere with --out", dir.display(), pid.map(|p| format!(" (pid {p})")).unwrap_or_default())]
    Locked {
        /// The locked directory.
        dir: PathBuf,
        /// The holder's pid, when it could be read.
        pid: Option<u32>,
    },
    /// A plot could not be drawn.
    #[error("plot {}: {message}", path.display())]
    Plot {
        /// The SVG file.
        path: PathBuf,
        /// The drawing error.
        message: String,
    },
    /// The study file is wrong: syntax error, unknown key, unknown parameter, empty sweep…
    /// Displayed as `FILE:LINE: `KEY`: message` (the parts that are known).
    #[error("{}", located(path, *line, key.as_deref(), message))]
    StudyFile {
        /// The study file.
        path: PathBuf,
        /// 1-based line, where known.
        line: Option<usize>,
        /// The key concerned (e.g. `sweep.fem_fit.pole_count`), where known.
        key: Option<String>,
        /// What is wrong.
        message: String,
    },
    /// A torque table (CSV) is wrong: missing column, bad cell, not a grid…
    /// Displayed as `FILE:LINE: `COLUMN`: message` (the parts that are known).
    #[error("{}", located(path, *line, column.as_deref(), message))]
    TableFile {
        /// The CSV file.
        path: PathBuf,
        /// 1-based line, where known.
        line: Option<usize>,
        /// The column concerned, where known.
        column: Option<String>,
        /// What is wrong.
        message: String,
        /// The table crate's grid check that found it, where it was one.
        #[source]
        source: Option<Box<rmct_table::Error>>,
    },
    /// `--shard I/N` or an array variable is malformed or out of range.
    #[error("bad shard `{spec}`: {message}")]
    Shard {
        /// The text given.
        spec: String,
        /// What is wrong.
        message: String,
    },
    /// An output directory does not belong to this study, or a partial file is inconsistent.
    #[error("{}: {message}", path.display())]
    Output {
        /// The directory or file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// Shard outputs do not merge: a point missing or duplicated, different studies.
    #[error("merge: {0}")]
    Merge(#[from] MergeError),
    /// A data file named by a design (e.g. a propeller K_T/K_Q table) is malformed.
    /// Displayed as `FILE:LINE: message`.
    #[error("{}", located(path, *line, None, message))]
    DataFile {
        /// The data file.
        path: PathBuf,
        /// 1-based line, where known.
        line: Option<usize>,
        /// What is wrong.
        message: String,
    },
    /// `err` at `path` (ripgrep's `ignore::Error` shape: the wrapper adds the location, the
    /// typed error stays inside, the message shows both).
    #[error("{}: {err}", path.display())]
    WithPath {
        /// The file or directory.
        path: PathBuf,
        /// What is wrong there.
        err: Box<Error>,
    },
    /// `err` at a 1-based line of a file (usually inside [`Error::WithPath`]).
    #[error("line {line}: {err}")]
    WithLine {
        /// 1-based line.
        line: usize,
        /// What is wrong there.
        err: Box<Error>,
    },
    /// Output files that disagree with each other (e.g. results.csv and results.jsonl on
    /// `--resume`).
    #[error("{0}")]
    Inconsistent(Inconsistency),
}

/// Why shard outputs do not merge (`studies merge`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MergeError {
    /// No directory was given.
    #[error("no input directories")]
    NoInputs,
    /// A `shard-*` directory without `shard.json`.
    #[error("{}: not a shard directory (no shard.json)", .0.display())]
    NotAShard(PathBuf),
    /// A plain run's results next to shard directories.
    #[error("{}: holds a plain run's results.csv next to shard-* directories; merge takes shards only: move the plain run away (or remove the shards)", .0.display())]
    PlainRunBesideShards(PathBuf),
    /// A plain run given as a shard.
    #[error("{}: a plain run, not a shard (no shard.json): it needs no merge; merge takes the directories of `studies run --shard`", .0.display())]
    PlainRun(PathBuf),
    /// A directory that holds no shard.
    #[error("{}: no shard.json and no shard-* directories", .0.display())]
    NoShards(PathBuf),
    /// An `--out` that would overwrite an input or a shard.
    #[error("--out {}: {why}; write the merge elsewhere (e.g. DIR/merged)", out.display())]
    BadOut {
        /// The `--out` given.
        out: PathBuf,
        /// What it would overwrite.
        why: String,
    },
    /// A `study.json` that is not JSON.
    #[error("{}: {message}", path.display())]
    BadStudyJson {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// A `study.json` without the point count.
    #[error("study.json has no `points`")]
    NoPointCount,
    /// Shards of different studies.
    #[error("{} holds a different study than {} (study.json differs)", dir.display(), first.display())]
    DifferentStudy {
        /// The shard.
        dir: PathBuf,
        /// The first shard.
        first: PathBuf,
    },
    /// A malformed `shard.json`.
    #[error("{}: bad shard.json", .0.display())]
    BadShardJson(PathBuf),
    /// Shards of runs with different shard counts.
    #[error("{} is shard {index}/{count} but {} is one of {first_count} shards: the shards come from runs with different shard counts; merge the shards of one run", dir.display(), first.display())]
    ShardCounts {
        /// The shard.
        dir: PathBuf,
        /// Its 1-based index.
        index: usize,
        /// Its shard count.
        count: usize,
        /// The first shard.
        first: PathBuf,
        /// The first shard's count.
        first_count: usize,
    },
    /// A `results.csv` whose header differs from the first shard's.
    #[error("{}: results.csv header differs", .0.display())]
    HeaderDiffers(PathBuf),
    /// A `results.csv` cut inside a row.
    #[error("{}: results.csv ends with a partial row (interrupted shard? run it again with --resume)", .0.display())]
    PartialRow(PathBuf),
    /// A row that does not start with a point index.
    #[error("{}: row without a point index: {row}", dir.display())]
    NoPointIndex {
        /// The shard.
        dir: PathBuf,
        /// The row.
        row: String,
    },
    /// A row of another shard.
    #[error("{}: design point {point} does not belong to shard {index}/{count} (shard.json does not match the rows)", dir.display())]
    NotInShard {
        /// The shard.
        dir: PathBuf,
        /// The point.
        point: usize,
        /// The shard's 1-based index.
        index: usize,
        /// Its shard count.
        count: usize,
    },
    /// A point in two shards' `results.csv`.
    #[error("design point {point} appears twice: in {} and {}", first.display(), second.display())]
    Twice {
        /// The point.
        point: usize,
        /// The shard it was first found in.
        first: PathBuf,
        /// The other.
        second: PathBuf,
    },
    /// A `results.jsonl` line without a point.
    #[error("{}: bad results.jsonl line", .0.display())]
    BadJsonl(PathBuf),
    /// A point twice in the `results.jsonl` files.
    #[error("design point {0} appears twice in results.jsonl files")]
    TwiceInJsonl(usize),
    /// Points no shard holds.
    #[error("{missing} of {total} design points missing ({list}): a shard is absent, failed or was interrupted")]
    Missing {
        /// How many.
        missing: usize,
        /// The study's points.
        total: usize,
        /// The first ones.
        list: String,
    },
    /// A point beyond the study's.
    #[error("design point {point} is beyond the study's {total} points")]
    Beyond {
        /// The point.
        point: usize,
        /// The study's points.
        total: usize,
    },
    /// `results.csv` and `results.jsonl` hold different points.
    #[error("results.jsonl and results.csv hold different design points")]
    FilesDiffer,
    /// A header that is not the columns of `study.json`.
    #[error("the results.csv header is not the columns of study.json ({0})")]
    HeaderNotColumns(String),
    /// A row whose two files disagree.
    #[error("{}: results.csv and results.jsonl disagree at design point {point} ({why}); a file was edited or damaged: run the shard again", dir.display())]
    RowsDisagree {
        /// The shard.
        dir: PathBuf,
        /// The point.
        point: usize,
        /// Which value differs.
        why: String,
    },
}

/// Output files that disagree with each other.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Inconsistency {
    /// `--resume`: a row of `results.csv` and its line of `results.jsonl` disagree.
    #[error("--resume: results.csv and results.jsonl disagree at design point {point} ({why}); a file was edited or damaged: restore it, or run again without --resume")]
    ResumeRowsDisagree {
        /// The point.
        point: usize,
        /// Which value differs.
        why: String,
    },
    /// A row of `results.csv` that does not read back as the study's row.
    #[error("{0}")]
    BadRow(String),
    /// `results.csv` lacks a column a step needs.
    #[error("{what}: results.csv has no `{column}` column")]
    MissingColumn {
        /// The step (`verify`).
        what: &'static str,
        /// The metric's column.
        column: String,
    },
}

fn located(path: &std::path::Path, line: Option<usize>, key: Option<&str>, msg: &str) -> String {
    let mut s = path.display().to_string();
    if let Some(l) = line {
        s.push_str(&format!(":{l}"));
    }
    s.push_str(": ");
    if let Some(k) = key {
        s.push_str(&format!("`{k}`: "));
    }
    s.push_str(msg);
    s
}

impl Error {
    /// This error at `path`.
    pub fn with_path(self, path: impl Into<PathBuf>) -> Self {
        Error::WithPath {
            path: path.into(),
            err: Box::new(self),
        }
    }

    /// This error at 1-based `line`.
    pub fn with_line(self, line: usize) -> Self {
        Error::WithLine {
            line,
            err: Box::new(self),
        }
    }

    /// The message with every cause, `context: cause: cause…` (see [`report`]).
    pub fn report(&self) -> String {
        report(self)
    }

    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, error: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            error,
        }
    }

    /// A command-line argument error.
    pub fn argument(key: &str, message: impl Into<String>) -> Self {
        Error::Argument {
            key: key.to_string(),
            message: message.into(),
        }
    }
}

/// The message of `e` followed by its causes, joined by `: `. A cause whose text its
/// predecessor already shows (errors that print their cause inline, as the model crates' and
/// [`Error::WithPath`] do) is not repeated.
pub fn report(e: &(dyn std::error::Error + 'static)) -> String {
    let mut out = String::new();
    let mut prev = String::new();
    let mut link = Some(e);
    while let Some(err) = link {
        let text = err.to_string();
        if prev.is_empty() || !prev.contains(&text) {
            if !out.is_empty() {
                out.push_str(": ");
            }
            out.push_str(&text);
        }
        prev = text;
        link = err.source();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn causes_are_chained_typed_and_shown_once() {
        let core = rmct_core::Design::from_toml_str("name = 1").unwrap_err();
        let e = Error::InvalidDesign(core.clone());
        // the cause is typed and reachable
        let src = std::error::Error::source(&e).unwrap();
        assert!(src.downcast_ref::<rmct_core::Error>().is_some());
        assert_eq!(e.report(), format!("invalid design: {core}"));
        // a model crate error that prints its own cause inline is not repeated
        let m = Error::Magnet(rmct_magnet::Error::Design(core.clone()));
        assert_eq!(m.report(), format!("reluctance network: design: {core}"));
        let w = Error::Inconsistent(Inconsistency::BadRow("differ".into()))
            .with_line(3)
            .with_path("results.csv");
        assert_eq!(w.report(), "results.csv: line 3: differ");
        assert!(
            matches!(&w, Error::WithPath { err, .. } if matches!(**err, Error::WithLine { line: 3, .. }))
        );
    }
}

/// Why a model or a value is not available ([`Error::Unavailable`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Unavailable {
    /// The design lacks the section a model is built from.
    #[error("design `{design}` has no [{section}] section: {model} needs its {what}")]
    MissingSection {
        /// The design's name.
        design: String,
        /// The section (`magnetics`, `coupling_table`).
        section: &'static str,
        /// The model that needs it.
        model: &'static str,
        /// What it takes from it.
        what: &'static str,
    },
    /// A mesh-level static metric came out non-finite.
    #[error("mesh level: `{metric}` is not finite ({value})")]
    NonFinite {
        /// The metric.
        metric: &'static str,
        /// Its value.
        value: f64,
    },
    /// A K_T/K_Q table named relative to a design file whose path is not known.
    #[error("propeller.hydro.table `{name}`: the table is read relative to the design file, whose path is not known here")]
    TableWithoutDesignPath {
        /// The table's name as written.
        name: String,
    },
    /// A dynamic metric without a dynamic model.
    #[error("dynamic metrics need models.dynamic = \"reduced\" or \"rigid\"")]
    NoDynamicModel,
    /// A dynamic metric of a design only the mesh level represents.
    #[error("{note}; the dynamic models need the fast network's torque map")]
    MeshOnlyDynamic {
        /// The row's note (why it is at the mesh level).
        note: String,
    },
    /// The servo's move run gave no samples.
    #[error("servo move run returned no samples")]
    NoServoSamples,
    /// A comparison side lacks a pose.
    #[error("{side} has no pose {pose}")]
    MissingPose {
        /// The side's label.
        side: String,
        /// The pose, as printed.
        pose: String,
    },
    /// Nothing to compare.
    #[error("no pose to compare")]
    NoPose,
}
