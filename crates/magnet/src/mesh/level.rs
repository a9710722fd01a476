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

/// Rows whose recurrences run interleaved.
pub const LANES: usize = 4;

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
                let j = b + (ip + 1) % np;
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
    d0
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
        let (st, sr) = (np, nt * np);
        for ir in 0..nr {
            for it in 0..nt {
                let b = (ir * nt + it) * np;
                let e = b + np;
                let zl = &z[b..e];
                let ol = &mut out[b..e];
                let gp = &self.g_p[b..e];
                for ((o, (&ri, &di)), &zi) in ol
                    .iter_mut()
                    .zip(r[b..e].iter().zip(&self.d0[b..e]))
                    .zip(zl)
                {
                    *o = ri - di * zi;
                }
                for ip in 0..np - 1 {
                    ol[ip] -= gp[ip] * (zl[ip] - zl[ip + 1]);
                }
                for ip in 1..np {
                    ol[ip] -= gp[ip - 1] * (zl[ip] - zl[ip - 1]);
                }
                ol[np - 1] -= gp[np - 1] * (zl[np - 1] - zl[0]);
                ol[0] -= gp[np - 1] * (zl[0] - zl[np - 1]);
                let mut face = |g: &[f32], zn: &[f32]| {
                    for (((o, &gi), &zi), &zj) in ol.iter_mut().zip(g).zip(zl).zip(zn) {
                        *o -= gi * (zi - zj);
                    }
                };
                if it + 1 < nt {
                    face(&self.g_t[b..e], &z[b + st..e + st]);
                }
                if it > 0 {
                    face(&self.g_t[b - st..e - st], &z[b - st..e - st]);
                }
                if ir + 1 < nr {
                    face(&self.g_r[b..e], &z[b + sr..e + sr]);
                }
                if ir > 0 {
                    face(&self.g_r[b - sr..e - sr], &z[b - sr..e - sr]);
                }
            }
        }
    }

    /// z = M⁻¹·r, the smoother's D-ILU (module doc); `scratch` is any buffer, resized here.
    pub fn precondition(&self, r: &[f32], z: &mut [f32], scratch: &mut Vec<f32>) {
        let [nr, nt, np] = self.dims;
        let (st, sr) = (np, nt * np);
        scratch.resize(2 * LANES * np, 0.0);
        let (s, out) = scratch.split_at_mut(LANES * np);
        let waves = nr + nt - 1;
        // forward: (D + L)·y = r
        for w in 0..waves {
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
                    sq.copy_from_slice(&r[b..e]);
                    if t > 0 {
                        for ((x, &g), &zn) in sq
                            .iter_mut()
                            .zip(&self.g_t[b - st..e - st])
                            .zip(&z[b - st..e - st])
                        {
                            *x += g * zn;
                        }
                    }
                    if a > 0 {
                        for ((x, &g), &zn) in sq
                            .iter_mut()
                            .zip(&self.g_r[b - sr..e - sr])
                            .zip(&z[b - sr..e - sr])
                        {
                            *x += g * zn;
                        }
                    }
                }
                match m {
                    4 => forward::<4>(self, &bases, np, s, out),
                    3 => forward::<3>(self, &bases, np, s, out),
                    2 => forward::<2>(self, &bases, np, s, out),
                    _ => forward::<1>(self, &bases, np, s, out),
                }
                for q in 0..m {
                    z[bases[q]..bases[q] + np].copy_from_slice(&out[q * np..(q + 1) * np]);
                }
                ir += m;
            }
        }
        // backward: (I + D⁻¹·Lᵀ)·z = y
        for w in (0..waves).rev() {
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
                    sq.fill(0.0);
                    if t + 1 < nt {
                        for ((x, &g), &zn) in
                            sq.iter_mut().zip(&self.g_t[b..e]).zip(&z[b + st..e + st])
                        {
                            *x += g * zn;
                        }
                    }
                    if a + 1 < nr {
                        for ((x, &g), &zn) in
                            sq.iter_mut().zip(&self.g_r[b..e]).zip(&z[b + sr..e + sr])
                        {
                            *x += g * zn;
                        }
                    }
                    out[q * np..(q + 1) * np].copy_from_slice(&z[b..e]);
                }
                match m {
                    4 => backward::<4>(self, &bases, np, s, out),
                    3 => backward::<3>(self, &bases, np, s, out),
                    2 => backward::<2>(self, &bases, np, s, out),
                    _ => backward::<1>(self, &bases, np, s, out),
                }
                for q in 0..m {
                    z[bases[q]..bases[q] + np].copy_from_slice(&out[q * np..(q + 1) * np]);
                }
                ir += m;
            }
        }
    }
}

/// The forward recurrences along φ of `M` rows at once: out = (D + L_φ)⁻¹·s per row.
fn forward<const M: usize>(
    lv: &Level,
    bases: &[usize; LANES],
    np: usize,
    s: &[f32],
    out: &mut [f32],
) {
    let gp: [&[f32]; M] = std::array::from_fn(|q| &lv.g_p[bases[q]..bases[q] + np]);
    let id: [&[f32]; M] = std::array::from_fn(|q| &lv.inv_d[bases[q]..bases[q] + np]);
    let sl: [&[f32]; M] = std::array::from_fn(|q| &s[q * np..(q + 1) * np]);
    let mut prev = [0f32; M];
    let mut first = [0f32; M];
    for q in 0..M {
        prev[q] = sl[q][0] * id[q][0];
        first[q] = prev[q];
        out[q * np] = prev[q];
    }
    for ip in 1..np - 1 {
        for q in 0..M {
            prev[q] = (sl[q][ip] + gp[q][ip - 1] * prev[q]) * id[q][ip];
            out[q * np + ip] = prev[q];
        }
    }
    for q in 0..M {
        out[q * np + np - 1] =
            (sl[q][np - 1] + gp[q][np - 2] * prev[q] + gp[q][np - 1] * first[q]) * id[q][np - 1];
    }
}

/// The backward recurrences along φ of `M` rows at once: out holds y on entry, z on exit.
fn backward<const M: usize>(
    lv: &Level,
    bases: &[usize; LANES],
    np: usize,
    s: &[f32],
    out: &mut [f32],
) {
    let gp: [&[f32]; M] = std::array::from_fn(|q| &lv.g_p[bases[q]..bases[q] + np]);
    let id: [&[f32]; M] = std::array::from_fn(|q| &lv.inv_d[bases[q]..bases[q] + np]);
    let sl: [&[f32]; M] = std::array::from_fn(|q| &s[q * np..(q + 1) * np]);
    let mut next = [0f32; M];
    for q in 0..M {
        next[q] = out[q * np + np - 1] + sl[q][np - 1] * id[q][np - 1];
        out[q * np + np - 1] = next[q];
    }
    for ip in (1..np - 1).rev() {
        for q in 0..M {
            next[q] = out[q * np + ip] + (sl[q][ip] + gp[q][ip] * next[q]) * id[q][ip];
            out[q * np + ip] = next[q];
        }
    }
    for q in 0..M {
        let last = out[q * np + np - 1];
        out[q * np] += (sl[q][0] + gp[q][0] * next[q] + gp[q][np - 1] * last) * id[q][0];
    }
}
