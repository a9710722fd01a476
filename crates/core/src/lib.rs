//! Shared foundation of the RMCT models (Chocron, Prieur, Pino, IEEE/ASME TMech 19(2), 2014).
//!
//! - [`frames`]: the reference frames R0–R3 of the paper's §II (Fig. 4–5).
//! - [`magnetic_angle`]: the magnetic angle of each limb, from eq. 2–3 and from general 3-D
//!   orientations, and the nonhomokinetic deviation.
//! - [`coupling`]: the [`CouplingLaw`] trait every coupling-torque model implements.
//! - [`fem_fit`]: the paper's FEM-fit coupling law (eq. 15) with a restoring sign.
//! - [`design`]: the design file (`geometry/*.toml`): serde types, validation, overrides.
//! - [`scenario`], [`drive`], [`timeseries`]: what the dynamic models share — scenarios (voltage,
//!   α profile), the motor / friction / servo laws (eqs. 8–11), the output samples, the
//!   [`timeseries::Simulator`] trait and the [`timeseries::DynamicModel`] trait (how a model is
//!   built: from parameters or a design, with a propeller load).
//! - [`toml_lines`]: locating a key or a byte offset in TOML text (a leaf module: the errors and
//!   the design both use it).
//! - [`propeller_load`]: the [`PropellerLoad`] trait (hydrodynamic torque and thrust) the
//!   dynamic models take optionally; [`slip`]: loss-of-synchronism detection on a time series.
//! - [`trig`]: sin and cos of one angle in one call (fdlibm's reduction and kernels, ≤ 1 ulp):
//!   the coupling laws' hot path.
//! - [`journal`]: the propeller bushing as a journal (edge loads, linear pressure, friction).
//! - [`units`]: degree / r/min conversions used at the file and CLI edge.
//! - [`names`]: the [`Named`] trait, one spelling per enum variant taken from its serde name.
//!
//! Everything inside is SI (rad, s, N·m, kg·m², V, A, Ω, H).
#![warn(missing_docs)]

pub mod coupling;
pub mod design;
pub mod drive;
pub mod error;
pub mod fem_fit;
pub mod frames;
pub mod journal;
pub mod magnetic_angle;
pub mod names;
pub mod propeller_load;
pub mod scenario;
pub mod slip;
pub mod timeseries;
pub mod toml_lines;
pub mod trig;
pub mod units;

pub use coupling::{AngleState, CouplingKind, CouplingLaw, CouplingTorques, Projection};
pub use design::Design;
pub use error::{Error, ErrorKind};
pub use fem_fit::FemFit;
pub use names::Named;
pub use propeller_load::{HydroLoad, PropellerLoad, SharedPropellerLoad};
pub use scenario::{AlphaProfile, Scenario};
pub use timeseries::{DynamicModel, ModelParams, Sample, Simulator, TimeSeries};
