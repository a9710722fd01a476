//! Second fidelity level: a mesh reluctance network (finite volumes) of the whole coupling on a
//! structured spherical grid, solved sparse by preconditioned conjugate gradients, torques by the
//! Maxwell stress in the air gap (docs/models.md, "Mesh reluctance network").
//!
//! Unknowns: the total scalar potential ψ at the cell centres of [`grid::Grid`] (H = −∇ψ; ψ = 0
//! on the far sphere). Each face between two cells i, j (along r, θ or φ) is a branch: two
//! half-cells in series, each a permeance μ0·μ·A/d (A the face area, d the centre-to-face
//! distance, μ the cell's relative permeability, below) with the MMF F = H_c,d·d of the cell's
//! coercive field along the face normal (B = μ0·μ_rec·(H + H_c) in a magnet):
//!
//!   Φ_ij = G_ij·(ψ_i − ψ_j + F_i + F_j),   1/G_ij = d_i/(μ0 μ_i A) + d_j/(μ0 μ_j A),
//!
//! and Kirchhoff's law Σ_j Φ_ij = 0 in every cell (∇·B = 0) gives K·ψ = b, K symmetric positive
//! definite. The co-energy is W′ = Σ_faces ½·G·(Δψ + F_i + F_j)² (plus the far boundary's
//! ½·G·ψ²), whose minimum over ψ is the solution, so the torque on a body is ∂W′/∂θ at fixed
//! sources (the envelope theorem; checked against the Maxwell stress in tests/mesh.rs).
//!
//! Mixing rule (a cell the steel fills in part, steel fraction f): the harmonic mean
//! μ = 1/(f/μ_s + (1 − f)/μ_a) in every direction, μ_a the non-steel part's (volume-weighted
//! magnet μ_rec and air); a magnet cell's coercive field is the mean H_c = M̄/(μ0·μ_rec),
//! M̄ = Σ_k f_k·B_r·m̂_k (the MMFs of the layers crossed add). In the high-contrast limit the
//! cell's reluctance is that of its air part, so an edge moving through a cell changes the
//! permeances in proportion. The laminate rule (arithmetic mean along the interface) was tried
//! first and rejected on the mesh's own evidence: a sliver of steel in a cell along the flux
//! then shorts the cell, the co-energy stays flat while an edge crosses a cell and jumps when it
//! leaves it, and the virtual-work torque ∂W′/∂θh disagreed with the Maxwell stress by a factor
//! 14 on the coarse mesh (harmonic: 3 %); it also converged more slowly (docs/models.md).
//!
//! Torque: Maxwell stress on the spheres of the gap's interior layer faces (all air), averaged
//! over them: T = (1/μ0)·∮ B_r·(r × B_t) dA on the rotor; B_r is the face's flux over its area,
//! B_t = μ0·H_t from central differences of ψ in the two adjacent layers. The propeller torque is
//! T·z3, the fork torque T·y0, the motor torque the reaction −T·z1.

pub mod bodies;
pub mod grid;
pub mod multigrid;
pub mod pcg;
pub mod richardson;

use crate::error::Error;
use crate::geometry::Geometry;
use crate::material::{Steel, MU0};
use bodies::{fractions, Bodies, Fractions};
use grid::{Grid, MeshResolution};
use nalgebra::Vector3;
use pcg::Stencil;
use rmct_core::frames::propeller_rotation;
use rmct_core::{AngleState, CouplingTorques};

/// Relative residual the MIC(0)-preconditioned conjugate gradients stop at.
pub const PCG_TOLERANCE: f64 = 1e-9;
/// Relative residual the multigrid-preconditioned conjugate gradients stop at: on the medium
/// mesh the torques are then within 2·10⁻⁸ of the peak of the MIC(0) solution at
/// [`PCG_TOLERANCE`] (docs/models.md, "Solver").
pub const MULTIGRID_TOLERANCE: f64 = 1e-6;
/// Iteration limit of the conjugate gradients.
pub const PCG_MAX_ITERATIONS: usize = 20_000;

/// Preconditioner of the conjugate gradients.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MeshSolver {
    /// The geometric multigrid V-cycle of [`multigrid`] (the default).
    #[default]
    Multigrid,
    /// The modified incomplete Cholesky factorisation MIC(0) of [`pcg`] (slower; kept for the
    /// bench and the tests that compare the two).
    Mic,
}

