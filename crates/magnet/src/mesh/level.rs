//! One level of the multigrid V-cycle ([`super::multigrid`]) in single precision: the 7-point
//! matrix K and its D-ILU smoother M stored as f32 (a 7-point stencil is bound by memory
//! traffic, which f32 halves), the residual in the difference form, the triangular solves in a
//! wavefront order that runs several independent recurrences at once.
//!
//! Residual: (K·z)_i = d0_i·z_i + Σ_j G_ij·(z_i − z_j), d0_i = k_ii − Σ_j G_ij the cell's
//! permeance to the far boundary (0 inside). In single precision the usual form
//! k_ii·z_i − Σ_j G_ij·z_j loses every digit on a smooth z (the high-contrast rows have
//! k_ii·z_i ≫ (K·z)_i); the differences keep them.
//!
//! Triangular solves of M = (D + L)·D⁻¹·(D + Lᵀ) (the operator of [`super::pcg`], natural
//! ordering, φ fastest): the rows (r, θ) of the forward solve depend on the row before them in θ
//! and in r only, so all rows of one anti-diagonal ir + iθ = w are independent. They are taken
//! [`LANES`] at a time and their recurrences along φ run interleaved (instruction-level
//! parallelism: a lone recurrence is bound by the latency of its multiply-adds). Each row's
//! arithmetic is the sequential order's, so the result is that of the plain natural-order solve,
//! bit for bit, and does not depend on the thread count (there are no threads).

use super::stencil::Stencil;

/// Runs `$f::<M>` for the lane count `$m` (1..=[`LANES`]).
macro_rules! lanes {
    ($m:expr, $f:ident, $($a:expr),*) => {
        match $m {
            8 => $f::<8>($($a),*),
            7 => $f::<7>($($a),*),
            6 => $f::<6>($($a),*),
            5 => $f::<5>($($a),*),
            4 => $f::<4>($($a),*),
            3 => $f::<3>($($a),*),
            2 => $f::<2>($($a),*),
            _ => $f::<1>($($a),*),
        }
    };
}

/// Rows whose recurrences run interleaved.
pub const LANES: usize = 8;

/// One level in single precision.
#[derive(Debug, Clone)]
pub struct Level {
    /// Cells along r, θ, φ.
    pub dims: [usize; 3],
    /// Permeance to the far boundary, k_ii − Σ_j G_ij (module doc).
    pub d0: Vec<f32>,
    /// Permeance to (ir + 1, iθ, iφ).
    pub g_r: Vec<f32>,
    /// Permeance to (ir, iθ + 1, iφ).
    pub g_t: Vec<f32>,
    /// Permeance to (ir, iθ, iφ + 1 mod n_φ).
    pub g_p: Vec<f32>,
    /// Inverse pivots of the smoother's D-ILU.
    pub inv_d: Vec<f32>,
}

/// The far-boundary part d0_i = k_ii − Σ_j G_ij of every row of `k` (double precision).
pub fn boundary_part(k: &Stencil) -> Vec<f64> {
    let [nr, nt, np] = k.dims;
    let (st, sr) = (np, nt * np);
    let mut d0 = k.diag.clone();
    for ir in 0..nr {
        for it in 0..nt {
            let b = (ir * nt + it) * np;
            for ip in 0..np {
                let i = b + ip;
                let j = b + (if ip + 1 == np { 0 } else { ip + 1 });
                d0[i] -= k.g_p[i];
                d0[j] -= k.g_p[i];
                if it + 1 < nt {
                    d0[i] -= k.g_t[i];
                    d0[i + st] -= k.g_t[i];
                }
                if ir + 1 < nr {
                    d0[i] -= k.g_r[i];
                    d0[i + sr] -= k.g_r[i];
                }
            }
        }
    }
    // inside, d0 is 0 but for the rounding of the sums: set it so (K stays a sum of permeance
    // differences and a non-negative diagonal)
    for (d, &k) in d0.iter_mut().zip(&k.diag) {
        if *d < 1e-12 * k {
            *d = 0.0;
        }
    }
    d0
}

