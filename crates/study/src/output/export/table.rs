//! Reading a `results.csv` back (for summaries, plots, resume and merge).

use crate::error::Error;
use crate::model::metrics::Metric;
use std::path::Path;

/// A results table as text cells.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ResultsTable {
    /// Column names.
    pub headers: Vec<String>,
    /// Rows of cells.
    pub rows: Vec<Vec<String>>,
}

impl ResultsTable {
    /// Parses CSV text.
    pub fn parse(text: &str, path: &Path) -> Result<Self, Error> {
        Self::from_reader(text.as_bytes(), path)
    }

    /// Parses CSV from a reader (a file is streamed, not read into one string first).
    fn from_reader(input: impl std::io::Read, path: &Path) -> Result<Self, Error> {
        let mut r = csv::ReaderBuilder::new()
            .has_headers(true)
            .from_reader(input);
        let bad = |e: csv::Error| Error::Output {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let headers = r.headers().map_err(bad)?.iter().map(String::from).collect();
        let mut rows = Vec::new();
        for rec in r.records() {
            rows.push(rec.map_err(bad)?.iter().map(String::from).collect());
        }
        Ok(Self { headers, rows })
    }

    /// Reads a CSV file.
    pub fn read(path: &Path) -> Result<Self, Error> {
        let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
        Self::from_reader(std::io::BufReader::new(file), path)
    }

    /// Column index by name.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.headers.iter().position(|h| h == name)
    }

    /// The metric columns, in order.
    pub fn metric_columns(&self) -> Vec<(usize, Metric)> {
        self.headers
            .iter()
            .enumerate()
            .filter_map(|(i, h)| {
                Metric::ALL
                    .into_iter()
                    .find(|m| m.name() == h)
                    .map(|m| (i, m))
            })
            .collect()
    }

    /// The parameter columns (between `point` and the first metric), in order.
    pub fn param_columns(&self) -> Vec<usize> {
        let first_metric = self
            .metric_columns()
            .first()
            .map(|m| m.0)
            .unwrap_or(self.headers.len().saturating_sub(1));
        (1..first_metric).collect()
    }

    /// Cell as a number (`None` if empty or not a number).
    pub fn number(&self, row: usize, col: usize) -> Option<f64> {
        self.rows
            .get(row)?
            .get(col)?
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
    }

    /// Rows whose `error` cell is not empty.
    pub fn failed_rows(&self) -> usize {
        let Some(e) = self.column("error") else {
            return 0;
        };
        self.rows
            .iter()
            .filter(|r| r.get(e).is_some_and(|c| !c.is_empty()))
            .count()
    }
}
