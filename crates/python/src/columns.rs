//! Result rows as whole, typed columns (the DataFrames' columns), in the order and with the
//! names of the CSV files the command line writes.

use rmct_study::commands::csv_out::{timeseries_columns, torque_columns};
use rmct_study::commands::torque::TorqueRow;
use rmct_study::spec::study::Study;
use rmct_study::PointResult;

/// One typed column.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// Numbers (an empty CSV cell is NaN).
    F64(Vec<f64>),
    /// Integers (`point`, an integer parameter such as `magnetics.pole_count`).
    I64(Vec<i64>),
    /// Booleans (a boolean parameter).
    Bool(Vec<bool>),
    /// Text, `None` for an empty cell (`error`, a text parameter such as `models.coupling`).
    Str(Vec<Option<String>>),
}

impl Column {
    /// Number of rows.
    pub fn len(&self) -> usize {
        match self {
            Column::F64(v) => v.len(),
            Column::I64(v) => v.len(),
            Column::Bool(v) => v.len(),
            Column::Str(v) => v.len(),
        }
    }

    /// No rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Named columns, in output order.
pub type Columns = Vec<(String, Column)>;

/// Float columns from the study crate's column builders.
fn floats(cols: Vec<(&'static str, Vec<f64>)>) -> Columns {
    cols.into_iter()
        .map(|(n, v)| (n.to_string(), Column::F64(v)))
        .collect()
}

/// The columns of `studies torque` (its CSV's names and values).
pub fn torque(rows: &[TorqueRow]) -> Columns {
    floats(torque_columns(rows))
}

/// The columns of `studies simulate` (its CSV's names and values; empty cells are NaN).
pub fn timeseries(samples: &[rmct_core::Sample]) -> Columns {
    floats(timeseries_columns(samples))
}

/// The columns of `results.csv` for `rows` of `study`: `point`, the parameter columns, the
/// metric columns, `error`. A parameter column is integer when every value is an integer,
/// boolean when every value is a boolean, a number when every value is a number, else text
/// (the types `pandas.read_csv` infers from the file).
pub fn results(study: &Study, rows: &[PointResult]) -> Columns {
    let mut out: Columns = Vec::with_capacity(study.columns.len() + study.metrics.len() + 2);
    out.push((
        "point".into(),
        Column::I64(rows.iter().map(|r| r.point as i64).collect()),
    ));
    for (j, name) in study.columns.iter().enumerate() {
        let cells: Vec<&toml::Value> = rows.iter().map(|r| &r.values[j]).collect();
        out.push((name.clone(), param_column(&cells)));
    }
    for (j, m) in study.metrics.iter().enumerate() {
        out.push((
            m.name().to_string(),
            Column::F64(
                rows.iter()
                    .map(|r| r.metrics[j].unwrap_or(f64::NAN))
                    .collect(),
            ),
        ));
    }
    out.push((
        "error".into(),
        Column::Str(rows.iter().map(|r| r.error.clone()).collect()),
    ));
    out
}

fn param_column(cells: &[&toml::Value]) -> Column {
    use toml::Value;
    if cells.iter().all(|v| matches!(v, Value::Integer(_))) {
        return Column::I64(cells.iter().filter_map(|v| v.as_integer()).collect());
    }
    if cells.iter().all(|v| matches!(v, Value::Boolean(_))) {
        return Column::Bool(cells.iter().filter_map(|v| v.as_bool()).collect());
    }
    if cells
        .iter()
        .all(|v| matches!(v, Value::Integer(_) | Value::Float(_)))
    {
        return Column::F64(
            cells
                .iter()
                .filter_map(|v| rmct_study::number::as_f64(v))
                .collect(),
        );
    }
    Column::Str(
        cells
            .iter()
            .map(|v| Some(rmct_study::output::export::fmt_value(v)))
            .collect(),
    )
}

/// The rows a resumed run kept from an earlier one, read back from its `results.csv`: the
/// parameters are the design points' own values (the file holds them, written from these), the
/// metrics and the error are the file's cells (shortest round-trip numbers: the same bits).
pub fn kept_rows(
    study: &Study,
    table: &rmct_study::output::export::ResultsTable,
    kept: usize,
    first: usize,
    step: usize,
) -> Result<Vec<PointResult>, rmct_study::Error> {
    let (np, nm) = (study.columns.len(), study.metrics.len());
    let mut rows = Vec::with_capacity(kept);
    for (k, cells) in table.rows.iter().take(kept).enumerate() {
        let p = study.point(first + k * step);
        let bad = |m: String| {
            rmct_study::Error::Inconsistent(rmct_study::error::Inconsistency::BadRow(m))
                .with_line(k + 2)
                .with_path(rmct_study::output::export::files::RESULTS_CSV)
        };
        if cells.len() != 2 + np + nm {
            return Err(bad(format!(
                "{} cells, expected {}",
                cells.len(),
                2 + np + nm
            )));
        }
        let mut metrics = Vec::with_capacity(nm);
        for cell in &cells[1 + np..1 + np + nm] {
            metrics.push(if cell.is_empty() {
                None
            } else {
                Some(
                    cell.parse::<f64>()
                        .map_err(|_| bad(format!("`{cell}` is not a number")))?,
                )
            });
        }
        let error = &cells[1 + np + nm];
        rows.push(PointResult {
            point: p.index,
            values: p.values,
            metrics,
            error: (!error.is_empty()).then(|| error.clone()),
            note: None,
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    //! The columns hold the values the CSV writers write: each column, formatted with the
    //! writers' number formatter, gives back the CSV's cells.
    use super::*;
    use rmct_study::number::fmt_f64;

    #[test]
    fn torque_columns_are_the_csv_cells() {
        let law = rmct_core::FemFit::default();
        let rows =
            rmct_study::commands::torque::torque_curves(&law, &[0.0, 30.0], &[0.0, 10.0], 1.0)
                .unwrap();
        let mut csv = Vec::new();
        rmct_study::commands::csv_out::write_torque(&mut csv, &rows).unwrap();
        let text = String::from_utf8(csv).unwrap();
        let cols = torque(&rows);
        let names: Vec<&str> = cols.iter().map(|c| c.0.as_str()).collect();
        let mut lines = text.lines();
        assert_eq!(lines.next().unwrap(), names.join(","));
        for (i, line) in lines.enumerate() {
            let cells: Vec<String> = cols
                .iter()
                .map(|(_, c)| match c {
                    Column::F64(v) => fmt_f64(v[i]),
                    _ => unreachable!("torque columns are numbers"),
                })
                .collect();
            assert_eq!(line, cells.join(","), "row {i}");
        }
        assert_eq!(cols[0].1.len(), rows.len());
    }

    #[test]
    fn timeseries_columns_are_the_csv_cells() {
        let design = rmct_core::Design::from_toml_str(
            &std::fs::read_to_string(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../geometry/chocron2014.toml"
            ))
            .unwrap(),
        )
        .unwrap();
        let request = rmct_study::commands::simulate::SimulateRequest {
            duration_s: 0.05,
            ..Default::default()
        };
        let ts = rmct_study::commands::simulate::simulate(&design, &request).unwrap();
        let mut csv = Vec::new();
        rmct_study::commands::csv_out::write_timeseries(&mut csv, &ts).unwrap();
        let text = String::from_utf8(csv).unwrap();
        let cols = timeseries(&ts.samples);
        let mut lines = text.lines();
        lines.next();
        let mut n = 0;
        for (i, line) in lines.enumerate() {
            let cells: Vec<String> = cols
                .iter()
                .map(|(_, c)| match c {
                    Column::F64(v) if v[i].is_nan() => String::new(),
                    Column::F64(v) => fmt_f64(v[i]),
                    _ => unreachable!("time-series columns are numbers"),
                })
                .collect();
            assert_eq!(line, cells.join(","), "row {i}");
            n += 1;
        }
        assert_eq!(n, ts.samples.len());
        assert!(n > 40);
    }
}
