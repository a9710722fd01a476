//! The checkpoint `checkpoint.json`: every evaluation so far (its generation, genes and rows),
//! rewritten after each generation through a temporary file and a rename, so that a kill at any
//! moment leaves the last complete one. Numbers are stored as their IEEE-754 bits (16 hex
//! digits): a resume reads back exactly what was computed.
//!
//! Only evaluations are stored. A resume replays the search from them ([`super::driver`]):
//! generation 0's designs and each generation's offspring are recomputed from the seed and
//! compared with the stored genes, the survival is recomputed, and the search goes on from
//! the last stored generation. A checkpoint of another study (its `fingerprint`: the input
//! files' SHA-256 and the tool version) is refused.

use crate::error::Error;
use crate::evaluate::PointResult;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The checkpoint's file name.
pub const CHECKPOINT_JSON: &str = "checkpoint.json";

/// One stored evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StoredEvaluation {
    /// Generation it was bred in.
    pub generation: u64,
    /// Genes (bits).
    pub x: Vec<String>,
    /// Metric values of each row (bits; `null` undefined), one list per angle.
    pub metrics: Vec<Vec<Option<String>>>,
    /// Each row's error.
    pub errors: Vec<Option<String>>,
}

/// The file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// Format version (1).
    pub format: u32,
    /// Study fingerprint: input SHA-256 and tool version.
    pub fingerprint: String,
    /// Last complete generation.
    pub generation: u64,
    /// Every evaluation, in order.
    pub evaluations: Vec<StoredEvaluation>,
}

fn bits(x: f64) -> String {
    format!("{:016x}", x.to_bits())
}

fn unbits(s: &str) -> Option<f64> {
    u64::from_str_radix(s, 16).ok().map(f64::from_bits)
}

impl StoredEvaluation {
    /// From genes and rows.
    pub fn new(generation: u64, x: &[f64], rows: &[PointResult]) -> Self {
        Self {
            generation,
            x: x.iter().map(|v| bits(*v)).collect(),
            metrics: rows
                .iter()
                .map(|r| r.metrics.iter().map(|m| m.map(bits)).collect())
                .collect(),
            errors: rows.iter().map(|r| r.error.clone()).collect(),
        }
    }

    /// The genes (`None`: corrupt).
    pub fn genes(&self) -> Option<Vec<f64>> {
        self.x.iter().map(|s| unbits(s)).collect()
    }

    /// The metric values of row `k` (`None`: corrupt).
    pub fn row_metrics(&self, k: usize) -> Option<Vec<Option<f64>>> {
        self.metrics
            .get(k)?
            .iter()
            .map(|m| match m {
                None => Some(None),
                Some(s) => unbits(s).map(Some),
            })
            .collect()
    }
}

impl Checkpoint {
    /// Writes `dir/checkpoint.json` atomically (temporary file, then rename).
    pub fn write(&self, dir: &Path) -> Result<(), Error> {
        let path = dir.join(CHECKPOINT_JSON);
        let tmp = dir.join(format!("{CHECKPOINT_JSON}.tmp"));
        let text = serde_json::to_string(self).expect("checkpoint serialises") + "\n";
        std::fs::write(&tmp, text).map_err(|e| Error::io(&tmp, e))?;
        std::fs::rename(&tmp, &path).map_err(|e| Error::io(&path, e))
    }

    /// Reads `dir/checkpoint.json` (`None` if there is none).
    pub fn read(dir: &Path) -> Result<Option<Self>, Error> {
        let path = dir.join(CHECKPOINT_JSON);
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(Error::io(&path, e)),
        };
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| Error::Output {
                path,
                message: format!("--resume: unreadable checkpoint ({e})"),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_come_back_bit_for_bit() {
        for x in [0.1 + 0.2, -0.0, f64::MIN_POSITIVE, 1.0 / 3.0, f64::INFINITY] {
            assert_eq!(unbits(&bits(x)).unwrap().to_bits(), x.to_bits());
        }
        let row = PointResult {
            point: 0,
            values: vec![],
            metrics: vec![Some(0.1 + 0.2), None],
            error: None,
            note: None,
        };
        let s = StoredEvaluation::new(3, &[1.0 / 3.0], std::slice::from_ref(&row));
        assert_eq!(s.genes().unwrap(), vec![1.0 / 3.0]);
        assert_eq!(s.row_metrics(0).unwrap(), row.metrics);
        let back: StoredEvaluation =
            serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
        assert_eq!(back, s);
    }
}
