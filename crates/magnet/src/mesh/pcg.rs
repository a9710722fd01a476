//! Preconditioned conjugate gradients on the grid's 7-point matrix, sequential (so the result
//! does not depend on the thread count), preconditioned by the diagonal incomplete Cholesky
//! factorisation D-ILU: M = (D + L)·D⁻¹·(D + Lᵀ), L the strict lower part of K in the natural
//! ordering (φ fastest), with the pivots of the modified incomplete Cholesky factorisation
//! MIC(0) (Gustafsson): the fill the factorisation drops is lumped into the diagonal (weight ω),
//! so that M has nearly K's row sums, which cuts the iterations on these anisotropic,
//! high-contrast grids.

/// Weight of the lumped fill in MIC(0) (ω = 0 is plain D-ILU; ω = 1 can break down).
pub const MIC_OMEGA: f64 = 0.99;

/// The symmetric 7-point matrix: `diag[i]`, and the permeances to the next cell along r, θ and
/// φ (periodic) stored at the lower cell (the matrix entry is −G).
#[derive(Debug, Clone)]
pub struct Stencil {
    /// Cells along r, θ, φ.
    pub dims: [usize; 3],
    /// Diagonal.
    pub diag: Vec<f64>,
    /// Permeance to (ir + 1, iθ, iφ).
    pub g_r: Vec<f64>,
    /// Permeance to (ir, iθ + 1, iφ).
    pub g_t: Vec<f64>,
    /// Permeance to (ir, iθ, iφ + 1 mod n_φ).
    pub g_p: Vec<f64>,
}

impl Stencil {
    /// y = K·x.
    pub fn matvec(&self, x: &[f64], y: &mut [f64]) {
        let [nr, nt, np] = self.dims;
        let st = np;
        let sr = nt * np;
        for (i, yi) in y.iter_mut().enumerate() {
            *yi = self.diag[i] * x[i];
        }
        for ir in 0..nr {
            for it in 0..nt {
                let base = (ir * nt + it) * np;
                for ip in 0..np {
                    let i = base + ip;
                    let j = base + (ip + 1) % np;
                    let g = self.g_p[i];
                    y[i] -= g * x[j];
                    y[j] -= g * x[i];
                    if it + 1 < nt {
                        let g = self.g_t[i];
                        y[i] -= g * x[i + st];
                        y[i + st] -= g * x[i];
                    }
                    if ir + 1 < nr {
                        let g = self.g_r[i];
                        y[i] -= g * x[i + sr];
                        y[i + sr] -= g * x[i];
                    }
                }
            }
        }
    }

    /// Neighbours of cell i with a higher index (k, G_ik).
    fn upper(&self, i: usize, out: &mut Vec<(usize, f64)>) {
        let [nr, nt, np] = self.dims;
        let (st, sr) = (np, nt * np);
        let ip = i % np;
        let it = (i / np) % nt;
        let ir = i / sr;
        let base = i - ip;
        out.clear();
        if np > 1 {
            if ip + 1 < np {
                out.push((i + 1, self.g_p[i]));
            }
            if ip == 0 {
                out.push((base + np - 1, self.g_p[base + np - 1]));
            }
        }
        if it + 1 < nt {
            out.push((i + st, self.g_t[i]));
        }
        if ir + 1 < nr {
            out.push((i + sr, self.g_r[i]));
        }
    }

    /// Pivots of the modified incomplete factorisation MIC(0) (module doc): the fill a lower
    /// neighbour j would create between i and j's other upper neighbours k is dropped and,
    /// weighted by [`MIC_OMEGA`], lumped into the diagonal,
    /// d_i = k_ii − Σ_j (G_ij/d_j)·(G_ij + ω·Σ_k G_jk).
    pub fn pivots(&self) -> Vec<f64> {
        self.pivots_with(MIC_OMEGA)
    }

