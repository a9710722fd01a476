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
//! Saturation (the steel's law [`Steel`], the Roschke fit the fast network uses): in a cell with
//! steel, the steel part's μ_s is the law's μr(|B|) at the cell's flux density, which the harmonic
//! mixing (flux through steel and rest in series) makes the same in both parts:
//!
//!   |B|² = Σ_f A_f·d_f·B_f²/V′,  V′ = Σ_f A_f·d_f/3,  B_f = Φ_f/A_f,
//!
//! over the cell's faces f, so that V′·|B|²/(2μ0μ) is exactly the co-energy of the cell's
//! half-branches. The discrete problem is then the stationary point of the complementary energy
//! Σ_cells V′·(f·w(B) + (1 − f)·B²/(2μ0μ_a)) over the divergence-free face fluxes, convex in them
//! for a monotone B(H) (w(B) = ∫H dB convex, |B| a norm of the fluxes): one solution. It is found
//! by a fixed point on x = ln μ_s of the steel cells: solve K(μ)·ψ = b(μ), F = ln μr(|B|) − x,
//! the cell's step δx = F/max(c, 1) with c = 1 − ∂ln μr/∂ln|B| (the cell's own Newton step
//! at a fixed MMF across it where that is the shorter one, i.e. in saturation; F at a fixed flux
//! through it), the steps mixed over the last [`SATURATION_ANDERSON_DEPTH`] iterates
//! ([`anderson`], a multisecant quasi-Newton method), every linear solve warm-started from the
//! last and stopped at the relative residual 10⁻³·max |F| (within [tol, 10⁻²]: inexact while μ
//! is far from its law), until max |F| < [`SATURATION_TOLERANCE`] (≈ 25 solves, about 150 CG
//! iterations, on the prototype, whose limbs reach 1.4–1.6 T). Linear steel is one solve, the same as before. The co-energy at the
//! solution is the quadratic form below (the secant system's) plus the steel's nonlinear part
//! Σ f·V′·(w′(B) − B²/(2μ0μ_s)), w′ the law's co-energy density; without it the virtual work
//! misses the Maxwell stress by 10–27 % on the saturating prototype (tests/mesh_saturation.rs).
//!
//! Torque: Maxwell stress on the spheres of the gap's interior layer faces (all air), averaged
//! over them: T = (1/μ0)·∮ B_r·(r × B_t) dA on the rotor; B_r is the face's flux over its area,
//! B_t = μ0·H_t from central differences of ψ in the two adjacent layers. The propeller torque is
//! T·z3, the fork torque T·y0, the motor torque the reaction −T·z1.

pub mod anderson;
pub mod bodies;
pub mod grid;
pub mod level;
pub mod multigrid;
pub mod pcg;
pub mod richardson;
pub mod stencil;

use crate::error::Error;
use crate::geometry::Geometry;
use crate::material::{Steel, MU0};
use bodies::{fractions, Bodies, Fractions};
use grid::{Grid, MeshResolution};
use nalgebra::Vector3;
use rmct_core::frames::propeller_rotation;
use rmct_core::{AngleState, CouplingTorques};
use stencil::Stencil;

