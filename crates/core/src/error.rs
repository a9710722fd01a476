//! The error type of rmct-core (design files and their values).

use std::fmt;

/// An error from reading or validating a design.
#[derive(Debug, Clone, PartialEq)]
pub struct Error {
    kind: ErrorKind,
}

/// What went wrong.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The text is not valid TOML, or does not have the expected shape (unknown key, wrong type).
    Parse {
        /// 1-based line where known.
        line: Option<usize>,
        /// The dotted key concerned, where known.
        key: Option<String>,
        /// The parser's message.
        message: String,
    },
    /// A value is out of its physical range (negative inertia, NaN, odd pole count…).
    Invalid {
        /// Dotted key of the field, e.g. `motor.inertia_kg_m2`.
        key: String,
        /// 1-based line where known.
        line: Option<usize>,
        /// What is wrong with it.
        message: String,
        /// The value came from an override (`--set`, a sweep), not from the file: no line.
        overridden: bool,
    },
    /// A `KEY=VALUE` override names no parameter of the design or has a bad value.
    Override {
        /// The dotted key.
        key: String,
        /// What is wrong.
        message: String,
    },
}

impl Error {
    /// Builds an error of the given kind.
    pub fn new(kind: ErrorKind) -> Self {
        Self { kind }
    }

    /// An `Invalid` error for `key` (line filled in later by [`Error::with_line_from`]).
    pub fn invalid(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self::new(ErrorKind::Invalid {
            key: key.into(),
            line: None,
            message: message.into(),
            overridden: false,
        })
    }

    /// Whether the error is about a `KEY=VALUE` override rather than a value in the file.
    pub fn is_override(&self) -> bool {
        matches!(
            self.kind,
            ErrorKind::Override { .. }
                | ErrorKind::Invalid {
                    overridden: true,
                    ..
                }
        )
    }

    /// The dotted key concerned, where known.
    pub fn key(&self) -> Option<&str> {
        match &self.kind {
            ErrorKind::Parse { key, .. } => key.as_deref(),
            ErrorKind::Invalid { key, .. } | ErrorKind::Override { key, .. } => Some(key),
        }
    }

    /// What is wrong, without the line and the key.
    pub fn message(&self) -> &str {
        match &self.kind {
            ErrorKind::Parse { message, .. }
            | ErrorKind::Invalid { message, .. }
            | ErrorKind::Override { message, .. } => message,
        }
    }

    /// Marks an `Invalid` error whose key is one of `keys` (or lies inside one) as coming from an
    /// override, so that it cites no line of the file; other errors are returned unchanged.
    pub fn from_overrides<'a>(mut self, keys: impl IntoIterator<Item = &'a str>) -> Self {
        if let ErrorKind::Invalid {
            key, overridden, ..
        } = &mut self.kind
        {
            let hit = keys.into_iter().any(|k| {
                key == k || key.starts_with(&format!("{k}.")) || k.starts_with(&format!("{key}."))
            });
            if hit {
                *overridden = true;
            }
        }
        self
    }

    /// The kind of error.
    pub fn kind(&self) -> &ErrorKind {
        &self.kind
    }

    /// The 1-based line of the error, if known.
    pub fn line(&self) -> Option<usize> {
        match &self.kind {
            ErrorKind::Parse { line, .. } | ErrorKind::Invalid { line, .. } => *line,
            ErrorKind::Override { .. } => None,
        }
    }

    /// Fills in the line of an `Invalid` or `Parse` error by locating its key in `source`.
    pub fn with_line_from(mut self, source: &str) -> Self {
        match &mut self.kind {
            ErrorKind::Invalid {
                key,
                line,
                overridden: false,
                ..
            } if line.is_none() => *line = crate::toml_lines::line_of_key(source, key),
            ErrorKind::Parse {
                key: Some(key),
                line,
                ..
            } if line.is_none() => *line = crate::toml_lines::line_of_key(source, key),
            _ => {}
        }
        self
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let at = |line: &Option<usize>| line.map(|l| format!("line {l}: ")).unwrap_or_default();
        match &self.kind {
            ErrorKind::Parse { line, key, message } => match key {
                Some(k) => write!(f, "{}`{k}`: {message}", at(line)),
                None => write!(f, "{}{message}", at(line)),
            },
            ErrorKind::Invalid {
                key,
                message,
                overridden: true,
                ..
            } => write!(f, "override `{key}`: {message}"),
            ErrorKind::Invalid {
                key, line, message, ..
            } => {
                write!(f, "{}`{key}`: {message}", at(line))
            }
            ErrorKind::Override { key, message } => write!(f, "override `{key}`: {message}"),
        }
    }
}

impl std::error::Error for Error {}
