//! Reading a torque table (CSV) for the `table` coupling law and for `studies compare`.
//!
//! Columns by header name, in any order, other columns ignored: `alpha_deg, theta_h_deg,
//! twist_deg, motor_torque_nm, propeller_torque_nm` (required) and `fork_torque_nm` (optional).
//! Degrees are converted to radians here (the file edge). Every error names the file, the line
//! and the column: a missing column, a row with the wrong number of fields, a cell that is not a
//! finite number, |α| ≥ 90° or a torque beyond `rmct_table::grid::MAX_TORQUE_NM` (the table
//! law's limits, applied to `compare`'s poses too); then the grid checks of [`rmct_table::TableLaw::new`] (duplicate pose, ragged
//! or unsorted grid, too few twist points per period), mapped back to the file's lines.

use crate::model::input_file;
use crate::Error;
use rmct_core::units::deg_to_rad;
use rmct_table::grid::MAX_TORQUE_NM;
use rmct_table::{TableLaw, TablePose};
use std::path::{Path, PathBuf};

/// The required columns, in the order of [`TablePose`].
pub const REQUIRED_COLUMNS: [&str; 5] = [
    "alpha_deg",
    "theta_h_deg",
    "twist_deg",
    "motor_torque_nm",
    "propeller_torque_nm",
];
/// The optional fork-torque column.
pub const FORK_COLUMN: &str = "fork_torque_nm";

/// A table read from a file: its poses (SI) and the 1-based line of each.
#[derive(Debug, Clone, PartialEq)]
pub struct TableFile {
    /// The file.
    pub path: PathBuf,
    /// The rows, in file order.
    pub poses: Vec<TablePose>,
    /// The line of each row.
    pub lines: Vec<usize>,
}

fn table_error(path: &Path, line: Option<usize>, column: Option<&str>, message: String) -> Error {
    Error::TableFile {
        path: path.to_path_buf(),
        line,
        column: column.map(str::to_string),
        message,
        source: None,
    }
}

/// Reads the CSV file at `path` (columns above). The poses need not form a grid.
/// The file is at most [`input_file::MAX_TABLE_BYTES`]; its header is checked before the rows
/// are read.
pub fn read_table(path: &Path) -> Result<TableFile, Error> {
    let text = input_file::read_table_capped(path, "a torque table", |head| {
        header_columns(&mut reader(head.as_bytes()), path).map(|_| ())
    })?;
    parse_table(&text, path)
}

/// A CSV reader of a table's text (records end at \n only: a \r\n's \r is trimmed, and a lone
/// \r would otherwise end a record without ending a line, and two rows would be reported at one
/// line).
fn reader(bytes: &[u8]) -> csv::Reader<&[u8]> {
    csv::ReaderBuilder::new()
        .flexible(true)
        .trim(csv::Trim::All)
        .terminator(csv::Terminator::Any(b'\n'))
        .from_reader(bytes)
}

/// The header's names, the index of each required column and of the fork column.
type Columns = (Vec<String>, [usize; 5], Option<usize>);

/// Checks the header (every required column once); its columns.
fn header_columns(reader: &mut csv::Reader<&[u8]>, path: &Path) -> Result<Columns, Error> {
    let headers = reader
        .headers()
        .map_err(|e| table_error(path, Some(1), None, e.to_string()))?
        .clone();
    let names: Vec<String> = headers.iter().map(str::to_string).collect();
    let find = |name: &str| names.iter().position(|h| *h == name);
    for (i, h) in names.iter().enumerate() {
        if names[..i].contains(h) {
            return Err(table_error(
                path,
                Some(1),
                Some(h),
                "column given twice".into(),
            ));
        }
    }
    let mut idx = [0usize; 5];
    for (k, name) in REQUIRED_COLUMNS.iter().enumerate() {
        idx[k] = find(name).ok_or_else(|| {
            table_error(
                path,
                Some(1),
                Some(name),
                format!("missing column (the header has: {})", names.join(", ")),
            )
        })?;
    }
    let fork = find(FORK_COLUMN);
    Ok((names, idx, fork))
}