/// The pivots of the plain D-ILU (the MIC(0) pivots of [`Stencil::pivots_with`] at ω = 0),
/// d_i = k_ii − Σ_j G_ij²/d_j over the lower neighbours j (at least 10⁻³·k_ii), row by row.
pub fn dilu_pivots(k: &Stencil) -> Vec<f64> {
    let [nr, nt, np] = k.dims;
    let (st, sr) = (np, nt * np);
    let mut d = vec![0.0; k.diag.len()];
    let mut sub = vec![0.0; np];
    for ir in 0..nr {
        for it in 0..nt {
            let b = (ir * nt + it) * np;
            sub.fill(0.0);
            if it > 0 {
                let (g, dj) = (&k.g_t[b - st..b - st + np], &d[b - st..b - st + np]);
                for ((x, &g), &dj) in sub.iter_mut().zip(g).zip(dj) {
                    *x += g * g / dj;
                }
            }
            if ir > 0 {
                let (g, dj) = (&k.g_r[b - sr..b - sr + np], &d[b - sr..b - sr + np]);
                for ((x, &g), &dj) in sub.iter_mut().zip(g).zip(dj) {
                    *x += g * g / dj;
                }
            }
            let pivot = |i: usize, s: f64| (k.diag[i] - s).max(1e-3 * k.diag[i]);
            d[b] = pivot(b, sub[0]);
            for ip in 1..np - 1 {
                let g = k.g_p[b + ip - 1];
                d[b + ip] = pivot(b + ip, sub[ip] + g * g / d[b + ip - 1]);
            }
            let l = b + np - 1;
            let (g, w) = (k.g_p[l - 1], k.g_p[l]);
            d[l] = pivot(l, sub[np - 1] + g * g / d[l - 1] + w * w / d[b]);
        }
    }
    d
}

fn single(v: &[f64]) -> Vec<f32> {
    v.iter().map(|&x| x as f32).collect()
}

impl Level {
    /// The level of `k` with far-boundary part `d0` and the smoother's pivots `pivots`.
    pub fn new(k: &Stencil, d0: &[f64], pivots: &[f64]) -> Self {
        Self {
            dims: k.dims,
            d0: single(d0),
            g_r: single(&k.g_r),
            g_t: single(&k.g_t),
            g_p: single(&k.g_p),
            inv_d: pivots.iter().map(|&d| (1.0 / d) as f32).collect(),
        }
    }

    /// Cells.
    pub fn cells(&self) -> usize {
        self.d0.len()
    }

    /// out = r − K·z (difference form, module doc).
    pub fn residual(&self, z: &[f32], r: &[f32], out: &mut [f32]) {
        let [nr, nt, np] = self.dims;
        for ir in 0..nr {
            for it in 0..nt {
                let b = (ir * nt + it) * np;
                let e = b + np;
                let zl = &z[b..e];
                let ol = &mut out[b..e];
                for ((o, (&ri, &di)), &zi) in ol
                    .iter_mut()
                    .zip(r[b..e].iter().zip(&self.d0[b..e]))
                    .zip(zl)
                {
                    *o = ri - di * zi;
                }
                self.add_couplings::<f32, true>(ir, it, z, ol);
            }
        }
    }

    /// Adds row (ir, iθ)'s coupling terms to `out` (that row's n_φ values): Σ_j G_ij·(x_j − x_i)
    /// for the residual r − K·x (`NEGATED`), Σ_j G_ij·(x_i − x_j) for K·x, j over the φ ring
    /// (periodic) and the θ and r neighbours. Negating a difference is exact, so both are the
    /// same bits as subtracting, or adding, G_ij·(x_i − x_j) in this order.
    fn add_couplings<T, const NEGATED: bool>(&self, ir: usize, it: usize, x: &[T], out: &mut [T])
    where
        T: Copy
            + From<f32>
            + std::ops::Sub<Output = T>
            + std::ops::Mul<Output = T>
            + std::ops::AddAssign,
    {
        let [nr, nt, np] = self.dims;
        let (st, sr) = (np, nt * np);
        let b = (ir * nt + it) * np;
        let e = b + np;
        let xl = &x[b..e];
        let gp = &self.g_p[b..e];
        let d = |xi: T, xj: T| if NEGATED { xj - xi } else { xi - xj };
        for ip in 0..np - 1 {
            out[ip] += T::from(gp[ip]) * d(xl[ip], xl[ip + 1]);
        }
        for ip in 1..np {
            out[ip] += T::from(gp[ip - 1]) * d(xl[ip], xl[ip - 1]);
        }
        out[np - 1] += T::from(gp[np - 1]) * d(xl[np - 1], xl[0]);
        out[0] += T::from(gp[np - 1]) * d(xl[0], xl[np - 1]);
        let mut face = |g: &[f32], xn: &[T]| {
            for (((o, &gi), &xi), &xj) in out.iter_mut().zip(g).zip(xl).zip(xn) {
                *o += T::from(gi) * d(xi, xj);
            }
        };
        if it + 1 < nt {
            face(&self.g_t[b..e], &x[b + st..e + st]);
        }
        if it > 0 {
            face(&self.g_t[b - st..e - st], &x[b - st..e - st]);
        }
        if ir + 1 < nr {
            face(&self.g_r[b..e], &x[b + sr..e + sr]);
        }
        if ir > 0 {
            face(&self.g_r[b - sr..e - sr], &x[b - sr..e - sr]);
        }
    }

