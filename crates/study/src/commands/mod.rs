//! The single-design commands' computations: [`simulate`], [`torque`], [`compare`], and the CSV
//! writers of their output ([`csv_out`]).

pub mod compare;
pub mod csv_out;
pub mod simulate;
pub mod torque;
