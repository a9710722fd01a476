//! Open-water propeller model of the RMCT in water: the hydrodynamic torque and thrust that
//! load the coupling when the thruster runs underwater (the paper's prototype ran in air).
//!
//! - [`bseries`]: the Wageningen B-series regression of K_T(J), K_Q(J) (Oosterveld & van
//!   Oossanen 1975: 39 K_T and 47 K_Q terms, and the Reynolds correction);
//! - [`table`]: a tabulated K_T/K_Q(J) law (data passed in);
//! - [`propeller`]: [`OpenWaterPropeller`], Q = K_Q·ρ·n·|n|·D⁵, T = K_T·ρ·n·|n|·D⁵ with a
//!   regularised J, implementing [`rmct_core::PropellerLoad`];
//! - [`operating`]: the steady operating point of the drive with this load and the slip
//!   boundary (closed form of eqs. 10, 12–13 at steady state).
#![warn(missing_docs)]

pub mod bseries;
pub mod error;
pub mod operating;
pub mod propeller;
pub mod table;

pub use bseries::BSeries;
pub use error::Error;
pub use operating::{max_speed_before_slip, steady_state, SteadyState};
pub use propeller::{OpenWaterCurves, OpenWaterPropeller};
pub use table::OpenWaterTable;