/// The mesh level of one geometry.
#[derive(Debug, Clone)]
pub struct MeshModel {
    geometry: Geometry,
    grid: Grid,
    resolution: MeshResolution,
    mu_s: f64,
    solver: MeshSolver,
    tolerance: Option<f64>,
}

/// The solved mesh at one pose.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshSolution {
    /// Torques on the carrier (about z1), the rotor (about z3) and the fork axis (y0) [N·m].
    pub torques: CouplingTorques,
    /// Whole torque on the rotor about its centre, world axes [N·m] (the mean over the gap's
    /// interior spheres).
    pub rotor_torque_nm: [f64; 3],
    /// The same torque on each interior sphere of the gap, inner first [N·m] (in air the
    /// Maxwell stress is divergence-free: they agree to the discretisation error).
    pub sphere_torques_nm: Vec<[f64; 3]>,
    /// Co-energy W′ [J] (up to a constant of the magnets).
    pub coenergy_j: f64,
    /// Conjugate-gradient iterations.
    pub iterations: usize,
    /// Unknowns.
    pub unknowns: usize,
}

/// Relative permeability of a cell with steel fraction `f` (the rest of mean μr `mu_a`): the
/// harmonic mean 1/(f/μ_s + (1 − f)/μ_a) (module doc).
fn mix(f: f64, mu_s: f64, mu_a: f64) -> f64 {
    if f <= 0.0 {
        mu_a
    } else if f >= 1.0 {
        mu_s
    } else {
        1.0 / (f / mu_s + (1.0 - f) / mu_a)
    }
}

impl MeshModel {
    /// Mesh level of a geometry at a resolution. Linear steel only (an error names the law
    /// otherwise).
    pub fn new(geometry: Geometry, resolution: MeshResolution) -> Result<Self, Error> {
        let mu_s = match geometry.steel {
            Steel::Constant { mu_r } => mu_r,
            _ => {
                return Err(Error::InvalidOption {
                    key: "steel".into(),
                    message: "the mesh level models linear steel only (model = \"constant\")"
                        .into(),
                })
            }
        };
        if resolution.azimuth_cells < 8 || resolution.samples == 0 {
            return Err(Error::InvalidOption {
                key: "mesh resolution".into(),
                message: "needs at least 8 azimuthal cells and one sample line".into(),
            });
        }
        let grid = Grid::new(&geometry, &resolution);
        Ok(Self {
            geometry,
            grid,
            resolution,
            mu_s,
            solver: MeshSolver::default(),
            tolerance: None,
        })
    }

    /// The same model with the preconditioner `solver`.
    pub fn with_solver(mut self, solver: MeshSolver) -> Self {
        self.solver = solver;
        self
    }

