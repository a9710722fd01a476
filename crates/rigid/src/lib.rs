//! The RMCT as a 3-D rigid-body model in Rapier (rapier3d-f64), with bushing radial-load friction.
//!
//! The same [`Scenario`](rmct_core::Scenario) and [`TimeSeries`](rmct_core::TimeSeries) as the
//! reduced model, through [`rmct_core::Simulator`]; the bushing columns are filled.
//!
//! - [`bodies`]: the Rapier world (thruster body, motor shaft, fork, propeller; revolute joints);
//! - [`coupling`]: any [`rmct_core::CouplingLaw`] applied as one equal-and-opposite torque pair;
//! - [`motor`]: eq. 10 integrated alongside the Rapier step;
//! - [`bushing`]: the propeller's joint reaction by Newton–Euler, radial load, load friction;
//! - [`servo`]: the position controller that drives the fork;
//! - [`model`]: [`RigidModel`], [`RigidOptions`] and the per-step loop;
//! - [`identify`]: the bushing friction coefficient from a speed loss;
//! - [`cross_validation`]: rigid vs reduced over a grid of α and voltage.
#![warn(missing_docs)]

pub mod bodies;
pub mod bushing;
pub mod coupling;
pub mod cross_validation;
pub mod error;
pub mod identify;
pub mod model;
pub mod motor;
pub mod servo;

pub use bodies::GroundJoints;
pub use cross_validation::{cross_validate, CrossValidationRow};
pub use error::Error;
pub use identify::{identify_bushing_friction, BushingIdentification};
pub use model::{Diagnostics, RigidModel, RigidOptions, RigidRun, StepTiming};
