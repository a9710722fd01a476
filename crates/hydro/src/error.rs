//! Errors of rmct-hydro.

/// An error building an open-water propeller.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A K_T/K_Q table is malformed (0-based data row).
    #[error("open-water table, row {row}: {message}")]
    Table {
        /// 0-based data row.
        row: usize,
        /// What is wrong.
        message: String,
    },
    /// The design's `[propeller.hydro]` section is invalid.
    #[error(transparent)]
    Design(#[from] rmct_core::Error),
    /// The design has no `[propeller.hydro]` section.
    #[error("the design has no [propeller.hydro] section")]
    NoHydro,
    /// A `table` is named in the design but no table data was given.
    #[error(
        "propeller.hydro.table names `{table}` but its data was not passed in (read it at the edge)"
    )]
    TableNotLoaded {
        /// The table's name in the design.
        table: String,
    },
}
