//! The RMCT as a 3-D rigid-body model in Rapier (rapier3d-f64), with bushing radial-load friction.
//!
//! The same [`Scenario`](rmct_core::Scenario) and [`TimeSeries`](rmct_core::TimeSeries) as the
//! reduced model, through [`rmct_core::Simulator`]; the bushing columns are filled.
//!
//! - [`bodies`]: the Rapier world (thruster body, motor shaft, fork, propeller; revolute joints);
//! - [`coupling`]: any [`rmct_core::CouplingLaw`]'s whole load (T_h, the fork torque T_α, the
//!   side force) on the propeller, the reaction on the motor;
//! - [`motor`]: eq. 10 integrated alongside the Rapier step;
//! - [`bushing`]: the propeller's joint reaction by Newton–Euler, radial load, load friction;
//! - [`servo`]: the position controller that drives the fork;
//! - [`model`]: [`RigidModel`] (built from a design or from plain [`RigidParams`]),
//!   [`RigidOptions`] and the per-step loop;
//! - [`identify`]: the bushing friction coefficient from a speed loss.
//!
//! The comparison with the reduced model is in the tests (`tests/cross_validation.rs`) and in
//! `studies/cross_validation.toml`; this crate does not depend on the reduced model.
//!
//! Findings (numbers in the crate README): where the reduced model's assumptions hold (α = 0,
//! or no bushing load friction) the two models agree to < 1e-6 in speed and current and ≈ 1 %
//! in ripple; eq. 11's gyroscopic term acts about x2, not on the servo, which instead holds the
//! field's fork torque; the paper's ≈ 100 r/min loss at α = 30° needs an effective bushing
//! μ = 4.63 with the FEM fit (μ·r/L = 0.69): loads are still missing (docs/models.md).
#![warn(missing_docs)]

pub mod bodies;
pub mod bushing;
pub mod coupling;
pub mod error;
pub mod identify;
pub mod model;
pub mod motor;
pub mod servo;

pub use bodies::GroundJoints;
pub use bushing::BushingParams;
pub use error::Error;
pub use identify::{identify_bushing_friction, BushingIdentification, SteadyState};
pub use model::{Diagnostics, RigidModel, RigidOptions, RigidParams, RigidRun, StepTiming};