    /// The pivots of [`Self::pivots`] at lumping weight `omega` (0: plain D-ILU).
    pub fn pivots_with(&self, omega: f64) -> Vec<f64> {
        let n = self.diag.len();
        let mut d = self.diag.clone();
        let mut up = Vec::with_capacity(4);
        // the contribution of pivot j to its upper neighbours, pushed forward in order
        let mut sub = vec![0.0; n];
        for j in 0..n {
            let dj = (self.diag[j] - sub[j]).max(1e-3 * self.diag[j]);
            d[j] = dj;
            self.upper(j, &mut up);
            let total: f64 = up.iter().map(|x| x.1).sum();
            for &(k, g) in &up {
                sub[k] += g / dj * (g + omega * (total - g));
            }
        }
        d
    }

    /// z = M⁻¹·r, M = (D + L)·D⁻¹·(D + Lᵀ) with the pivots `d`.
    pub fn precondition(&self, d: &[f64], r: &[f64], z: &mut [f64]) {
        let [nr, nt, np] = self.dims;
        let (st, sr) = (np, nt * np);
        // (D + L) y = r
        for ir in 0..nr {
            for it in 0..nt {
                let base = (ir * nt + it) * np;
                for ip in 0..np {
                    let i = base + ip;
                    let mut s = r[i];
                    if ip > 0 {
                        s += self.g_p[i - 1] * z[i - 1];
                    }
                    if ip == np - 1 && np > 1 {
                        s += self.g_p[i] * z[base];
                    }
                    if it > 0 {
                        s += self.g_t[i - st] * z[i - st];
                    }
                    if ir > 0 {
                        s += self.g_r[i - sr] * z[i - sr];
                    }
                    z[i] = s / d[i];
                }
            }
        }
        // (I + D⁻¹ Lᵀ) z = y
        for ir in (0..nr).rev() {
            for it in (0..nt).rev() {
                let base = (ir * nt + it) * np;
                for ip in (0..np).rev() {
                    let i = base + ip;
                    let mut s = 0.0;
                    if ip + 1 < np {
                        s += self.g_p[i] * z[i + 1];
                    }
                    if ip == 0 && np > 1 {
                        s += self.g_p[base + np - 1] * z[base + np - 1];
                    }
                    if it + 1 < nt {
                        s += self.g_t[i] * z[i + st];
                    }
                    if ir + 1 < nr {
                        s += self.g_r[i] * z[i + sr];
                    }
                    z[i] += s / d[i];
                }
            }
        }
    }
}

/// Outcome of [`solve`].
#[derive(Debug, Clone, PartialEq)]
pub struct PcgResult {
    /// Solution.
    pub x: Vec<f64>,
    /// Iterations used.
    pub iterations: usize,
    /// Final ‖K·x − b‖/‖b‖.
    pub relative_residual: f64,
}

/// Solves K·x = b from x = 0 to ‖r‖ ≤ `tol`·‖b‖, at most `max_iter` iterations, MIC(0)
/// preconditioned (the solver of [`super::MeshSolver::Mic`]).
pub fn solve(k: &Stencil, b: &[f64], tol: f64, max_iter: usize) -> PcgResult {
    let d = k.pivots();
    solve_mic(k, &d, b, None, tol, max_iter)
}

/// [`solve`] with the MIC(0) pivots `d` given and an optional start `x0`.
pub fn solve_mic(
    k: &Stencil,
    d: &[f64],
    b: &[f64],
    x0: Option<&[f64]>,
    tol: f64,
    max_iter: usize,
) -> PcgResult {
    cg(k, b, x0, tol, max_iter, |r, z| k.precondition(d, r, z))
}

