//! The error type of rmct-study.

use std::path::PathBuf;

/// An error of a study-runner operation; its message names the file and, where known, the line.
#[derive(Debug, thiserror::Error)]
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
    /// A command-line value is out of range.
    #[error("{key}: {message}")]
    Argument {
        /// The option, e.g. `--duration`.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// A model failed on valid input (non-convergence, step size too small…).
    #[error("{model}: {message}")]
    Model {
        /// Which model.
        model: String,
        /// Its error.
        message: String,
    },
    /// The requested model is not available for this design (e.g. no `[magnetics]` section).
    #[error("{0}")]
    Unavailable(String),
    /// A plot could not be drawn.
    #[error("plot {}: {message}", path.display())]
    Plot {
        /// The SVG file.
        path: PathBuf,
        /// The drawing error.
        message: String,
    },
}

impl Error {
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