    /// The same model with the conjugate gradients stopping at the relative residual
    /// `tolerance` instead of the solver's own ([`PCG_TOLERANCE`], [`MULTIGRID_TOLERANCE`]).
    pub fn with_tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = Some(tolerance);
        self
    }

    /// The relative residual the conjugate gradients stop at.
    pub fn tolerance(&self) -> f64 {
        self.tolerance.unwrap_or(match self.solver {
            MeshSolver::Mic => PCG_TOLERANCE,
            MeshSolver::Multigrid => MULTIGRID_TOLERANCE,
        })
    }

    /// The preconditioner.
    pub fn solver(&self) -> MeshSolver {
        self.solver
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The geometry.
    pub fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    /// Material fractions at a pose.
    pub fn fractions(&self, s: &AngleState) -> Fractions {
        let r3 = propeller_rotation(s.theta_h_rad, s.alpha_rad);
        let b = Bodies::new(&self.geometry, s.theta_m_rad, &r3);
        fractions(&self.grid, &self.geometry, &b, self.resolution.samples)
    }

    /// Solves the mesh at pose `s` from ψ = 0.
    pub fn evaluate(&self, s: &AngleState) -> Result<MeshSolution, Error> {
        let mut psi = Vec::new();
        self.evaluate_warm(s, &mut psi)
    }

    /// Solves the mesh at pose `s`, the conjugate gradients started from `psi` when it holds a
    /// potential of this grid (the previous pose of a sequence: a warm start), else from ψ = 0;
    /// `psi` is left holding this pose's potential. The answer is the same to the solver's
    /// tolerance, not to the bit, as from ψ = 0.
    pub fn evaluate_warm(&self, s: &AngleState, psi: &mut Vec<f64>) -> Result<MeshSolution, Error> {
        if !(s.theta_m_rad.is_finite() && s.theta_h_rad.is_finite() && s.alpha_rad.is_finite()) {
            return Err(Error::NonFinite {
                what: "angle state",
            });
        }
        let fr = self.fractions(s);
        let sys = self.assemble(&fr);
        let x0 = (psi.len() == sys.b.len()).then_some(psi.as_slice());
        let tol = self.tolerance();
        let sol = match self.solver {
            MeshSolver::Mic => {
                let d = sys.k.pivots();
                pcg::solve_mic(&sys.k, &d, &sys.b, x0, tol, PCG_MAX_ITERATIONS)
            }
            MeshSolver::Multigrid => {
                let mg = multigrid::Multigrid::new(&sys.k);
                pcg::solve_multigrid(&sys.k, &mg, &sys.b, x0, tol, PCG_MAX_ITERATIONS)
            }
        };
        if sol.relative_residual.is_nan() || sol.relative_residual > 1e3 * tol {
            return Err(Error::NotConverged {
                iters: sol.iterations,
                residual: sol.relative_residual,
            });
        }
        *psi = sol.x;
        let psi = psi.as_slice();
        let coenergy = sys.coenergy(psi);
        let spheres = self.maxwell_torques(psi, &sys);
        let t = spheres.iter().sum::<Vector3<f64>>() / spheres.len() as f64;
        let r3 = propeller_rotation(s.theta_h_rad, s.alpha_rad);
        let z3 = r3 * Vector3::z();
        let torques = CouplingTorques {
            motor_nm: -t.z,
            propeller_nm: t.dot(&z3),
            fork_nm: t.y,
            rotor_force_n: [0.0; 3],
        };
        if !(t.iter().all(|x| x.is_finite()) && coenergy.is_finite()) {
            return Err(Error::NonFinite {
                what: "mesh torque or co-energy",
            });
        }
        Ok(MeshSolution {
            torques,
            rotor_torque_nm: [t.x, t.y, t.z],
            sphere_torques_nm: spheres.iter().map(|v| [v.x, v.y, v.z]).collect(),
            coenergy_j: coenergy,
            iterations: sol.iterations,
            unknowns: self.grid.cells(),
        })
    }

    /// Solves the mesh at every pose of `poses`, in order, the poses in parallel (rayon), each
    /// from ψ = 0 (a warm start from the previous pose of a sweep was measured to cost more
    /// iterations, not fewer: docs/models.md, "Solver"), so the bytes do not depend on the
    /// thread count.
    pub fn evaluate_poses(&self, poses: &[AngleState]) -> Vec<Result<MeshSolution, Error>> {
        use rayon::prelude::*;
        poses.par_iter().map(|s| self.evaluate(s)).collect()
    }

    fn assemble(&self, fr: &Fractions) -> System {
        let gr = &self.grid;
        let (nr, nt, np) = (gr.n_r(), gr.n_theta(), gr.n_phi);
        let n = gr.cells();
        let dphi = gr.dphi();
        let mu_rec = self.geometry.recoil_permeability;
        let br = self.geometry.remanence_t * self.geometry.flux_leakage_factor;
        // per cell: μ (absolute) and coercive field H_c along e_r, e_θ, e_φ (at the cell centre)
        let mut mu = vec![0.0; n];
        let mut hc = vec![[0.0; 3]; n];
        for ir in 0..nr {
            for it in 0..nt {
                let tc = gr.tc(it);
                for ip in 0..np {
                    let i = gr.index(ir, it, ip);
                    let f = fr.steel[i];
                    let fm = fr.magnet[i];
                    let fa = (1.0 - f - fm).max(0.0);
                    let mu_a = if f < 1.0 && fm > 0.0 {
                        (fm * mu_rec + fa) / (fm + fa).max(1e-300)
                    } else {
                        1.0
                    };
                    mu[i] = MU0 * mix(f, self.mu_s, mu_a);
                    if fm > 0.0 {
                        let pc = (ip as f64 + 0.5) * dphi;
                        let (st, ct, sp, cp) = (tc.sin(), tc.cos(), pc.sin(), pc.cos());
                        let e_r = Vector3::new(st * cp, st * sp, ct);
                        let e_t = Vector3::new(ct * cp, ct * sp, -st);
                        let e_p = Vector3::new(-sp, cp, 0.0);
                        let mv = fr.magnetisation[i] * br;
                        let m_loc = [mv.dot(&e_r), mv.dot(&e_t), mv.dot(&e_p)];
                        hc[i] = m_loc.map(|x| x / (MU0 * mu_rec));
                    }
                }
            }
        }
        let mut k = Stencil {
            dims: [nr, nt, np],
            diag: vec![0.0; n],
            g_r: vec![0.0; n],
            g_t: vec![0.0; n],
            g_p: vec![0.0; n],
        };
        let mut e_r = vec![0.0; n];
        let mut e_t = vec![0.0; n];
        let mut e_p = vec![0.0; n];
        let mut b = vec![0.0; n];
        let mut g_far = vec![0.0; nt * np];
        for ir in 0..nr {
            let (r0, r1) = (gr.r[ir], gr.r[ir + 1]);
            let rc = gr.rc(ir);
            for it in 0..nt {
                let (t0, t1) = (gr.theta[it], gr.theta[it + 1]);
                let tc = gr.tc(it);
                for ip in 0..np {
                    let i = gr.index(ir, it, ip);
                    // radial face at r1
                    let a = r1 * r1 * (t0.cos() - t1.cos()) * dphi;
                    if ir + 1 < nr {
                        let j = gr.index(ir + 1, it, ip);
                        let (di, dj) = (r1 - rc, gr.rc(ir + 1) - r1);
                        let g = a / (di / mu[i] + dj / mu[j]);
                        let e = hc[i][0] * di + hc[j][0] * dj;
                        k.g_r[i] = g;
                        e_r[i] = e;
                    } else {
                        let g = a * mu[i] / (r1 - rc);
                        g_far[it * np + ip] = g;
                        k.diag[i] += g;
                        b[i] -= g * hc[i][0] * (r1 - rc);
                    }
                    // polar face at t1
                    if it + 1 < nt {
                        let j = gr.index(ir, it + 1, ip);
                        let a = t1.sin() * 0.5 * (r1 * r1 - r0 * r0) * dphi;
                        let tcj = gr.tc(it + 1);
                        let (di, dj) = (rc * (t1 - tc), rc * (tcj - t1));
                        let g = a / (di / mu[i] + dj / mu[j]);
                        let e = hc[i][1] * di + hc[j][1] * dj;
                        k.g_t[i] = g;
                        e_t[i] = e;
                    }
                    // azimuthal face at φ_{ip+1}
                    let j = gr.index(ir, it, (ip + 1) % np);
                    let a = 0.5 * (r1 * r1 - r0 * r0) * (t1 - t0);
                    let d = 0.5 * rc * tc.sin() * dphi;
                    let g = a / (d / mu[i] + d / mu[j]);
                    let e = (hc[i][2] + hc[j][2]) * d;
                    k.g_p[i] = g;
                    e_p[i] = e;
                }
            }
        }
        // diagonal and right-hand side: Σ_j G_ij (ψ_i − ψ_j) = −Σ_j G_ij·E_ij (E along i → j)
        let (st, sr) = (np, nt * np);
        for ir in 0..nr {
            for it in 0..nt {
                for ip in 0..np {
                    let i = gr.index(ir, it, ip);
                    let mut add = |j: usize, g: f64, e: f64| {
                        k.diag[i] += g;
                        k.diag[j] += g;
                        b[i] -= g * e;
                        b[j] += g * e;
                    };
                    add(gr.index(ir, it, (ip + 1) % np), k.g_p[i], e_p[i]);
                    if it + 1 < nt {
                        add(i + st, k.g_t[i], e_t[i]);
                    }
                    if ir + 1 < nr {
                        add(i + sr, k.g_r[i], e_r[i]);
                    }
                }
            }
        }
        System {
            k,
            b,
            e_r,
            e_t,
            e_p,
            g_far,
        }
    }

    /// Maxwell-stress torque on the rotor on each of the gap's interior layer faces.
    fn maxwell_torques(&self, psi: &[f64], sys: &System) -> Vec<Vector3<f64>> {
        let gr = &self.grid;
        let (nt, np) = (gr.n_theta(), gr.n_phi);
        let dphi = gr.dphi();
        let h_tan = |ir: usize, it: usize, ip: usize| -> (f64, f64) {
            let rc = gr.rc(ir);
            let (ia, ib) = (it.saturating_sub(1), (it + 1).min(nt - 1));
            let dt = gr.tc(ib) - gr.tc(ia);
            let ht = -(psi[gr.index(ir, ib, ip)] - psi[gr.index(ir, ia, ip)]) / (rc * dt);
            let pn = (ip + 1) % np;
            let pp = (ip + np - 1) % np;
            let hp = -(psi[gr.index(ir, it, pn)] - psi[gr.index(ir, it, pp)])
                / (rc * gr.tc(it).sin() * 2.0 * dphi);
            (ht, hp)
        };
        let mut out = Vec::new();
        for m in gr.gap_first + 1..gr.gap_first + gr.gap_cells {
            let mut total = Vector3::zeros();
            let rf = gr.r[m];
            for it in 0..nt {
                let (t0, t1) = (gr.theta[it], gr.theta[it + 1]);
                let tc = gr.tc(it);
                let a = rf * rf * (t0.cos() - t1.cos()) * dphi;
                for ip in 0..np {
                    let i = gr.index(m - 1, it, ip);
                    let j = gr.index(m, it, ip);
                    let flux = sys.k.g_r[i] * (psi[i] - psi[j] + sys.e_r[i]);
                    let b_r = flux / a;
                    let (ht0, hp0) = h_tan(m - 1, it, ip);
                    let (ht1, hp1) = h_tan(m, it, ip);
                    let b_t = MU0 * 0.5 * (ht0 + ht1);
                    let b_p = MU0 * 0.5 * (hp0 + hp1);
                    let pc = (ip as f64 + 0.5) * dphi;
                    let (st, ct, sp, cp) = (tc.sin(), tc.cos(), pc.sin(), pc.cos());
                    let e_t = Vector3::new(ct * cp, ct * sp, -st);
                    let e_p = Vector3::new(-sp, cp, 0.0);
                    // r e_r × (B_θ e_θ + B_φ e_φ) = r (B_θ e_φ − B_φ e_θ)
                    total += (e_p * b_t - e_t * b_p) * (b_r * rf * a / MU0);
                }
            }
            out.push(total);
        }
        out
    }
}

