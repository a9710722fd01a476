//! Geometric multigrid preconditioner of the grid's 7-point matrix (docs/models.md, "Solver").
//!
//! Levels: the fine grid's cells are aggregated 2 × 2 × 2 along (r, θ, φ) (an odd count leaves
//! one aggregate of three; a direction of fewer than four cells is not coarsened, φ stays
//! periodic) until at most [`COARSEST_CELLS`] cells remain. Prolongation P is piecewise constant
//! on the aggregates and the coarse matrix is Galerkin's K_c = Pᵀ·K·P, which for piecewise-constant
//! P is again a 7-point stencil: the permeance between two aggregates is the sum of the fine
//! permeances across their interface, and the diagonal the sum of the fine diagonals less twice
//! the permeances inside the aggregate. So the coarse levels see the steel–air contrast exactly
//! as the fine one does (the interpolation is not geometric across a material jump, the usual
//! failure of geometric multigrid with jumping coefficients).
//!
//! One application z = B·r is a symmetric V-cycle: pre-smoothing z = M⁻¹·r with the MIC(0)
//! factorisation M of [`super::pcg`] at weight [`SMOOTHER_OMEGA`] (an incomplete factorisation
//! smooths the anisotropic, graded cells that point smoothers leave rough), restriction of the
//! residual r_c = Pᵀ·(r − K·z), the coarse correction z += P·B_c·r_c, and the same smoothing
//! again (z += M⁻¹·(r − K·z)). Pre- and post-smoother are the one symmetric M, so B is symmetric;
//! the coarsest level is solved to [`COARSEST_TOLERANCE`] by MIC-preconditioned CG. Everything
//! is sequential: the bytes do not depend on the thread count.

use super::pcg::Stencil;

/// Levels stop when a level has at most this many cells.
pub const COARSEST_CELLS: usize = 1500;
/// Relative residual of the coarsest level's solve.
pub const COARSEST_TOLERANCE: f64 = 1e-12;
/// Weight of the lumped fill in the smoother's MIC(0) (0: plain D-ILU).
pub const SMOOTHER_OMEGA: f64 = 0.0;

/// Aggregation of one direction: fine index → coarse index.
fn aggregate(n: usize) -> (Vec<usize>, usize) {
    if n < 4 {
        return ((0..n).collect(), n);
    }
    let nc = n / 2;
    ((0..n).map(|i| (i / 2).min(nc - 1)).collect(), nc)
}

/// One level: its matrix, its smoother's pivots, and the map of its cells to the next level's.
#[derive(Debug, Clone)]
struct Level {
    k: Stencil,
    pivots: Vec<f64>,
    /// Coarse cell of every cell (empty on the coarsest level).
    to_coarse: Vec<usize>,
}

/// The multigrid hierarchy of one matrix.
#[derive(Debug, Clone)]
pub struct Multigrid {
    levels: Vec<Level>,
    /// Pivots of the coarsest solve's MIC(0) preconditioner.
    coarsest_pivots: Vec<f64>,
}

/// Galerkin coarse stencil of `k` under the tensor aggregation (module doc), and the map.
fn coarsen(k: &Stencil) -> (Stencil, Vec<usize>) {
    let [nr, nt, np] = k.dims;
    let (mr, cr) = aggregate(nr);
    let (mt, ct) = aggregate(nt);
    let (mp, cp) = aggregate(np);
    let nc = cr * ct * cp;
    let idx = |ir: usize, it: usize, ip: usize| (ir * ct + it) * cp + ip;
    let mut c = Stencil {
        dims: [cr, ct, cp],
        diag: vec![0.0; nc],
        g_r: vec![0.0; nc],
        g_t: vec![0.0; nc],
        g_p: vec![0.0; nc],
    };
    let mut map = vec![0; nr * nt * np];
    for ir in 0..nr {
        for it in 0..nt {
            for ip in 0..np {
                let i = (ir * nt + it) * np + ip;
                let ci = idx(mr[ir], mt[it], mp[ip]);
                map[i] = ci;
                c.diag[ci] += k.diag[i];
                // φ face to (ip + 1) mod np
                let jp = (ip + 1) % np;
                if np > 1 {
                    if mp[jp] == mp[ip] {
                        c.diag[ci] -= 2.0 * k.g_p[i];
                    } else {
                        c.g_p[ci] += k.g_p[i];
                    }
                }
                if it + 1 < nt {
                    if mt[it + 1] == mt[it] {
                        c.diag[ci] -= 2.0 * k.g_t[i];
                    } else {
                        c.g_t[ci] += k.g_t[i];
                    }
                }
                if ir + 1 < nr {
                    if mr[ir + 1] == mr[ir] {
                        c.diag[ci] -= 2.0 * k.g_r[i];
                    } else {
                        c.g_r[ci] += k.g_r[i];
                    }
                }
            }
        }
    }
    (c, map)
}

