//! The paper's reduced state-space RMCT model (Chocron, Prieur & Pino 2014, eq. 14).
//!
//! - [`model`]: [`ReducedModel`], eq. 14 with eqs. 8–13 on any [`rmct_core::CouplingLaw`],
//!   implementing [`rmct_core::Simulator`]; samples at the scenario's fixed interval. Built
//!   from a design or from plain [`ReducedParams`] (no design file needed).
//! - [`options`]: [`ReducedOptions`], [`Integrator`] (RK4, Dormand–Prince 5(4) or 8(5,3)), locked motor.
//! - [`rk4`], [`dopri`], [`dop853`], [`ode`]: the three deterministic integrators
//!   ([`rk4::Rk4`], [`dopri::DormandPrince`], [`dop853::Dop853`]) and what they share, the
//!   [`ode::SegmentIntegrator`] trait they implement.
//! - [`identify`]: identification of a prototype from measurements — least squares on steady
//!   states (eqs. 16–17) and inertia from the step-response rise time (§IV-C).
#![warn(missing_docs)]

pub mod dop853;
pub mod dopri;
pub mod error;
pub mod identify;
pub mod model;
pub mod ode;
pub mod options;
pub mod rk4;

pub use error::Error;
pub use model::{ReducedModel, ReducedParams, Run, State};
pub use ode::{step_budget, SolverStats};
pub use options::{Integrator, ReducedOptions};
