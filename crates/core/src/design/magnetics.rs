//! `[magnetics]`: magnet, pole-piece and limb geometry for the reluctance network (issue 3).

use crate::error::Error;
use serde::{Deserialize, Serialize};

/// Magnetic geometry of the coupling. Filled in by the reluctance-network work.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct MagneticsDesign {}

impl MagneticsDesign {
    /// Checks the geometry.
    pub fn validate(&self) -> Result<(), Error> {
        Ok(())
    }
}