/// Relative residual the MIC(0)-preconditioned conjugate gradients stop at.
pub const PCG_TOLERANCE: f64 = 1e-9;
/// Relative residual the multigrid-preconditioned conjugate gradients stop at: on the medium
/// mesh the torques are then within 4·10⁻⁶ of the peak of the MIC(0) solution at
/// [`PCG_TOLERANCE`] (docs/models.md, "Solver speed"), and the coarse mesh's mirror images
/// agree to 2·10⁻⁷ N·m.
pub const MULTIGRID_TOLERANCE: f64 = 7e-5;
/// Iteration limit of the conjugate gradients.
pub const PCG_MAX_ITERATIONS: usize = 20_000;
/// The saturation iteration stops when max |ln(μr(B)/μ_s)| over the steel cells is below this.
pub const SATURATION_TOLERANCE: f64 = 1e-6;
/// Steps of the saturation iteration's Anderson mixing.
pub const SATURATION_ANDERSON_DEPTH: usize = 6;
/// Linear solves the saturation iteration may take.
pub const SATURATION_MAX_ITERATIONS: usize = 200;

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
    steel: Steel,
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
    /// Conjugate-gradient iterations (summed over the saturation iteration's linear solves).
    pub iterations: usize,
    /// Linear solves of the saturation iteration (1 for linear steel).
    pub saturation_iterations: usize,
    /// Highest flux density |B| in a cell at least half steel [T] (saturation; 0 for linear
    /// steel, whose iteration does not compute it).
    pub steel_max_b_t: f64,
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
    /// Mesh level of a geometry at a resolution, with the geometry's steel law (linear or
    /// saturating: [`Self::evaluate_warm`]).
    pub fn new(geometry: Geometry, resolution: MeshResolution) -> Result<Self, Error> {
        let steel = geometry.steel;
        if resolution.azimuth_cells < 8
            || resolution.samples == 0
            || !(resolution.scale.is_finite() && resolution.scale > 0.0)
        {
            return Err(Error::InvalidOption {
                key: "mesh resolution".into(),
                message: "needs at least 8 azimuthal cells, one sample line and a positive scale"
                    .into(),
            });
        }
        let grid = Grid::new(&geometry, &resolution);
        Ok(Self {
            geometry,
            grid,
            resolution,
            steel,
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
        self.evaluate_from(s, psi, &mut Vec::new())
    }

    /// Solves the mesh at pose `s` from the state `warm` leaves (the previous pose of a
    /// sequence: its potential, and with saturating steel the steel cells' permeabilities,
    /// which the saturation iteration then starts from instead of μr(0)), and leaves this pose's
    /// state in it; a new [`MeshWarmStart`] is the cold start of [`Self::evaluate`]. The answer
    /// is the same to the solvers' tolerances, not to the bit, as from a cold start.
    pub fn evaluate_sequence(
        &self,
        s: &AngleState,
        warm: &mut MeshWarmStart,
    ) -> Result<MeshSolution, Error> {
        self.evaluate_from(s, &mut warm.psi, &mut warm.mu_s)
    }

    fn evaluate_from(
        &self,
        s: &AngleState,
        psi: &mut Vec<f64>,
        mu_start: &mut Vec<f64>,
    ) -> Result<MeshSolution, Error> {
        self.evaluate_system(s, psi, mu_start)
            .map(|(solution, _)| solution)
    }

    /// [`Self::evaluate_from`], with the system of the last linear solve.
    fn evaluate_system(
        &self,
        s: &AngleState,
        psi: &mut Vec<f64>,
        mu_start: &mut Vec<f64>,
    ) -> Result<(MeshSolution, System), Error> {
        if !(s.theta_m_rad.is_finite() && s.theta_h_rad.is_finite() && s.alpha_rad.is_finite()) {
            return Err(Error::NonFinite {
                what: "angle state",
            });
        }
        let fr = self.fractions(s);
        let Saturated {
            sys,
            iterations,
            solves: saturation_iterations,
            coenergy_correction_j: steel_correction,
            steel_max_b_t,
        } = self.solve_steel(&fr, psi, mu_start)?;
        let psi = psi.as_slice();
        let coenergy = sys.coenergy(psi) + steel_correction;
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
        let solution = MeshSolution {
            torques,
            rotor_torque_nm: [t.x, t.y, t.z],
            sphere_torques_nm: spheres.iter().map(|v| [v.x, v.y, v.z]).collect(),
            coenergy_j: coenergy,
            iterations,
            saturation_iterations,
            steel_max_b_t,
            unknowns: self.grid.cells(),
        };
        Ok((solution, sys))
    }

    /// Solves the mesh at every pose of `poses`, in order, the poses in parallel (rayon), each
    /// from ψ = 0 (a warm start from the previous pose of a sweep was measured to cost more
    /// iterations, not fewer: docs/models.md, "Solver"), so the bytes do not depend on the
    /// thread count.
    pub fn evaluate_poses(&self, poses: &[AngleState]) -> Vec<Result<MeshSolution, Error>> {
        use rayon::prelude::*;
        poses.par_iter().map(|s| self.evaluate(s)).collect()
    }

    /// One linear solve of K(μ)·ψ = b(μ), the conjugate gradients started from `psi` when it
    /// holds a potential of this grid; `psi` is left holding the solution. Returns the CG
    /// iterations.
    fn linear_solve(&self, sys: &System, psi: &mut Vec<f64>, tol: f64) -> Result<usize, Error> {
        let x0 = (psi.len() == sys.b.len()).then_some(psi.as_slice());
        let sol = match self.solver {
            MeshSolver::Mic => {
                let d = sys.k.pivots();
                pcg::solve_mic(&sys.k, &d, &sys.b, x0, tol, PCG_MAX_ITERATIONS)
            }
            MeshSolver::Multigrid => {
                let mut mg = multigrid::Multigrid::new(&sys.k);
                pcg::solve_multigrid(&sys.k, &mut mg, &sys.b, x0, tol, PCG_MAX_ITERATIONS)
            }
        };
        if sol.relative_residual.is_nan() || sol.relative_residual > 1e3 * tol {
            return Err(Error::NotConverged {
                iters: sol.iterations,
                residual: sol.relative_residual,
            });
        }
        *psi = sol.x;
        Ok(sol.iterations)
    }

    /// Solves the mesh with the model's steel law (module doc, "Saturation"): linear steel in
    /// one linear solve; saturating steel by steps on the steel cells' x = ln μ_s until
    /// max |ln(μr(B)/μ_s)| < [`SATURATION_TOLERANCE`], every linear solve warm-started from the
    /// last; `psi` is left holding the potential of the last solve.
    /// `mu_start` holds the steel cells' relative permeabilities to start from (any other
    /// length: μr(0) everywhere) and is left holding the solution's.
    fn solve_steel(
        &self,
        fr: &Fractions,
        psi: &mut Vec<f64>,
        mu_start: &mut Vec<f64>,
    ) -> Result<Saturated, Error> {
        let n = self.grid.cells();
        let mut mu_s = if mu_start.len() == n && !self.steel.is_linear() {
            std::mem::take(mu_start)
        } else {
            vec![self.steel.relative_permeability(0.0); n]
        };
        let mut sys = self.assemble(fr, &mu_s);
        let tol = self.tolerance();
        // the saturation iteration's solves need not be tight while μ is far from its law: the
        // first at a relative residual of 10⁻², then 10⁻³·max |F| of the last F, within
        // [tol, 10⁻²] (the last ones at `tol`; the torques the same to 10⁻⁷ as with every solve
        // at `tol`, in half the CG iterations: module doc)
        let loose = |f: f64| (1e-3 * f).clamp(tol, 1e-2);
        let mut last_tol = if self.steel.is_linear() {
            tol
        } else {
            1e-2f64.max(tol)
        };
        let mut cg = self.linear_solve(&sys, psi, last_tol)?;
        if self.steel.is_linear() {
            return Ok(Saturated {
                sys,
                iterations: cg,
                solves: 1,
                coenergy_correction_j: 0.0,
                steel_max_b_t: 0.0,
            });
        }
        let cells: Vec<usize> = (0..n).filter(|&i| fr.steel[i] > 0.0).collect();
        let mut steps = vec![0.0; cells.len()];
        let mut x: Vec<f64> = cells.iter().map(|&i| mu_s[i].ln()).collect();
        // ln μr stays in [0, ln(2·max μr)] (μr ≥ 1; the law's peak from a scan of |B|)
        let mu_peak = (0..=400)
            .map(|k| self.steel.relative_permeability(0.01 * k as f64))
            .fold(1.0f64, f64::max);
        let x_max = (2.0 * mu_peak).ln();
        let mut mixing = anderson::Anderson::new(SATURATION_ANDERSON_DEPTH);
        let mut best = f64::INFINITY;
        let mut residual = f64::INFINITY;
        for solves in 1..=SATURATION_MAX_ITERATIONS {
            let (b, vol) = self.cell_flux_density(&sys, psi);
            residual = 0.0;
            for (d, &i) in steps.iter_mut().zip(&cells) {
                let (target, dln) = self.steel.mu_r_and_dln_mu_r_d_abs_b(b[i]);
                let f = (target / mu_s[i]).ln();
                // the cell's own Newton step at a fixed MMF across it, δx = F/c with
                // c = 1 − ∂ln μr/∂ln|B|, where that is the smaller step (c > 1: saturation);
                // at a fixed flux through it δx = F (module doc)
                *d = f / (1.0 - dln * b[i]).max(1.0);
                residual = residual.max(f.abs());
            }
            if !residual.is_finite() {
                return Err(Error::NonFinite {
                    what: "mesh steel permeability",
                });
            }
            if residual < SATURATION_TOLERANCE && last_tol <= tol {
                let correction = cells
                    .iter()
                    .map(|&i| {
                        fr.steel[i].min(1.0)
                            * vol[i]
                            * (self.steel.coenergy_density_j_per_m3(b[i])
                                - b[i] * b[i] / (2.0 * MU0 * mu_s[i]))
                    })
                    .sum();
                let steel_max_b_t = cells
                    .iter()
                    .filter(|&&i| fr.steel[i] >= 0.5)
                    .fold(0.0f64, |m, &i| m.max(b[i]));
                *mu_start = mu_s;
                return Ok(Saturated {
                    sys,
                    iterations: cg,
                    solves,
                    coenergy_correction_j: correction,
                    steel_max_b_t,
                });
            }
            if residual > 4.0 * best {
                // the mixing went astray: forget its history (the next step is the plain one)
                mixing.reset();
            }
            best = best.min(residual);
            x = mixing.step(&x, &steps);
            for (xi, &i) in x.iter_mut().zip(&cells) {
                *xi = xi.clamp(0.0, x_max);
                mu_s[i] = xi.exp();
            }
            sys = self.assemble(fr, &mu_s);
            last_tol = loose(residual);
            cg += self.linear_solve(&sys, psi, last_tol)?;
        }
        Err(Error::NotConverged {
            iters: SATURATION_MAX_ITERATIONS,
            residual,
        })
    }

    /// Every cell's flux density |B| [T] and its volume V′ [m³] from the face fluxes of the
    /// solved potential: |B|² = Σ_f A_f·d_f·B_f²/V′, V′ = Σ_f A_f·d_f/3 over the cell's faces f
    /// (B_f = Φ_f/A_f, d_f the centre-to-face distance), so that V′·|B|²/(2μ0μ) is the
    /// co-energy Σ_f ½·Φ_f²·d_f/(μ0·μ·A_f) of the cell's half-branches (module doc).
    fn cell_flux_density(&self, sys: &System, psi: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let gr = &self.grid;
        let (nr, nt, np) = (gr.n_r(), gr.n_theta(), gr.n_phi);
        let n = gr.cells();
        let dphi = gr.dphi();
        let mut sum = vec![0.0; n];
        let mut vol = vec![0.0; n];
        let mut add = |i: usize, a: f64, d: f64, phi: f64| {
            if a > 0.0 {
                sum[i] += d * phi * phi / a;
                vol[i] += a * d / 3.0;
            }
        };
        for ir in 0..nr {
            let (r0, r1) = (gr.r[ir], gr.r[ir + 1]);
            let rc = gr.rc(ir);
            for it in 0..nt {
                let (t0, t1) = (gr.theta[it], gr.theta[it + 1]);
                let tc = gr.tc(it);
                for ip in 0..np {
                    let i = gr.index(ir, it, ip);
                    let a = r1 * r1 * (t0.cos() - t1.cos()) * dphi;
                    if ir + 1 < nr {
                        let j = gr.index(ir + 1, it, ip);
                        let phi = sys.k.g_r[i] * (psi[i] - psi[j] + sys.e_r[i]);
                        add(i, a, r1 - rc, phi);
                        add(j, a, gr.rc(ir + 1) - r1, phi);
                    } else {
                        add(i, a, r1 - rc, sys.g_far[it * np + ip] * psi[i]);
                    }
                    if it + 1 < nt {
                        let j = gr.index(ir, it + 1, ip);
                        let a = t1.sin() * 0.5 * (r1 * r1 - r0 * r0) * dphi;
                        let phi = sys.k.g_t[i] * (psi[i] - psi[j] + sys.e_t[i]);
                        add(i, a, rc * (t1 - tc), phi);
                        add(j, a, rc * (gr.tc(it + 1) - t1), phi);
                    }
                    let j = gr.index(ir, it, if ip + 1 == np { 0 } else { ip + 1 });
                    let a = 0.5 * (r1 * r1 - r0 * r0) * (t1 - t0);
                    let d = 0.5 * rc * tc.sin() * dphi;
                    let phi = sys.k.g_p[i] * (psi[i] - psi[j] + sys.e_p[i]);
                    add(i, a, d, phi);
                    add(j, a, d, phi);
                }
            }
        }
        let b = sum
            .iter()
            .zip(&vol)
            .map(|(s, v)| if *v > 0.0 { (s / v).sqrt() } else { 0.0 })
            .collect();
        (b, vol)
    }

    /// The system at the steel cells' relative permeabilities `mu_s` (per cell; read where the
    /// cell holds steel).
    fn assemble(&self, fr: &Fractions, mu_s: &[f64]) -> System {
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
                    mu[i] = MU0 * mix(f, mu_s[i], mu_a);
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
                // the faces' areas and half-distances, the same along φ
                let a_r = r1 * r1 * (t0.cos() - t1.cos()) * dphi;
                let a_t = t1.sin() * 0.5 * (r1 * r1 - r0 * r0) * dphi;
                let a_p = 0.5 * (r1 * r1 - r0 * r0) * (t1 - t0);
                let d_p = 0.5 * rc * tc.sin() * dphi;
                for ip in 0..np {
                    let i = gr.index(ir, it, ip);
                    // radial face at r1
                    let a = a_r;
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
                        let a = a_t;
                        let tcj = gr.tc(it + 1);
                        let (di, dj) = (rc * (t1 - tc), rc * (tcj - t1));
                        let g = a / (di / mu[i] + dj / mu[j]);
                        let e = hc[i][1] * di + hc[j][1] * dj;
                        k.g_t[i] = g;
                        e_t[i] = e;
                    }
                    // azimuthal face at φ_{ip+1}
                    let j = gr.index(ir, it, if ip + 1 == np { 0 } else { ip + 1 });
                    let (a, d) = (a_p, d_p);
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
                    add(
                        gr.index(ir, it, if ip + 1 == np { 0 } else { ip + 1 }),
                        k.g_p[i],
                        e_p[i],
                    );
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
        (gr.gap_first + 1..gr.gap_first + gr.gap_cells)
            .map(|m| {
                let mut total = Vector3::zeros();
                self.maxwell_faces(psi, sys, m, |_, _, _, dt| total += dt);
                total
            })
            .collect()
    }

    /// The Maxwell stress on the interior gap sphere at radial face index `m`, face by face:
    /// calls `f(it, ip, Φ, dT)` with the face's radial flux Φ = B_r·A [Wb] (outwards) and its
    /// torque on the rotor dT = r·e_r × B_t·B_r·A/μ0 [N·m] (world axes).
    fn maxwell_faces(
        &self,
        psi: &[f64],
        sys: &System,
        m: usize,
        mut f: impl FnMut(usize, usize, f64, Vector3<f64>),
    ) {
        let gr = &self.grid;
        let (nt, np) = (gr.n_theta(), gr.n_phi);
        let dphi = gr.dphi();
        let h_tan = |ir: usize, it: usize, ip: usize| -> (f64, f64) {
            let rc = gr.rc(ir);
            let (ia, ib) = (it.saturating_sub(1), (it + 1).min(nt - 1));
            let dt = gr.tc(ib) - gr.tc(ia);
            let ht = -(psi[gr.index(ir, ib, ip)] - psi[gr.index(ir, ia, ip)]) / (rc * dt);
            let pn = if ip + 1 == np { 0 } else { ip + 1 };
            let pp = (ip + np - 1) % np;
            let hp = -(psi[gr.index(ir, it, pn)] - psi[gr.index(ir, it, pp)])
                / (rc * gr.tc(it).sin() * 2.0 * dphi);
            (ht, hp)
        };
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
                f(it, ip, flux, (e_p * b_t - e_t * b_p) * (b_r * rf * a / MU0));
            }
        }
    }

    /// The field on the gap's middle sphere at pose `s`, face by face (the mesh level as a
    /// microscope: where the flux crosses the gap and where the torque is made, to set beside the
    /// fast network's branches, [`crate::ReluctanceNetwork::gap_contributions`]). The faces'
    /// torques sum to that sphere's entry of [`MeshSolution::sphere_torques_nm`].
    pub fn gap_field(&self, s: &AngleState) -> Result<GapField, Error> {
        let mut psi = Vec::new();
        let (solution, sys) = self.evaluate_system(s, &mut psi, &mut Vec::new())?;
        let gr = &self.grid;
        let m = gr.gap_first + gr.gap_cells / 2;
        let mut faces = Vec::with_capacity(gr.n_theta() * gr.n_phi);
        let dphi = gr.dphi();
        self.maxwell_faces(&psi, &sys, m, |it, ip, flux, dt| {
            faces.push(GapFace {
                polar_rad: gr.tc(it),
                azimuth_rad: (ip as f64 + 0.5) * dphi,
                flux_wb: flux,
                torque_nm: [dt.x, dt.y, dt.z],
            })
        });
        Ok(GapField {
            radius_m: gr.r[m],
            faces,
            solution,
        })
    }
}