/// [`read_table`] on text (`path` for messages).
pub fn parse_table(text: &str, path: &Path) -> Result<TableFile, Error> {
    let mut reader = reader(text.as_bytes());
    let (names, idx, fork) = header_columns(&mut reader, path)?;
    let mut poses = Vec::new();
    let mut lines = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map(|p| p.line() as usize);
            table_error(path, line, None, e.to_string())
        })?;
        let line = record.position().map_or(0, |p| p.line() as usize);
        if record.len() != names.len() {
            return Err(table_error(
                path,
                Some(line),
                None,
                format!("{} fields, the header has {}", record.len(), names.len()),
            ));
        }
        let number = |i: usize| -> Result<f64, Error> {
            let cell = &record[i];
            let x: f64 = cell.parse().map_err(|_| {
                table_error(
                    path,
                    Some(line),
                    Some(names[i].as_str()),
                    format!("`{cell}` is not a number"),
                )
            })?;
            if !x.is_finite() {
                return Err(table_error(
                    path,
                    Some(line),
                    Some(names[i].as_str()),
                    format!("must be a finite number, got {cell}"),
                ));
            }
            Ok(x)
        };
        let v: Vec<f64> = idx.iter().map(|&i| number(i)).collect::<Result<_, _>>()?;
        let fork_nm = fork.map(number).transpose()?;
        // the limits of the table law, for every user of a table (`compare` takes any poses)
        if v[0].abs() >= 90.0 {
            return Err(table_error(
                path,
                Some(line),
                Some(REQUIRED_COLUMNS[0]),
                format!("|alpha| must be below 90 deg, got {}", v[0]),
            ));
        }
        let torques = [(3, Some(v[3])), (4, Some(v[4])), (5, fork_nm)];
        for (k, t) in torques {
            let Some(t) = t.filter(|t| t.abs() > MAX_TORQUE_NM) else {
                continue;
            };
            let column = if k == 5 {
                FORK_COLUMN
            } else {
                REQUIRED_COLUMNS[k]
            };
            return Err(table_error(
                path,
                Some(line),
                Some(column),
                format!("|{t:e}| N·m exceeds {MAX_TORQUE_NM:e} N·m: no coupling's torque"),
            ));
        }
        poses.push(TablePose {
            alpha_rad: deg_to_rad(v[0]),
            theta_h_rad: deg_to_rad(v[1]),
            twist_rad: deg_to_rad(v[2]),
            motor_nm: v[3],
            propeller_nm: v[4],
            fork_nm,
        });
        lines.push(line);
    }
    if poses.is_empty() {
        return Err(table_error(path, Some(1), None, "no data rows".into()));
    }
    Ok(TableFile {
        path: path.to_path_buf(),
        poses,
        lines,
    })
}

impl TableFile {
    /// The table as a coupling law of an N = `pole_count` coupling; grid errors name the line.
    pub fn law(&self, pole_count: u32) -> Result<TableLaw, Error> {
        TableLaw::new(&self.poses, pole_count).map_err(|e| self.grid_error(e))
    }

    /// `Err` at the second of two rows with the same pose (within 1e-9 rad on each angle), as
    /// the grid check of [`TableFile::law`] says it: a table that need not form a grid (the
    /// side of `studies compare`) must still give one torque per pose.
    pub fn check_distinct_poses(&self) -> Result<(), Error> {
        let key = |x: f64| (x * 1e9).round() as i64;
        let mut first = std::collections::HashMap::with_capacity(self.poses.len());
        for (row, p) in self.poses.iter().enumerate() {
            let k = (key(p.alpha_rad), key(p.theta_h_rad), key(p.twist_rad));
            if let Some(&f) = first.get(&k) {
                return Err(self.grid_error(rmct_table::Error::Duplicate { row, first: f }));
            }
            first.insert(k, row);
        }
        Ok(())
    }

