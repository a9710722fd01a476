//! Preconditioned conjugate gradients on the grid's 7-point matrix, sequential (so the result
//! does not depend on the thread count), preconditioned by the diagonal incomplete Cholesky
//! factorisation D-ILU: M = (D + L)·D⁻¹·(D + Lᵀ), L the strict lower part of K in the natural
//! ordering (φ fastest), with the pivots of the modified incomplete Cholesky factorisation
//! MIC(0) (Gustafsson): the fill the factorisation drops is lumped into the diagonal (weight ω),
//! so that M has nearly K's row sums, which cuts the iterations on these anisotropic,
//! high-contrast grids.

use super::stencil::Stencil;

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
/// conjugate gradients preconditioned by one multigrid cycle per iteration
/// ([`super::multigrid`]; the solver of [`super::MeshSolver::Multigrid`]). The cycle is in single
/// precision and so not exactly linear: each new direction is made K-orthogonal to the last
/// explicitly (the flexible form FCG(1), the same iterates as the classical recurrence for a
/// fixed symmetric preconditioner, in exact arithmetic). K's product uses its permeances as the
/// cycle's fine level holds them ([`super::multigrid::Multigrid::fine_matvec_dot`]), the vectors
/// and sums in double precision; the updates of x, r and p each take one pass, fused with the
/// dot products they need.
pub fn solve_multigrid(
    k: &Stencil,
    mg: &mut super::multigrid::Multigrid,
    b: &[f64],
    x0: Option<&[f64]>,
    tol: f64,
    max_iter: usize,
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
    if x0.is_some_and(|v| v.len() == n) {
        mg.fine_matvec_dot(k, &x, &mut q);
        for (ri, qi) in r.iter_mut().zip(&q) {
            *ri -= qi;
        }
    }
    let mut rn = dot(&r, &r).sqrt();
    let mut r_max = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut z = vec![0.0; n];
    let mut p = vec![0.0; n];
    let mut pq = 0.0;
    let mut it = 0;
    while rn > tol * bn && rn.is_finite() && it < max_iter {
        // z = B·r, z·q with the last direction's q = K·p, p = z − (z·q/p·q)·p, and p·r (z read
        // in single precision where the cycle leaves it so)
        let mut pr = 0.0;
        if mg.apply_single(&r, r_max) {
            let zs = mg.fine_z();
            let zq = if it == 0 {
                0.0
            } else {
                zs.iter()
                    .zip(&q)
                    .map(|(&a, &c)| f64::from(a) * c)
                    .sum::<f64>()
                    * r_max
            };
            let beta = if it == 0 { 0.0 } else { zq / pq };
            for ((pi, &zi), &ri) in p.iter_mut().zip(zs).zip(&r) {
                *pi = f64::from(zi) * r_max - beta * *pi;
                pr += *pi * ri;
            }
        } else {
            let zq = mg.apply_scaled(&r, r_max, &mut z, &q);
            let beta = if it == 0 { 0.0 } else { zq / pq };
            for ((pi, &zi), &ri) in p.iter_mut().zip(&z).zip(&r) {
                *pi = zi - beta * *pi;
                pr += *pi * ri;
            }
        }
        pq = mg.fine_matvec_dot(k, &p, &mut q);
        let alpha = pr / pq;
        let (mut rr, mut rm) = (0.0, 0.0f64);
        for (((xi, ri), &pi), &qi) in x.iter_mut().zip(r.iter_mut()).zip(&p).zip(&q) {
            *xi += alpha * pi;
            *ri -= alpha * qi;
            rr += *ri * *ri;
            rm = rm.max(ri.abs());
        }
        it += 1;
        rn = rr.sqrt();
        r_max = rm;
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
