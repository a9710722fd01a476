//! Loading a design file from disk, with errors that name the file, the line and the key.

use crate::Error;
use rmct_core::design::parse_override;
use rmct_core::Design;
use std::path::{Path, PathBuf};

/// A design read from a file, with the text it came from.
#[derive(Debug, Clone)]
pub struct LoadedDesign {
    /// The file.
    pub path: PathBuf,
    /// The file's text.
    pub source: String,
    /// The validated design (overrides applied).
    pub design: Design,
}

/// Reads and validates the design file at `path`, applying `KEY=VALUE` overrides (`--set`).
pub fn load_design(path: &Path, overrides: &[String]) -> Result<LoadedDesign, Error> {
    let source = crate::model::input_file::read_capped(
        path,
        crate::model::input_file::MAX_TOML_BYTES,
        "a design file",
    )?;
    let parsed = overrides
        .iter()
        .map(|o| parse_override(o))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| set_error(overrides, e))?;
    let mut design = Design::from_toml_str_with(&source, &parsed).map_err(|e| {
        if e.is_override() {
            set_error(overrides, e)
        } else {
            Error::Design {
                path: path.to_path_buf(),
                error: e,
            }
        }
    })?;
    crate::model::table_file::resolve_table_path(&mut design, path);
    // a `[propeller.hydro]` table is read and checked now, so that a bad table is an input
    // error of this file's command, with the table's file and line
    crate::model::hydro::propeller_load(&design, Some(path))?;
    Ok(LoadedDesign {
        path: path.to_path_buf(),
        source,
        design,
    })
}

/// An error in a `--set` value: names the flag and the override as given, not the file's line
/// (the bad value is not in the file).
fn set_error(overrides: &[String], e: rmct_core::Error) -> Error {
    let key = e.key().unwrap_or_default();
    let given = overrides
        .iter()
        .find(|o| o.split_once('=').map_or(o.as_str(), |(k, _)| k).trim() == key)
        .map_or(key, String::as_str);
    Error::Argument {
        key: format!("--set {given}"),
        message: match e.key() {
            Some(k) if e.message().contains(k) => e.message().to_string(),
            Some(k) => format!("`{k}`: {}", e.message()),
            None => e.message().to_string(),
        },
    }
}

/// A human-readable listing of the resolved design: every value in SI with its source.
pub fn describe(design: &Design) -> String {
    let mut out =
        toml::to_string_pretty(design).unwrap_or_else(|e| format!("(cannot print design: {e})\n"));
    let sources = design.sources();
    if !sources.is_empty() {
        out.push_str("\n# origin of each sourced value\n");
        for (key, value, source) in sources {
            out.push_str(&format!("# {key} = {value}: {source}\n"));
        }
    }
    out
}