impl Multigrid {
    /// The hierarchy of `k` (module doc).
    pub fn new(k: &Stencil) -> Self {
        let mut levels = Vec::new();
        let mut cur = k.clone();
        loop {
            let n = cur.diag.len();
            let om: f64 = std::env::var("MG_OM").ok().and_then(|x| x.parse().ok()).unwrap_or(SMOOTHER_OMEGA);
            let pivots = cur.pivots_with(om);
            let dims = cur.dims;
            if n <= COARSEST_CELLS || dims.iter().all(|&d| d < 4) {
                let coarsest_pivots = cur.pivots_with(super::pcg::MIC_OMEGA);
                levels.push(Level {
                    k: cur,
                    pivots,
                    to_coarse: Vec::new(),
                });
                return Self {
                    levels,
                    coarsest_pivots,
                };
            }
            let (next, map) = coarsen(&cur);
            levels.push(Level {
                k: cur,
                pivots,
                to_coarse: map,
            });
            cur = next;
        }
    }

    /// Number of levels (the fine one included).
    pub fn levels(&self) -> usize {
        self.levels.len()
    }

    /// z = B·r, one V-cycle (module doc).
    pub fn apply(&self, r: &[f64], z: &mut [f64]) {
        self.cycle(0, r, z);
    }

    fn cycle(&self, l: usize, r: &[f64], z: &mut [f64]) {
        let lv = &self.levels[l];
        let n = r.len();
        if lv.to_coarse.is_empty() {
            let sol = super::pcg::solve_mic(
                &lv.k,
                &self.coarsest_pivots,
                r,
                None,
                COARSEST_TOLERANCE,
                10 * n + 100,
            );
            z.copy_from_slice(&sol.x);
            return;
        }
        lv.k.precondition(&lv.pivots, r, z);
        let mut res = vec![0.0; n];
        lv.k.matvec(z, &mut res);
        for (x, b) in res.iter_mut().zip(r) {
            *x = b - *x;
        }
        let nc = self.levels[l + 1].k.diag.len();
        let mut rc = vec![0.0; nc];
        for (i, &c) in lv.to_coarse.iter().enumerate() {
            rc[c] += res[i];
        }
        let mut zc = vec![0.0; nc];
        self.cycle(l + 1, &rc, &mut zc);
        let sc: f64 = std::env::var("MG_S").ok().and_then(|x| x.parse().ok()).unwrap_or(1.0);
        for (i, &c) in lv.to_coarse.iter().enumerate() {
            z[i] += sc * zc[c];
        }
        lv.k.matvec(z, &mut res);
        for (x, b) in res.iter_mut().zip(r) {
            *x = b - *x;
        }
        let mut dz = vec![0.0; n];
        lv.k.precondition(&lv.pivots, &res, &mut dz);
        for (a, d) in z.iter_mut().zip(&dz) {
            *a += d;
        }
    }
}

#[cfg(test)]
mod tests {
    //! The Galerkin coarse matrix is Pᵀ·K·P; the multigrid-preconditioned CG solves what the
    //! MIC(0)-preconditioned one solves.
    use super::*;