/// Solves K·x = b from `x0` (or 0) to ‖b − K·x‖ ≤ `tol`·‖b‖, at most `max_iter` iterations, by
/// conjugate gradients preconditioned by one multigrid V-cycle per iteration
/// ([`super::multigrid`]; the solver of [`super::MeshSolver::Multigrid`]). Each new direction
/// is made K-orthogonal to the last explicitly (the flexible form FCG(1), the same iterates as
/// the classical recurrence for a fixed symmetric preconditioner, in exact arithmetic), and the
/// products use the vectorised kernels of [`super::multigrid`].
pub fn solve_multigrid(
    k: &Stencil,
    mg: &super::multigrid::Multigrid,
    b: &[f64],
    x0: Option<&[f64]>,
    tol: f64,
    max_iter: usize,
) -> PcgResult {
    use super::multigrid::matvec;
    let n = b.len();
    let dot = |a: &[f64], c: &[f64]| a.iter().zip(c).map(|(x, y)| x * y).sum::<f64>();
    let bn = dot(b, b).sqrt();
    let mut x = match x0 {
        Some(v) if v.len() == n && bn > 0.0 => v.to_vec(),
        _ => vec![0.0; n],
    };
    if bn == 0.0 {
        return PcgResult {
            x,
            iterations: 0,
            relative_residual: 0.0,
        };
    }
    let mut r = b.to_vec();
    let mut q = vec![0.0; n];
    if x0.is_some_and(|v| v.len() == n) {
        matvec(k, &x, &mut q);
        for (ri, qi) in r.iter_mut().zip(&q) {
            *ri -= qi;
        }
    }
    let mut rn = dot(&r, &r).sqrt();
    let mut z = vec![0.0; n];
    let mut p = vec![0.0; n];
    let mut pq = 0.0;
    let mut it = 0;
    while rn > tol * bn && rn.is_finite() && it < max_iter {
        mg.apply(&r, &mut z);
        if it == 0 {
            p.copy_from_slice(&z);
        } else {
            // p = z − (z·q/p·q)·p, q = K·p of the last direction
            let beta = dot(&z, &q) / pq;
            for i in 0..n {
                p[i] = z[i] - beta * p[i];
            }
        }
        matvec(k, &p, &mut q);
        pq = dot(&p, &q);
        let alpha = dot(&p, &r) / pq;
        for i in 0..n {
            x[i] += alpha * p[i];
            r[i] -= alpha * q[i];
        }
        it += 1;
        rn = dot(&r, &r).sqrt();
    }
    PcgResult {
        x,
        iterations: it,
        relative_residual: rn / bn,
    }
}

/// Preconditioned conjugate gradients from `x0` (or 0) to ‖b − K·x‖ ≤ `tol`·‖b‖, the
/// preconditioner z = M⁻¹·r given as `precond(r, z)` (symmetric positive definite).
fn cg(
    k: &Stencil,
    b: &[f64],
    x0: Option<&[f64]>,
    tol: f64,
    max_iter: usize,
    mut precond: impl FnMut(&[f64], &mut [f64]),
) -> PcgResult {
    let n = b.len();
    let dot = |a: &[f64], c: &[f64]| a.iter().zip(c).map(|(x, y)| x * y).sum::<f64>();
    let bn = dot(b, b).sqrt();
    let mut x = match x0 {
        Some(v) if v.len() == n && bn > 0.0 => v.to_vec(),
        _ => vec![0.0; n],
    };
    if bn == 0.0 {
        return PcgResult {
            x,
            iterations: 0,
            relative_residual: 0.0,
        };
    }
    let mut r = b.to_vec();
    let mut q = vec![0.0; n];
    if x0.is_some() {
        k.matvec(&x, &mut q);
        for (ri, qi) in r.iter_mut().zip(&q) {
            *ri -= qi;
        }
    }
    let mut rn = dot(&r, &r).sqrt();
    if rn <= tol * bn {
        return PcgResult {
            x,
            iterations: 0,
            relative_residual: rn / bn,
        };
    }
    let mut z = vec![0.0; n];
    precond(&r, &mut z);
    let mut p = z.clone();
    let mut rz = dot(&r, &z);
    let mut it = 0;
    while it < max_iter {
        k.matvec(&p, &mut q);
        let alpha = rz / dot(&p, &q);
        for i in 0..n {
            x[i] += alpha * p[i];
            r[i] -= alpha * q[i];
        }
        it += 1;
        rn = dot(&r, &r).sqrt();
        if rn <= tol * bn || !rn.is_finite() {
            break;
        }
        precond(&r, &mut z);
        let rz_new = dot(&r, &z);
        let beta = rz_new / rz;
        rz = rz_new;
        for i in 0..n {
            p[i] = z[i] + beta * p[i];
        }
    }
    PcgResult {
        x,
        iterations: it,
        relative_residual: rn / bn,
    }
}
