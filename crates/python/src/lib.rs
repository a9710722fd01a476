//! The engine as a Python package, `rmct` (PyO3, stable ABI abi3-py39, built by maturin).
//!
//! Every Python function calls the library functions the `studies` command line calls
//! (`rmct-study`), so the values are the command line's to the bit; this crate only converts:
//! arguments in, whole columns out ([`columns`]), errors to Python exceptions. The Python
//! package (`python/rmct/`) builds the pandas DataFrames from the columns.
//!
//! The bindings are behind the `python` feature (maturin turns it on): without it the crate is
//! the column builders only, and `cargo test --workspace` needs no Python.
#![warn(missing_docs)]

pub mod columns;

#[cfg(feature = "python")]
mod bindings;
#[cfg(feature = "python")]
mod errors;
#[cfg(feature = "python")]
mod interrupt;
