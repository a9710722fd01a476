//! Richardson extrapolation of the mesh level's first-order error (docs/models.md, "Mesh
//! convergence"): the mesh rounds the bodies' edges by about a cell, so a torque is
//! T(h) = T₀ + c·h + O(h²) in a representative cell size h, and two resolutions h₁ > h₂ give
//!
//!   T₀ ≈ T(h₂) + (T(h₂) − T(h₁))·h₂/(h₁ − h₂),
//!
//! with h = n^(−1/3), n the grid's cell count (the representative size of a 3-D grid refined in
//! every direction at once).
//!
//! The formula holds for two grids of one family, one grid refined by one ratio in every
//! direction ([`MeshResolution::refined`]); the presets coarse, medium and fine are not such a
//! family (docs/models.md, "Richardson extrapolation"). The extrapolated level
//! ([`MeshLevelSpec::extrapolated`]) pairs the medium mesh refined by 3/2 and by 9/4 (s = 2/3 and
//! 4/9: 6 and 9 gap layers instead of 4), at the order 1 of the rounded edges; the order is the
//! mixing rule's, not fitted to any table. The medium mesh itself is not in the asymptotic range
//! everywhere (near alignment on the prototype it is 11 % high and its refinement by 3/2 already
//! within 0.5 % of the FEM), so it is not one of the pair.

use super::grid::MeshResolution;
use super::{MeshModel, MeshSolution};
use crate::error::Error;
use crate::geometry::Geometry;
use rmct_core::{AngleState, CouplingTorques};

/// Cell sizes of the extrapolated level's two grids relative to the medium mesh (module doc).
pub const EXTRAPOLATED_SCALES: [f64; 2] = [2.0 / 3.0, 4.0 / 9.0];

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

    /// The extrapolated solution at pose `s` ([`Self::combine`]), and the two solutions it comes
    /// from.
    pub fn evaluate(
        &self,
        s: &AngleState,
    ) -> Result<(MeshSolution, MeshSolution, MeshSolution), Error> {
        let c = self.coarse.evaluate(s)?;
        let f = self.fine.evaluate(s)?;
        Ok((self.combine(&c, &f), c, f))
    }

    /// The extrapolation of the two levels' solutions at one pose, as one solution: torques,
    /// rotor torque and co-energy extrapolated; the spheres' torques, the saturation's |B| of the
    /// finer grid; iterations and unknowns of both.
    pub fn combine(&self, c: &MeshSolution, f: &MeshSolution) -> MeshSolution {
        let (hc, hf) = (cell_size(&self.coarse), cell_size(&self.fine));
        let x = |a: f64, b: f64| extrapolate(a, hc, b, hf);
        MeshSolution {
            torques: CouplingTorques {
                motor_nm: x(c.torques.motor_nm, f.torques.motor_nm),
                propeller_nm: x(c.torques.propeller_nm, f.torques.propeller_nm),
                fork_nm: x(c.torques.fork_nm, f.torques.fork_nm),
                rotor_force_n: [0.0; 3],
            },
            rotor_torque_nm: [0, 1, 2].map(|k| x(c.rotor_torque_nm[k], f.rotor_torque_nm[k])),
            sphere_torques_nm: f.sphere_torques_nm.clone(),
            coenergy_j: x(c.coenergy_j, f.coenergy_j),
            iterations: c.iterations + f.iterations,
            saturation_iterations: c.saturation_iterations + f.saturation_iterations,
            steel_max_b_t: f.steel_max_b_t,
            unknowns: c.unknowns + f.unknowns,
        }
    }
}

/// What a mesh level solves: one grid, or the [`Richardson`] extrapolation of two grids of one
/// family.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MeshLevelSpec {
    /// One grid.
    Single(MeshResolution),
    /// The extrapolation of `coarse` and its refinement `fine` (a grid of the same family).
    Extrapolated {
        /// The coarser grid.
        coarse: MeshResolution,
        /// The finer grid.
        fine: MeshResolution,
    },
}

impl MeshLevelSpec {
    /// The extrapolated level: the medium mesh refined in every direction by the
    /// [`EXTRAPOLATED_SCALES`] (module doc).
    pub fn extrapolated() -> Self {
        let m = MeshResolution::medium();
        Self::Extrapolated {
            coarse: m.refined(EXTRAPOLATED_SCALES[0]),
            fine: m.refined(EXTRAPOLATED_SCALES[1]),
        }
    }
}

/// A mesh level of one geometry, built from a [`MeshLevelSpec`].
#[derive(Debug, Clone)]
pub enum MeshLevelModel {
    /// One grid.
    Single(Box<MeshModel>),
    /// Two grids and their extrapolation.
    Extrapolated(Box<Richardson>),
}

impl MeshLevelModel {
    /// The level of `geometry` at `spec`.
    pub fn new(geometry: Geometry, spec: MeshLevelSpec) -> Result<Self, Error> {
        Ok(match spec {
            MeshLevelSpec::Single(r) => Self::Single(Box::new(MeshModel::new(geometry, r)?)),
            MeshLevelSpec::Extrapolated { coarse, fine } => {
                Self::Extrapolated(Box::new(Richardson::new(
                    MeshModel::new(geometry.clone(), coarse)?,
                    MeshModel::new(geometry, fine)?,
                )?))
            }
        })
    }

    /// The geometry.
    pub fn geometry(&self) -> &Geometry {
        match self {
            Self::Single(m) => m.geometry(),
            Self::Extrapolated(r) => r.fine.geometry(),
        }
    }

    /// The solution at pose `s` (the extrapolated one for a pair, [`Richardson::combine`]).
    pub fn evaluate(&self, s: &AngleState) -> Result<MeshSolution, Error> {
        match self {
            Self::Single(m) => m.evaluate(s),
            Self::Extrapolated(r) => r.evaluate(s).map(|(x, _, _)| x),
        }
    }

    /// [`Self::evaluate`] at every pose, in parallel (rayon).
    pub fn evaluate_poses(&self, poses: &[AngleState]) -> Vec<Result<MeshSolution, Error>> {
        use rayon::prelude::*;
        poses.par_iter().map(|s| self.evaluate(s)).collect()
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
