//! What a study asks for: the study file ([`study_file`]) resolved into a [`study::Study`] (base
//! design, [`sweep`] expanded, [`params`] checked, sizes bounded by [`limits`], seeded draws by
//! [`rng`]), and design files with their overrides ([`design_file`]).

pub mod design_file;
pub mod limits;
pub mod params;
pub mod rng;
pub mod study;
pub mod study_file;
pub mod sweep;
pub mod verify;
