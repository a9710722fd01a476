//! Reluctance-network (magnetic equivalent circuit) coupling torque of an RMCT:
//! every permeance from the geometry, nothing calibrated (docs/models.md, "Reluctance network").
//!
//! Front doors:
//! - [`reluctance_coupling`]`(&Design) -> Result<TorqueMap, Error>`: the tabulated network of a
//!   design (needs its `[magnetics]` section) as a [`rmct_core::CouplingLaw`] named
//!   `reluctance`, for the dynamic models;
//! - [`ReluctanceNetwork::from_design`] / [`ReluctanceNetwork::new`] and
//!   [`ReluctanceNetwork::evaluate`]`(&AngleState) -> Result<NetworkSolution, Error>`: one direct
//!   solve — torques on both rotors, co-energy, every branch's flux and B, the magnets' lowest B
//!   (demagnetisation margin) and the steel's highest B (saturation).
//!
//! Modules:
//! - [`geometry`]: the design's `[magnetics]` section in SI, lumped steel and leakage elements;
//! - [`mass`]: volumes, masses, the rotor's inertia and the envelope of the bodies;
//! - [`material`]: steel μr(B) (constant or Roschke AISI 430), co-energy density;
//! - [`flux_tube`]: 3-D air-gap permeances between the stator faces (pole faces and the magnets'
//!   inner faces) and the limb tips (overlap by clipping, fringe tubes over the edge-to-edge
//!   distances), so α enters through the geometry; its parts: [`dual`] (forward-mode
//!   differentiation: numbers and chart points carrying their derivatives), `clip` (areas and
//!   clipping in a face chart) and `fringe` (the fringe tubes' closed-form integral);
//! - [`network`], [`solve`]: the circuit and its solution (skyline Cholesky in reverse
//!   Cuthill–McKee order; saturation by Newton steps, each one nodal solve of the network at the
//!   steel's differential permeance);
//! - [`torque`]: torques from co-energy, ½·Σ u²·∂G/∂θ over the air gaps, about z1, z3 and the
//!   fork axis y0 (T_α = ∂W′/∂α); the net force on the rotor is zero by the N-fold symmetry of a
//!   concentric coupling (eccentricity is not modelled);
//! - [`torque_map`]: [`TorqueMap`], the tabulated network with periodic cubic interpolation.
//!
//! Sign convention (rmct-core): twist δ = θm − θh, δ = 0 at α = 0 is the aligned, stable
//! equilibrium; positive twist gives `propeller_nm > 0` and `motor_nm < 0`.
#![warn(missing_docs)]

mod clip;
pub mod dual;
pub mod error;
pub mod flux_tube;
mod fringe;
pub mod geometry;
pub mod mass;
pub mod material;
pub mod mesh;
pub mod network;
pub mod solve;
pub mod torque;
pub mod torque_map;

pub use error::{Error, Singularity};
pub use geometry::Geometry;
pub use mass::{mass_properties, Densities, MassProperties};
pub use material::Steel;
pub use mesh::grid::MeshResolution;
pub use mesh::richardson::{MeshLevelModel, MeshLevelSpec};
pub use mesh::{
    GapFace, GapField, MeshCoupling, MeshModel, MeshSolution, MeshSolver, MeshWarmStart,
};
pub use solve::SolveOptions;
pub use torque::{BranchFlux, GapContribution, NetworkSolution, ReluctanceNetwork};
pub use torque_map::{reluctance_coupling, TorqueMap, TorqueMapOptions};