/// The assembled system and what the co-energy and the stress need.
struct System {
    k: Stencil,
    b: Vec<f64>,
    e_r: Vec<f64>,
    e_t: Vec<f64>,
    e_p: Vec<f64>,
    g_far: Vec<f64>,
}

impl System {
    /// W′ = Σ ½·G·(ψ_i − ψ_j + E)² over the faces, plus the far boundary.
    fn coenergy(&self, psi: &[f64]) -> f64 {
        let [nr, nt, np] = self.k.dims;
        let (st, sr) = (np, nt * np);
        let mut w = 0.0;
        for ir in 0..nr {
            for it in 0..nt {
                let base = (ir * nt + it) * np;
                for ip in 0..np {
                    let i = base + ip;
                    let j = base + (ip + 1) % np;
                    w += 0.5 * self.k.g_p[i] * (psi[i] - psi[j] + self.e_p[i]).powi(2);
                    if it + 1 < nt {
                        w += 0.5 * self.k.g_t[i] * (psi[i] - psi[i + st] + self.e_t[i]).powi(2);
                    }
                    if ir + 1 < nr {
                        w += 0.5 * self.k.g_r[i] * (psi[i] - psi[i + sr] + self.e_r[i]).powi(2);
                    }
                }
            }
        }
        let last = (nr - 1) * sr;
        for (q, g) in self.g_far.iter().enumerate() {
            w += 0.5 * g * psi[last + q].powi(2);
        }
        w
    }
}

