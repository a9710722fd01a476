//! The error type of rmct-table: what is wrong with a table, naming the row (0-based index into
//! the poses given) and the column, so that the file reader can name the file and the line.

/// Why a table cannot be a coupling law.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The table has no pose.
    #[error("the table has no pose")]
    Empty,
    /// The pole count is not even in 2..=24.
    #[error("pole count must be even and between 2 and 24, got {0}")]
    PoleCount(u32),
    /// A value is NaN or infinite.
    #[error("row {row}: `{column}` is not finite ({value})")]
    NonFinite {
        /// Row index.
        row: usize,
        /// Column name.
        column: &'static str,
        /// The value.
        value: f64,
    },
    /// A torque beyond [`crate::grid::MAX_TORQUE_NM`]: no coupling's, and the splines of such
    /// values overflow.
    #[error("row {row}: `{column}` = {value} N·m exceeds {max} N·m in magnitude")]
    Magnitude {
        /// Row index.
        row: usize,
        /// Column name.
        column: &'static str,
        /// The value.
        value: f64,
        /// The bound [N·m].
        max: f64,
    },
    /// Two rows hold the same pose.
    #[error("row {row}: duplicate pose (same alpha, theta_h and twist as row {first})")]
    Duplicate {
        /// The later row.
        row: usize,
        /// The earlier row.
        first: usize,
    },
    /// A row comes before its predecessor in (α, θh, twist) order.
    #[error("row {row}: `{column}` decreases: rows must be sorted by alpha_deg, then theta_h_deg, then twist_deg")]
    Unsorted {
        /// Row index.
        row: usize,
        /// The coordinate that decreases.
        column: &'static str,
    },
    /// The poses are not a tensor grid (a slice has other nodes than the first slice).
    #[error("row {row}: ragged grid: {message}")]
    Ragged {
        /// First row of the offending slice.
        row: usize,
        /// Which slice and what differs.
        message: String,
    },
    /// A coordinate's nodes do not cover what the law needs.
    #[error("row {row}: `{column}`: {message}")]
    Coverage {
        /// A row of the offending slice.
        row: usize,
        /// The coordinate.
        column: &'static str,
        /// What is missing.
        message: String,
    },
}