    /// A random-ish SPD 7-point stencil with a high-contrast block and a far boundary.
    fn stencil(dims: [usize; 3]) -> Stencil {
        let n = dims.iter().product();
        let [nr, nt, np] = dims;
        let mut k = Stencil {
            dims,
            diag: vec![0.0; n],
            g_r: vec![0.0; n],
            g_t: vec![0.0; n],
            g_p: vec![0.0; n],
        };
        for ir in 0..nr {
            for it in 0..nt {
                for ip in 0..np {
                    let i = (ir * nt + it) * np + ip;
                    let steel = (3..6).contains(&ir) && (2..7).contains(&it) && ip % 5 < 2;
                    let mu = if steel { 1000.0 } else { 1.0 };
                    let w = 1.0 + 0.3 * ((i * 7919) % 13) as f64 / 13.0;
                    k.g_p[i] = mu * w;
                    k.g_t[i] = if it + 1 < nt { 0.5 * mu * w } else { 0.0 };
                    k.g_r[i] = if ir + 1 < nr { 3.0 * mu } else { 0.0 };
                }
            }
        }
        for ir in 0..nr {
            for it in 0..nt {
                for ip in 0..np {
                    let i = (ir * nt + it) * np + ip;
                    let j = (ir * nt + it) * np + (ip + 1) % np;
                    k.diag[i] += k.g_p[i];
                    k.diag[j] += k.g_p[i];
                    if it + 1 < nt {
                        k.diag[i] += k.g_t[i];
                        k.diag[i + np] += k.g_t[i];
                    }
                    if ir + 1 < nr {
                        k.diag[i] += k.g_r[i];
                        k.diag[i + nt * np] += k.g_r[i];
                    } else {
                        k.diag[i] += 0.7;
                    }
                }
            }
        }
        k
    }

    #[test]
    fn coarse_matrix_is_galerkin() {
        let k = stencil([9, 7, 10]);
        let (c, map) = coarsen(&k);
        let (n, nc) = (k.diag.len(), c.diag.len());
        // (Pᵀ K P) e_J, column by column, against the coarse stencil's product
        for j in 0..nc {
            let ej: Vec<f64> = (0..n).map(|i| f64::from(u8::from(map[i] == j))).collect();
            let mut y = vec![0.0; n];
            k.matvec(&ej, &mut y);
            let mut col = vec![0.0; nc];
            for i in 0..n {
                col[map[i]] += y[i];
            }
            let mut ec = vec![0.0; nc];
            ec[j] = 1.0;
            let mut yc = vec![0.0; nc];
            c.matvec(&ec, &mut yc);
            for (a, b) in col.iter().zip(&yc) {
                assert!((a - b).abs() <= 1e-12 * k.diag[0].max(1.0) * 1e3, "{a} vs {b}");
            }
        }
    }

    #[test]
    fn multigrid_cg_solves_the_same_system_in_fewer_iterations() {
        let k = stencil([24, 20, 40]);
        let n = k.diag.len();
        let b: Vec<f64> = (0..n).map(|i| ((i * 31) % 17) as f64 - 8.0).collect();
        let mic = super::super::pcg::solve(&k, &b, 1e-10, 5000);
        let mg = Multigrid::new(&k);
        assert!(mg.levels() >= 3, "{}", mg.levels());
        let sol = super::super::pcg::solve_multigrid(&k, &mg, &b, None, 1e-10, 5000);
        assert!(sol.relative_residual <= 1e-10, "{}", sol.relative_residual);
        let scale = mic.x.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        for (a, c) in mic.x.iter().zip(&sol.x) {
            assert!((a - c).abs() < 1e-7 * scale, "{a} vs {c}");
        }
        eprintln!("MG {} MIC {}", sol.iterations, mic.iterations);
        assert!(
            2 * sol.iterations < mic.iterations,
            "{} vs {}",
            sol.iterations,
            mic.iterations
        );
    }
}