    /// y = K·x in double precision from this level's single-precision permeances (the
    /// difference form), returning x·y: the product the fine level's conjugate gradients use.
    pub fn matvec_dot(&self, x: &[f64], y: &mut [f64]) -> f64 {
        let [nr, nt, np] = self.dims;
        let mut acc = 0.0;
        for ir in 0..nr {
            for it in 0..nt {
                let b = (ir * nt + it) * np;
                let e = b + np;
                let xl = &x[b..e];
                let yl = &mut y[b..e];
                for ((o, &di), &xi) in yl.iter_mut().zip(&self.d0[b..e]).zip(xl) {
                    *o = f64::from(di) * xi;
                }
                self.add_couplings::<f64, false>(ir, it, x, yl);
                acc += yl.iter().zip(xl).map(|(a, c)| a * c).sum::<f64>();
            }
        }
        acc
    }

    /// z = M⁻¹·r, the smoother's D-ILU (module doc); `scratch` is any buffer, resized here.
    pub fn precondition(&self, r: &[f32], z: &mut [f32], scratch: &mut Vec<f32>) {
        self.forward_solve(r, z, scratch);
        self.backward_solve(z, scratch);
    }

    /// z = (D + L)⁻¹·r, the forward half of [`Self::precondition`].
    pub fn forward_solve(&self, r: &[f32], z: &mut [f32], scratch: &mut Vec<f32>) {
        let [nr, nt, np] = self.dims;
        let (st, sr) = (np, nt * np);
        scratch.resize(LANES * np, 0.0);
        let s = scratch.as_mut_slice();
        for w in 0..nr + nt - 1 {
            let lo = w.saturating_sub(nt - 1);
            let hi = w.min(nr - 1);
            let mut ir = lo;
            while ir <= hi {
                let m = (hi + 1 - ir).min(LANES);
                let mut bases = [0usize; LANES];
                for q in 0..m {
                    let (a, t) = (ir + q, w - ir - q);
                    let b = (a * nt + t) * np;
                    bases[q] = b;
                    let e = b + np;
                    let sq = &mut s[q * np..(q + 1) * np];
                    let rl = &r[b..e];
                    match (t > 0, a > 0) {
                        (true, true) => {
                            let (gt, zt) = (&self.g_t[b - st..e - st], &z[b - st..e - st]);
                            let (gr, zr) = (&self.g_r[b - sr..e - sr], &z[b - sr..e - sr]);
                            for ip in 0..np {
                                sq[ip] = rl[ip] + gt[ip] * zt[ip] + gr[ip] * zr[ip];
                            }
                        }
                        (true, false) => {
                            sq.copy_from_slice(rl);
                            axpy(sq, &self.g_t[b - st..e - st], &z[b - st..e - st]);
                        }
                        (false, true) => {
                            sq.copy_from_slice(rl);
                            axpy(sq, &self.g_r[b - sr..e - sr], &z[b - sr..e - sr]);
                        }
                        (false, false) => sq.copy_from_slice(rl),
                    }
                }
                let mut rows = split_rows(z, &bases[..m], np);
                lanes!(m, forward, self, &bases, np, s, &mut rows);
                ir += m;
            }
        }
    }

