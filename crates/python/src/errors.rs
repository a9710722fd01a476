//! rmct-study errors as Python exceptions: input errors (a design or study file, a `--set`
//! value, an argument) raise `rmct.DesignError` (a `ValueError`) carrying the file, the line
//! and the key; everything else (I/O on outputs, a locked directory, a model failure) raises
//! `rmct.RunError` (a `RuntimeError`). The message is the command line's (`error: …` without
//! its prefix).

use pyo3::prelude::*;
use rmct_study::Error;
use std::path::PathBuf;

/// Where an error points: file, 1-based line, key; and whether it is an input error.
#[derive(Debug, Default)]
struct Location {
    file: Option<PathBuf>,
    line: Option<usize>,
    key: Option<String>,
    input: bool,
}

/// A command-line flag or `--set KEY=VALUE` as the Python keyword or design key it stands for:
/// `--alpha-deg` → `alpha_deg`, `--duration` → `duration_s`, `--set motor.resistance_ohm=x` →
/// `motor.resistance_ohm`.
fn python_key(flag: &str) -> String {
    if let Some(set) = flag.strip_prefix("--set ") {
        return set
            .split_once('=')
            .map_or(set, |(k, _)| k)
            .trim()
            .to_string();
    }
    // the flags whose Python keyword adds the unit the flag's help gives
    let named = match flag {
        "--duration" => Some("duration_s"),
        "--sample-interval" => Some("sample_interval_s"),
        "--dt" => Some("dt_s"),
        "--voltage" => Some("voltage_v"),
        "--alpha-move-at" => Some("alpha_move_at_s"),
        "--load-torque" => Some("load_torque_nm"),
        _ => None,
    };
    if let Some(n) = named {
        return n.to_string();
    }
    match flag.strip_prefix("--") {
        Some(f) => f.replace('-', "_"),
        None => flag.to_string(),
    }
}

fn locate(e: &Error, at: &mut Location) {
    match e {
        Error::WithPath { path, err } => {
            at.file.get_or_insert_with(|| path.clone());
            locate(err, at);
        }
        Error::WithLine { line, err } => {
            at.line.get_or_insert(*line);
            locate(err, at);
        }
        Error::Design { path, error } => {
            at.file = Some(path.clone());
            at.line = at.line.or(error.line());
            at.key = error.key().map(String::from);
            at.input = true;
        }
        Error::InvalidDesign(error) | Error::Scenario(error) => {
            at.line = at.line.or(error.line());
            at.key = error.key().map(String::from);
            at.input = true;
        }
        Error::StudyFile {
            path, line, key, ..
        } => {
            at.file = Some(path.clone());
            at.line = at.line.or(*line);
            at.key = key.clone();
            at.input = true;
        }
        Error::TableFile {
            path, line, column, ..
        } => {
            at.file = Some(path.clone());
            at.line = at.line.or(*line);
            at.key = column.clone();
            at.input = true;
        }
        Error::DataFile { path, line, .. } => {
            at.file = Some(path.clone());
            at.line = at.line.or(*line);
            at.input = true;
        }
        Error::Argument { key, .. } => {
            at.key = Some(python_key(key));
            at.input = true;
        }
        Error::Shard { .. } | Error::Unavailable(_) => at.input = true,
        Error::Io { path, error } => {
            at.file = Some(path.clone());
            // an input that cannot be read is bad input; an output that cannot be written is not
            at.input = error.kind() == std::io::ErrorKind::NotFound
                || error.kind() == std::io::ErrorKind::InvalidData;
        }
        Error::Output { path, .. } => at.file = Some(path.clone()),
        Error::Locked { dir, .. } => at.file = Some(dir.clone()),
        _ => {}
    }
}

/// The Python exception for `e`: `rmct.DesignError(message, file, line, key)` for input
/// errors, `rmct.RunError(message, file)` otherwise (classes of `rmct._errors`).
pub fn to_py(py: Python<'_>, e: &Error) -> PyErr {
    let mut at = Location::default();
    locate(e, &mut at);
    let message = e.report();
    let file = at.file.map(|p| p.display().to_string());
    let made = (|| -> PyResult<PyErr> {
        let module = py.import("rmct._errors")?;
        let obj = if at.input {
            module.getattr("DesignError")?.call1((
                message.clone(),
                file.clone(),
                at.line,
                at.key.clone(),
            ))?
        } else {
            module
                .getattr("RunError")?
                .call1((message.clone(), file.clone()))?
        };
        Ok(PyErr::from_value(obj))
    })();
    made.unwrap_or_else(|err| err)
}

/// A `ValueError` naming a Python keyword argument, in the command line's words.
pub fn argument(py: Python<'_>, key: &str, message: impl Into<String>) -> PyErr {
    to_py(py, &Error::argument(key, message))
}
