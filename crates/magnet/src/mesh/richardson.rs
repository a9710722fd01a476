//! Richardson extrapolation of the mesh level's first-order error (docs/models.md, "Mesh
//! convergence"): the mesh rounds the bodies' edges by about a cell, so a torque is
//! T(h) = T₀ + c·h + O(h²) in a representative cell size h, and two resolutions h₁ > h₂ give
//!
//!   T₀ ≈ T(h₂) + (T(h₂) − T(h₁))·h₂/(h₁ − h₂),
//!
//! with h = n^(−1/3), n the grid's cell count (the representative size of a 3-D grid refined in
//! every direction at once).

use super::{MeshModel, MeshSolution};
use crate::error::Error;
use rmct_core::{AngleState, CouplingTorques};

/// The O(h) Richardson extrapolation of `fine` (at cell size `h_fine`) and `coarse` (at
/// `h_coarse` > `h_fine`) to h = 0.
pub fn extrapolate(coarse: f64, h_coarse: f64, fine: f64, h_fine: f64) -> f64 {
    fine + (fine - coarse) * h_fine / (h_coarse - h_fine)
}

/// The representative cell size of a model's grid, n^(−1/3) (dimensionless: only ratios enter
/// [`extrapolate`]).
pub fn cell_size(m: &MeshModel) -> f64 {
    (m.grid().cells() as f64).powf(-1.0 / 3.0)
}

/// Two mesh levels of one geometry and their extrapolation.
#[derive(Debug, Clone)]
pub struct Richardson {
    /// The coarser level.
    pub coarse: MeshModel,
    /// The finer level.
    pub fine: MeshModel,
}

impl Richardson {
    /// The pair; an error if `fine` has no more cells than `coarse`.
    pub fn new(coarse: MeshModel, fine: MeshModel) -> Result<Self, Error> {
        if fine.grid().cells() <= coarse.grid().cells() {
            return Err(Error::InvalidOption {
                key: "mesh resolution".into(),
                message: "the Richardson pair needs a finer second mesh".into(),
            });
        }
        Ok(Self { coarse, fine })
    }

    /// The extrapolated torques at pose `s`, and the two solutions they come from.
    pub fn evaluate(
        &self,
        s: &AngleState,
    ) -> Result<(CouplingTorques, MeshSolution, MeshSolution), Error> {
        let c = self.coarse.evaluate(s)?;
        let f = self.fine.evaluate(s)?;
        let (hc, hf) = (cell_size(&self.coarse), cell_size(&self.fine));
        let x = |a: f64, b: f64| extrapolate(a, hc, b, hf);
        let t = CouplingTorques {
            motor_nm: x(c.torques.motor_nm, f.torques.motor_nm),
            propeller_nm: x(c.torques.propeller_nm, f.torques.propeller_nm),
            fork_nm: x(c.torques.fork_nm, f.torques.fork_nm),
            rotor_force_n: [0.0; 3],
        };
        Ok((t, c, f))
    }
}

#[cfg(test)]
mod tests {
    use super::extrapolate;

    #[test]
    fn exact_for_a_first_order_error() {
        // T(h) = 2 + 3h: any two sizes give 2
        let t = |h: f64| 2.0 + 3.0 * h;
        assert!((extrapolate(t(0.3), 0.3, t(0.2), 0.2) - 2.0).abs() < 1e-12);
        assert!((extrapolate(t(1.0), 1.0, t(0.1), 0.1) - 2.0).abs() < 1e-12);
    }
}