    fn grid_error(&self, e: rmct_table::Error) -> Error {
        use rmct_table::Error as E;
        let source = e.clone();
        let line = |row: usize| self.lines.get(row).copied();
        let (l, column, message) = match e {
            E::Empty => (Some(1), None, "no data rows".to_string()),
            E::PoleCount(n) => (
                None,
                None,
                format!("pole count must be even in 2..24, got {n}"),
            ),
            E::NonFinite { row, column, value } => (
                line(row),
                Some(column),
                format!("must be finite, got {value}"),
            ),
            E::Magnitude {
                row,
                column,
                value,
                max,
            } => (
                line(row),
                Some(column),
                format!("|{value:e}| N·m exceeds {max:e} N·m: no coupling's torque"),
            ),
            E::Duplicate { row, first } => {
                let p = &self.poses[row];
                (
                    line(row),
                    None,
                    format!(
                        "duplicate pose (alpha, theta_h, twist) = ({}, {}, {}) deg, first at line {}",
                        p.alpha_rad.to_degrees(),
                        p.theta_h_rad.to_degrees(),
                        p.twist_rad.to_degrees(),
                        line(first).unwrap_or(0)
                    ),
                )
            }
            E::Unsorted { row, column } => (
                line(row),
                Some(column),
                "decreases: rows must be sorted by alpha_deg, then theta_h_deg, then twist_deg"
                    .to_string(),
            ),
            E::Ragged { row, message } => (line(row), None, format!("not a full grid: {message}")),
            E::Coverage {
                row,
                column,
                message,
            } => (line(row), Some(column), message),
            other => (None, None, other.to_string()),
        };
        Error::TableFile {
            path: self.path.clone(),
            line: l,
            column: column.map(|c| c.to_string()),
            message,
            source: Some(Box::new(source)),
        }
    }
}

/// The path of a design's table file: relative paths are relative to the design file's directory.
pub fn resolve_table_path(design: &mut rmct_core::Design, design_path: &Path) {
    if let Some(t) = &mut design.coupling_table {
        let file = Path::new(&t.file);
        if file.is_relative() {
            if let Some(dir) = design_path.parent() {
                t.file = dir.join(file).to_string_lossy().into_owned();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GRID: &str = include_str!("../../../../tests/data/fem/coupling3d_n4_linear_grid.csv");

    #[test]
    fn crlf_reads_as_lf_and_a_lone_cr_does_not_merge_lines() {
        let p = Path::new("t.csv");
        let lf = parse_table(GRID, p).unwrap();
        let crlf = parse_table(&GRID.replace('\n', "\r\n"), p).unwrap();
        assert_eq!(lf, crlf);
        assert!(lf.lines.windows(2).all(|w| w[0] < w[1]));
        // a lone CR inside row 7 (line 8): one bad cell on that line, not two rows on one line
        let mut lines: Vec<&str> = GRID.lines().collect();
        let joined = format!("{}\r{}", lines[7], lines[8]);
        lines.splice(7..9, [joined.as_str()]);
        let e = parse_table(&lines.join("\n"), p).unwrap_err();
        assert!(e.to_string().contains("t.csv:8:"), "{e}");
    }

    #[test]
    fn a_grid_error_keeps_the_table_crates_error_as_its_source() {
        let p = Path::new("t.csv");
        // the second data row repeated: a duplicate pose at line 3, first at line 2
        let mut lines: Vec<&str> = GRID.lines().collect();
        lines.insert(2, lines[1]);
        let t = parse_table(&lines.join("\n"), p).unwrap();
        let e = t.check_distinct_poses().unwrap_err();
        assert!(e.to_string().contains("t.csv:3:"), "{e}");
        let source = std::error::Error::source(&e).expect("a source");
        let want = rmct_table::Error::Duplicate { row: 1, first: 0 };
        let got = source.downcast_ref::<rmct_table::Error>().or_else(|| {
            source
                .downcast_ref::<Box<rmct_table::Error>>()
                .map(|b| &**b)
        });
        assert_eq!(got, Some(&want));
        // a file error of this module's own has none
        let own = parse_table("alpha_deg\n", p).unwrap_err();
        assert!(std::error::Error::source(&own).is_none(), "{own}");
    }
}