/// One face of the gap's middle sphere ([`MeshModel::gap_field`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GapFace {
    /// Polar angle of the face centre from z0 [rad].
    pub polar_rad: f64,
    /// Azimuth of the face centre about z0 [rad].
    pub azimuth_rad: f64,
    /// Radial flux through the face, outwards [Wb].
    pub flux_wb: f64,
    /// Maxwell-stress torque on the rotor through this face, world axes [N·m].
    pub torque_nm: [f64; 3],
}

/// The field on the gap's middle sphere ([`MeshModel::gap_field`]).
#[derive(Debug, Clone, PartialEq)]
pub struct GapField {
    /// Radius of the sphere [m].
    pub radius_m: f64,
    /// Its faces, polar rows outer, azimuth inner.
    pub faces: Vec<GapFace>,
    /// The pose's solution.
    pub solution: MeshSolution,
}

/// What a sequence of poses carries from one pose to the next ([`MeshModel::evaluate_sequence`]):
/// the potential ψ and the steel cells' relative permeabilities. `Default` is a cold start.
#[derive(Debug, Clone, Default)]
pub struct MeshWarmStart {
    psi: Vec<f64>,
    mu_s: Vec<f64>,
}

/// The outcome of [`MeshModel::solve_steel`].
struct Saturated {
    /// The system of the last linear solve.
    sys: System,
    /// CG iterations, summed over the linear solves.
    iterations: usize,
    /// Linear solves.
    solves: usize,
    /// The steel's co-energy beyond the quadratic form of the last system,
    /// Σ f·V′·(w′(B) − B²/(2μ0μ_s)) over the steel cells [J] (0 for linear steel).
    coenergy_correction_j: f64,
    /// Highest |B| in a cell at least half steel [T] (0 for linear steel).
    steel_max_b_t: f64,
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
                    let j = base + (if ip + 1 == np { 0 } else { ip + 1 });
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
    /// The model (one grid, or the extrapolation of two).
    pub model: richardson::MeshLevelModel,
}

impl rmct_core::CouplingLaw for MeshCoupling {
    fn name(&self) -> &str {
        "mesh"
    }
    fn pole_count(&self) -> u32 {
        self.model.geometry().pole_count as u32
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