    /// z ← (I + D⁻¹·Lᵀ)⁻¹·z, the backward half of [`Self::precondition`] (so (D + Lᵀ)⁻¹·v is
    /// this of D⁻¹·v).
    pub fn backward_solve(&self, z: &mut [f32], scratch: &mut Vec<f32>) {
        let [nr, nt, np] = self.dims;
        let (st, sr) = (np, nt * np);
        scratch.resize(LANES * np, 0.0);
        let s = scratch.as_mut_slice();
        for w in (0..nr + nt - 1).rev() {
            let lo = w.saturating_sub(nt - 1);
            let hi = w.min(nr - 1);
            let mut ir = lo;
            while ir <= hi {
                let m = (hi + 1 - ir).min(LANES);
                let mut bases = [0usize; LANES];
                for q in 0..m {
                    let (a, t) = (ir + q, w - ir - q);
                    let b = (a * nt + t) * np;
                    bases[q] = b;
                    let e = b + np;
                    let sq = &mut s[q * np..(q + 1) * np];
                    match (t + 1 < nt, a + 1 < nr) {
                        (true, true) => {
                            let (gt, zt) = (&self.g_t[b..e], &z[b + st..e + st]);
                            let (gr, zr) = (&self.g_r[b..e], &z[b + sr..e + sr]);
                            for ip in 0..np {
                                sq[ip] = gt[ip] * zt[ip] + gr[ip] * zr[ip];
                            }
                        }
                        (true, false) => {
                            sq.fill(0.0);
                            axpy(sq, &self.g_t[b..e], &z[b + st..e + st]);
                        }
                        (false, true) => {
                            sq.fill(0.0);
                            axpy(sq, &self.g_r[b..e], &z[b + sr..e + sr]);
                        }
                        (false, false) => sq.fill(0.0),
                    }
                }
                let mut rows = split_rows(z, &bases[..m], np);
                lanes!(m, backward, self, &bases, np, s, &mut rows);
                ir += m;
            }
        }
    }
}

/// x += g·y elementwise.
fn axpy(x: &mut [f32], g: &[f32], y: &[f32]) {
    for ((a, &b), &c) in x.iter_mut().zip(g).zip(y) {
        *a += b * c;
    }
}

/// The rows of `z` starting at `bases` (increasing, `np` long, disjoint), mutably.
fn split_rows<'a>(z: &'a mut [f32], bases: &[usize], np: usize) -> [&'a mut [f32]; LANES] {
    let mut rows: [&mut [f32]; LANES] = Default::default();
    let mut tail = z;
    let mut pos = 0;
    for (q, &b) in bases.iter().enumerate() {
        let (_, t) = tail.split_at_mut(b - pos);
        let (row, t) = t.split_at_mut(np);
        rows[q] = row;
        tail = t;
        pos = b + np;
    }
    rows
}

/// The forward recurrences along φ of `M` rows at once: z ← (D + L_φ)⁻¹·s per row.
fn forward<const M: usize>(
    lv: &Level,
    bases: &[usize; LANES],
    np: usize,
    s: &[f32],
    z: &mut [&mut [f32]; LANES],
) {
    let gp: [&[f32]; M] = std::array::from_fn(|q| &lv.g_p[bases[q]..bases[q] + np]);
    let id: [&[f32]; M] = std::array::from_fn(|q| &lv.inv_d[bases[q]..bases[q] + np]);
    let sl: [&[f32]; M] = std::array::from_fn(|q| &s[q * np..(q + 1) * np]);
    let mut prev = [0f32; M];
    for q in 0..M {
        prev[q] = sl[q][0] * id[q][0];
        z[q][0] = prev[q];
    }
    for ip in 1..np - 1 {
        for q in 0..M {
            prev[q] = (sl[q][ip] + gp[q][ip - 1] * prev[q]) * id[q][ip];
            z[q][ip] = prev[q];
        }
    }
    for q in 0..M {
        z[q][np - 1] =
            (sl[q][np - 1] + gp[q][np - 2] * prev[q] + gp[q][np - 1] * z[q][0]) * id[q][np - 1];
    }
}

/// The backward recurrences along φ of `M` rows at once, in place: z holds y on entry; s holds
/// the upper neighbours' terms.
fn backward<const M: usize>(
    lv: &Level,
    bases: &[usize; LANES],
    np: usize,
    s: &[f32],
    z: &mut [&mut [f32]; LANES],
) {
    let gp: [&[f32]; M] = std::array::from_fn(|q| &lv.g_p[bases[q]..bases[q] + np]);
    let id: [&[f32]; M] = std::array::from_fn(|q| &lv.inv_d[bases[q]..bases[q] + np]);
    let sl: [&[f32]; M] = std::array::from_fn(|q| &s[q * np..(q + 1) * np]);
    let mut next = [0f32; M];
    for q in 0..M {
        next[q] = z[q][np - 1] + sl[q][np - 1] * id[q][np - 1];
        z[q][np - 1] = next[q];
    }
    for ip in (1..np - 1).rev() {
        for q in 0..M {
            next[q] = z[q][ip] + (sl[q][ip] + gp[q][ip] * next[q]) * id[q][ip];
            z[q][ip] = next[q];
        }
    }
    for q in 0..M {
        let last = z[q][np - 1];
        z[q][0] += (sl[q][0] + gp[q][0] * next[q] + gp[q][np - 1] * last) * id[q][0];
    }
}
