//! The error type of rmct-study: study files, output directories, shards and merges.

use std::path::PathBuf;

/// An error from loading a study, running it, or merging shard outputs.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The study file is wrong: syntax error, unknown key, unknown parameter, empty sweep…
    /// Displayed as `FILE:LINE: `KEY`: message` (the parts that are known).
    #[error("{}", located(path, *line, key.as_deref(), message))]
    StudyFile {
        /// The study file.
        path: PathBuf,
        /// 1-based line, where known.
        line: Option<usize>,
        /// The key concerned (e.g. `sweep.magnetics.air_gap_mm`), where known.
        key: Option<String>,
        /// What is wrong.
        message: String,
    },
    /// The base design file could not be read or is invalid.
    #[error("{}: {source}", path.display())]
    Design {
        /// The design file.
        path: PathBuf,
        /// The design error (carries key and line).
        source: rmct_core::Error,
    },
    /// Reading or writing a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A model could not be built or run for one design point (becomes the row's `error`).
    #[error("{0}")]
    Model(String),
    /// A model is not compiled into this build (e.g. the reluctance network before it is wired).
    #[error("model `{model}` is not available in this build")]
    NotAvailable {
        /// The model name.
        model: String,
    },
    /// `--shard I/N` is malformed or out of range.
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
    Merge(String),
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
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}
