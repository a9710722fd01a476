//! The grid's symmetric 7-point matrix ([`Stencil`]): its product, and the pivots and
//! triangular solves of the MIC(0) preconditioner that [`super::pcg`] uses (module doc there).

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
