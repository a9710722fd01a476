//! The single-design commands' computations: [`simulate`], [`torque`], [`compare`], the thrust
//! reversal [`manoeuvre`] and its study file ([`manoeuvre_study`]), and the CSV writers of their
//! output ([`csv_out`]).

pub mod audit;
pub mod compare;
pub mod csv_out;
pub mod manoeuvre;
pub mod manoeuvre_study;
pub mod simulate;
pub mod torque;
