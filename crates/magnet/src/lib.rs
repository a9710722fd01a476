//! Reluctance-network (magnetic equivalent circuit) coupling torque of an RMCT (issue 3).
//!
//! - [`geometry`]: the design's `[magnetics]` section in SI, lumped steel and leakage elements;
//! - [`material`]: steel μr(B) (constant or Roschke AISI 430), co-energy density;
//! - [`flux_tube`]: 3-D air-gap permeances between pole faces and limb tips (parry3d);
//! - [`network`], [`solve`]: the circuit and its solution (faer Cholesky, saturation iteration);
//! - [`torque`]: [`ReluctanceNetwork::evaluate`] — torques from co-energy, fluxes, B margins;
//! - [`torque_map`]: [`TorqueMap`], the tabulated network as a [`rmct_core::CouplingLaw`].
#![warn(missing_docs)]

pub mod error;
pub mod flux_tube;
pub mod geometry;
pub mod material;
pub mod network;
pub mod solve;
pub mod torque;
pub mod torque_map;

pub use error::Error;
pub use geometry::Geometry;
pub use material::Steel;
pub use solve::SolveOptions;
pub use torque::{BranchFlux, NetworkSolution, ReluctanceNetwork};
pub use torque_map::{reluctance_coupling, TorqueMap, TorqueMapOptions};