/// The mesh level as a [`rmct_core::CouplingLaw`] named `mesh` (each call one solve, seconds:
/// for `studies compare`, not for the dynamic models, which use the fast network's
/// [`crate::TorqueMap`]). A pose that fails to solve gives NaN torques (the compare output
/// shows them); [`MeshModel::evaluate`] gives the error itself.
#[derive(Debug, Clone)]
pub struct MeshCoupling {
    /// The model.
    pub model: MeshModel,
}

impl rmct_core::CouplingLaw for MeshCoupling {
    fn name(&self) -> &str {
        "mesh"
    }
    fn pole_count(&self) -> u32 {
        self.model.geometry.pole_count as u32
    }
    fn torques(&self, s: &AngleState) -> CouplingTorques {
        self.model.evaluate(s).map_or(
            CouplingTorques {
                motor_nm: f64::NAN,
                propeller_nm: f64::NAN,
                fork_nm: f64::NAN,
                rotor_force_n: [0.0; 3],
            },
            |r| r.torques,
        )
    }
    fn energy_j(&self, s: &AngleState) -> f64 {
        self.model.evaluate(s).map_or(f64::NAN, |r| -r.coenergy_j)
    }
    /// The torques are Maxwell stress, the energy the discrete co-energy: they agree to the
    /// mesh's discretisation error (a few %), not to a law's accuracy.
    fn energy_consistent(&self) -> bool {
        false
    }
}
