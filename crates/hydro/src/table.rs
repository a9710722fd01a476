//! A tabulated open-water law: K_T(J) and K_Q(J) from measured or published points, linearly
//! interpolated. The data are passed in (model crates read no files; rmct-study parses the
//! CSV and reports file and line).

use crate::Error;

/// K_T and K_Q against J, J strictly increasing.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenWaterTable {
    j: Vec<f64>,
    kt: Vec<f64>,
    kq: Vec<f64>,
}

/// Largest |K_T| and |K_Q| a table may hold: ten times any propeller's (K_T < 1, K_Q < 0.2 in
/// open water), and far below where the interpolation's differences could overflow.
pub const MAX_COEFFICIENT: f64 = 10.0;

impl OpenWaterTable {
    /// A table from rows (J, K_T, K_Q). Needs at least two rows, every value finite, J ≥ 0 and
    /// strictly increasing; the error names the 0-based row.
    pub fn new(rows: &[(f64, f64, f64)]) -> Result<Self, Error> {
        if rows.len() < 2 {
            return Err(Error::Table {
                row: rows.len(),
                message: format!("needs at least two rows (J, K_T, K_Q), got {}", rows.len()),
            });
        }
        for (i, &(j, kt, kq)) in rows.iter().enumerate() {
            if !(j.is_finite() && kt.is_finite() && kq.is_finite()) {
                return Err(Error::Table {
                    row: i,
                    message: format!("values must be finite, got J = {j}, K_T = {kt}, K_Q = {kq}"),
                });
            }
            if kt.abs() > MAX_COEFFICIENT || kq.abs() > MAX_COEFFICIENT {
                return Err(Error::Table {
                    row: i,
                    message: format!(
                        "|K_T| and |K_Q| must be at most {MAX_COEFFICIENT} (open-water \
                         coefficients of propellers are below 1), got K_T = {kt}, K_Q = {kq}"
                    ),
                });
            }
            if j < 0.0 {
                return Err(Error::Table {
                    row: i,
                    message: format!("J must be >= 0, got {j}"),
                });
            }
            if i > 0 && j <= rows[i - 1].0 {
                return Err(Error::Table {
                    row: i,
                    message: format!(
                        "J must increase strictly (non-monotone J): {j} follows {}",
                        rows[i - 1].0
                    ),
                });
            }
        }
        Ok(Self {
            j: rows.iter().map(|r| r.0).collect(),
            kt: rows.iter().map(|r| r.1).collect(),
            kq: rows.iter().map(|r| r.2).collect(),
        })
    }

    /// Largest J of the table.
    pub fn j_max(&self) -> f64 {
        *self.j.last().expect("two rows")
    }

    /// (K_T, K_Q) at J: linear interpolation; held at the end values outside the table.
    pub fn coefficients(&self, j: f64) -> (f64, f64) {
        let n = self.j.len();
        if j <= self.j[0] {
            return (self.kt[0], self.kq[0]);
        }
        if j >= self.j[n - 1] {
            return (self.kt[n - 1], self.kq[n - 1]);
        }
        let k = self.j.partition_point(|&x| x <= j).clamp(1, n - 1);
        let f = (j - self.j[k - 1]) / (self.j[k] - self.j[k - 1]);
        (
            self.kt[k - 1] + f * (self.kt[k] - self.kt[k - 1]),
            self.kq[k - 1] + f * (self.kq[k] - self.kq[k - 1]),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_holds_the_ends() {
        let t =
            OpenWaterTable::new(&[(0.0, 0.4, 0.06), (0.5, 0.2, 0.04), (1.0, 0.0, 0.02)]).unwrap();
        assert_eq!(t.coefficients(0.25), (0.30000000000000004, 0.05));
        assert_eq!(t.coefficients(-1.0), (0.4, 0.06));
        assert_eq!(t.coefficients(2.0), (0.0, 0.02));
        assert_eq!(t.coefficients(0.5), (0.2, 0.04));
        // finite but absurd coefficients (their differences overflow) are refused
        let e = OpenWaterTable::new(&[(0.0, 1.7e308, 0.0), (1.0, -1.7e308, 0.0)]).unwrap_err();
        assert!(e.to_string().contains("at most 10"), "{e}");
    }

    #[test]
    fn non_monotone_j_is_refused_with_its_row() {
        let e = OpenWaterTable::new(&[(0.0, 0.4, 0.06), (0.5, 0.2, 0.04), (0.4, 0.1, 0.03)])
            .unwrap_err();
        assert!(matches!(e, Error::Table { row: 2, .. }), "{e}");
        assert!(e.to_string().contains("non-monotone"), "{e}");
        assert!(OpenWaterTable::new(&[(0.0, 0.4, 0.06)]).is_err());
        assert!(OpenWaterTable::new(&[(0.0, 0.4, 0.06), (0.5, f64::NAN, 0.0)]).is_err());
    }
}
