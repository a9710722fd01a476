//! Geometric multigrid preconditioner of the grid's 7-point matrix (docs/models.md, "Solver").
//!
//! Levels: the cells of the fine level are aggregated in pairs along the two directions of
//! (r, θ, φ) of the largest total permeance ([`FINE_COARSENED_DIRECTIONS`]), those of every
//! coarser level along all three (an odd count leaves one aggregate of three; a direction of
//! fewer than four cells is not coarsened; φ stays periodic), until at most [`COARSEST_CELLS`]
//! cells remain. On the fine grid the radial permeances of the thin gap and edge layers and the
//! azimuthal ones near the axis dominate, and the weakest direction is left fine there, because
//! the smoother does not smooth the error along a weak coupling (on the medium mesh, three
//! directions on the fine level and two below took 26–37 iterations to the relative residual
//! 10⁻⁴, two on the fine level and three below it 17–18). Prolongation P is piecewise constant on the
//! aggregates and the coarse matrix is Galerkin's K_c = Pᵀ·K·P, which for piecewise-constant P
//! is again a 7-point stencil: the permeance between two aggregates is the sum of the fine
//! permeances across their interface, and the diagonal the sum of the fine diagonals less twice
//! the permeances inside the aggregate. So the coarse levels see the steel–air contrast as the
//! fine one does (no geometric interpolation across a material jump, the usual failure of
//! geometric multigrid with jumping coefficients).
//!
//! One application z = B·r: on each level but the coarsest, pre-smoothing z = M⁻¹·r with the
//! plain D-ILU M of the level's matrix ([`super::level`]; with the lumped fill of MIC the
//! smoother over-corrects some modes and the cycle loses positive definiteness), restriction of
//! the residual r_c = Pᵀ·(r − K·z), the coarse correction z += P·x_c, and the same smoothing
//! again (z += M⁻¹·(r − K·z)). On the coarsest level x_c is exact (dense Cholesky, double
//! precision); on the others it is the K-cycle (Notay and Vassilevski): two steps of flexible
//! conjugate gradients on K_c·x_c = r_c, each preconditioned by this cycle one level down, the
//! second skipped when the first has cut the residual by [`KCYCLE_TOLERANCE`]. With two
//! directions coarsened on every level, a V-cycle (one application of the coarse cycle instead
//! of the two CG steps) took 34–35 iterations, the K-cycle 17–22, the K-cycle on the first coarse
//! level only 33–52, on every other level 28–57. Everything above
//! the coarsest level is in single precision ([`super::level`]: the residual in the difference
//! form, which keeps its digits on a smooth z); the conjugate gradients of [`super::pcg`] are in
//! double precision and take the cycle as a flexible preconditioner. Everything is sequential:
//! the bytes do not depend on the thread count.

use super::level::{boundary_part, dilu_pivots, Level};
use super::stencil::Stencil;

/// Levels stop when a level has at most this many cells (solved by a dense Cholesky
/// factorisation).
pub const COARSEST_CELLS: usize = 200;
/// Directions coarsened from the fine level to the first coarse one: the two of the largest
/// total permeance (the third, the weakest coupled, is left: the smoother does not smooth the
/// error along a weak coupling); from there on all three are.
pub const FINE_COARSENED_DIRECTIONS: usize = 2;
/// The K-cycle's second step is skipped when its first has cut the residual by this factor.
pub const KCYCLE_TOLERANCE: f64 = 0.5;

/// Aggregation of one direction: fine index → coarse index.
fn aggregate(n: usize) -> (Vec<usize>, usize) {
    if n < 4 {
        return ((0..n).collect(), n);
    }
    let nc = n / 2;
    ((0..n).map(|i| (i / 2).min(nc - 1)).collect(), nc)
}

/// y = K·x, row by row along φ (the same product as [`Stencil::matvec`], in a loop order the
/// compiler vectorises).
pub fn matvec(k: &Stencil, x: &[f64], y: &mut [f64]) {
    for_each_row_product(k, x, y, |_, _| {});
}

/// y = K·x (as [`matvec`]), returning x·y.
pub fn matvec_dot(k: &Stencil, x: &[f64], y: &mut [f64]) -> f64 {
    let mut acc = 0.0;
    for_each_row_product(k, x, y, |yl, xl| {
        for ip in 0..yl.len() {
            acc += yl[ip] * xl[ip];
        }
    });
    acc
}

/// The rows of y = K·x along φ, each handed to `done(y row, x row)` once computed.
#[inline(always)]
fn for_each_row_product(
    k: &Stencil,
    x: &[f64],
    y: &mut [f64],
    mut done: impl FnMut(&[f64], &[f64]),
) {
    let [nr, nt, np] = k.dims;
    let (st, sr) = (np, nt * np);
    for ir in 0..nr {
        for it in 0..nt {
            let b = (ir * nt + it) * np;
            let e = b + np;
            let yl = &mut y[b..e];
            let xl = &x[b..e];
            let dl = &k.diag[b..e];
            let gp = &k.g_p[b..e];
            for ip in 0..np {
                yl[ip] = dl[ip] * xl[ip];
            }
            for ip in 0..np - 1 {
                yl[ip] -= gp[ip] * xl[ip + 1];
                yl[ip + 1] -= gp[ip] * xl[ip];
            }
            yl[np - 1] -= gp[np - 1] * xl[0];
            yl[0] -= gp[np - 1] * xl[np - 1];
            let mut add = |g: &[f64], xn: &[f64]| {
                for ip in 0..np {
                    yl[ip] -= g[ip] * xn[ip];
                }
            };
            if it + 1 < nt {
                add(&k.g_t[b..e], &x[b + st..e + st]);
            }
            if it > 0 {
                add(&k.g_t[b - st..e - st], &x[b - st..e - st]);
            }
            if ir + 1 < nr {
                add(&k.g_r[b..e], &x[b + sr..e + sr]);
            }
            if ir > 0 {
                add(&k.g_r[b - sr..e - sr], &x[b - sr..e - sr]);
            }
            done(yl, xl);
        }
    }
}

/// z = M⁻¹·r for the incomplete factorisation M = (D + L)·D⁻¹·(D + Lᵀ) with the inverse
/// pivots `inv_d` (the same operator as [`Stencil::precondition`]; the terms from the θ and r
/// neighbours, already known, are gathered per φ row before the recurrence along it).
pub fn precondition(k: &Stencil, inv_d: &[f64], r: &[f64], z: &mut [f64]) {
    let [nr, nt, np] = k.dims;
    let (st, sr) = (np, nt * np);
    let mut s = vec![0.0; np];
    for ir in 0..nr {
        for it in 0..nt {
            let b = (ir * nt + it) * np;
            let e = b + np;
            s.copy_from_slice(&r[b..e]);
            if it > 0 {
                let (g, zn) = (&k.g_t[b - st..e - st], &z[b - st..e - st]);
                for ip in 0..np {
                    s[ip] += g[ip] * zn[ip];
                }
            }
            if ir > 0 {
                let (g, zn) = (&k.g_r[b - sr..e - sr], &z[b - sr..e - sr]);
                for ip in 0..np {
                    s[ip] += g[ip] * zn[ip];
                }
            }
            let gp = &k.g_p[b..e];
            let id = &inv_d[b..e];
            let zl = &mut z[b..e];
            let mut prev = s[0] * id[0];
            zl[0] = prev;
            for ip in 1..np - 1 {
                prev = (s[ip] + gp[ip - 1] * prev) * id[ip];
                zl[ip] = prev;
            }
            zl[np - 1] = (s[np - 1] + gp[np - 2] * prev + gp[np - 1] * zl[0]) * id[np - 1];
        }
    }
    for ir in (0..nr).rev() {
        for it in (0..nt).rev() {
            let b = (ir * nt + it) * np;
            let e = b + np;
            s.fill(0.0);
            if it + 1 < nt {
                let (g, zn) = (&k.g_t[b..e], &z[b + st..e + st]);
                for ip in 0..np {
                    s[ip] += g[ip] * zn[ip];
                }
            }
            if ir + 1 < nr {
                let (g, zn) = (&k.g_r[b..e], &z[b + sr..e + sr]);
                for ip in 0..np {
                    s[ip] += g[ip] * zn[ip];
                }
            }
            let gp = &k.g_p[b..e];
            let id = &inv_d[b..e];
            let zl = &mut z[b..e];
            let mut next = zl[np - 1] + s[np - 1] * id[np - 1];
            zl[np - 1] = next;
            for ip in (1..np - 1).rev() {
                next = zl[ip] + (s[ip] + gp[ip] * next) * id[ip];
                zl[ip] = next;
            }
            zl[0] += (s[0] + gp[0] * next + gp[np - 1] * zl[np - 1]) * id[0];
        }
    }
}

/// The buffers of one level's V-cycle.
#[derive(Debug, Clone, Default)]
struct Buffers {
    r: Vec<f32>,
    z: Vec<f32>,
    res: Vec<f32>,
    dz: Vec<f32>,
    kb: Vec<f32>,
    v1: Vec<f32>,
    w1: Vec<f32>,
}

/// The aggregation of one level onto the next, by rows along φ: fine row (r, θ) → coarse row,
/// and along φ in pairs (the last aggregate of an odd count three cells) or not at all.
#[derive(Debug, Clone)]
struct Transfer {
    /// Coarse row of every fine row.
    rows: Vec<usize>,
    /// Cells along φ, fine and coarse.
    np: usize,
    npc: usize,
}

impl Transfer {
    fn new(fine: [usize; 3], coarse: [usize; 3], map: &[usize]) -> Self {
        let (np, npc) = (fine[2], coarse[2]);
        let rows = (0..fine[0] * fine[1]).map(|q| map[q * np] / npc).collect();
        Self { rows, np, npc }
    }

    /// rc = Pᵀ·r.
    fn restrict(&self, r: &[f32], rc: &mut [f32]) {
        rc.fill(0.0);
        let (np, npc) = (self.np, self.npc);
        for (q, &c) in self.rows.iter().enumerate() {
            let f = &r[q * np..(q + 1) * np];
            let t = &mut rc[c * npc..(c + 1) * npc];
            if np == npc {
                for (a, &b) in t.iter_mut().zip(f) {
                    *a += b;
                }
            } else {
                for (a, pair) in t.iter_mut().zip(f.chunks_exact(2)) {
                    *a += pair[0] + pair[1];
                }
                if np % 2 == 1 {
                    t[npc - 1] += f[np - 1];
                }
            }
        }
    }

    /// z += P·zc.
    fn prolong(&self, zc: &[f32], z: &mut [f32]) {
        let (np, npc) = (self.np, self.npc);
        for (q, &c) in self.rows.iter().enumerate() {
            let f = &mut z[q * np..(q + 1) * np];
            let t = &zc[c * npc..(c + 1) * npc];
            if np == npc {
                for (a, &b) in f.iter_mut().zip(t) {
                    *a += b;
                }
            } else {
                for (pair, &b) in f.chunks_exact_mut(2).zip(t) {
                    pair[0] += b;
                    pair[1] += b;
                }
                if np % 2 == 1 {
                    f[np - 1] += t[npc - 1];
                }
            }
        }
    }
}

/// The multigrid hierarchy of one matrix: the levels above the coarsest in single precision
/// ([`Level`]), the coarsest as a dense Cholesky factor in double precision.
#[derive(Debug, Clone)]
pub struct Multigrid {
    levels: Vec<Level>,
    /// The map of each level but the coarsest to the next.
    to_coarse: Vec<Transfer>,
    /// Cholesky factor of the coarsest matrix (dense, lower, row-major).
    coarsest: Vec<f64>,
    coarsest_cells: usize,
    buffers: Vec<Buffers>,
    scratch: Vec<f32>,
    coarse_rhs: Vec<f64>,
}

/// Galerkin coarse stencil of `k` under the tensor aggregation (module doc), and the map.
fn coarsen(k: &Stencil, dirs: usize) -> (Stencil, Vec<usize>) {
    let [nr, nt, np] = k.dims;
    // coarsen along the directions of the strongest total coupling (module doc)
    let sums = [
        k.g_r.iter().sum::<f64>(),
        k.g_t.iter().sum::<f64>(),
        k.g_p.iter().sum::<f64>(),
    ];
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| sums[b].total_cmp(&sums[a]));
    let on = |d: usize| order[..dirs].contains(&d) && k.dims[d] >= 4;
    let keep = |n: usize| -> (Vec<usize>, usize) { ((0..n).collect(), n) };
    let (mr, cr) = if on(0) { aggregate(nr) } else { keep(nr) };
    let (mt, ct) = if on(1) { aggregate(nt) } else { keep(nt) };
    let (mp, cp) = if on(2) { aggregate(np) } else { keep(np) };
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
                let jp = if ip + 1 == np { 0 } else { ip + 1 };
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

/// Dense Cholesky factor L (K = L·Lᵀ, row-major lower) of a small stencil.
fn dense_cholesky(k: &Stencil) -> Vec<f64> {
    let n = k.diag.len();
    let mut a = vec![0.0; n * n];
    let mut col = vec![0.0; n];
    let mut e = vec![0.0; n];
    for j in 0..n {
        e[j] = 1.0;
        k.matvec(&e, &mut col);
        e[j] = 0.0;
        for i in 0..n {
            a[i * n + j] = col[i];
        }
    }
    for j in 0..n {
        let mut d = a[j * n + j];
        for p in 0..j {
            d -= a[j * n + p] * a[j * n + p];
        }
        let d = d.max(1e-300).sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut v = a[i * n + j];
            for p in 0..j {
                v -= a[i * n + p] * a[j * n + p];
            }
            a[i * n + j] = v / d;
        }
    }
    a
}

impl Multigrid {
    /// The hierarchy of `k` (module doc).
    pub fn new(k: &Stencil) -> Self {
        let mut levels = Vec::new();
        let mut to_coarse = Vec::new();
        let mut buffers = Vec::new();
        let mut d0 = boundary_part(k);
        let mut owned: Option<Stencil> = None;
        loop {
            let cur = owned.as_ref().unwrap_or(k);
            let n = cur.diag.len();
            if n <= COARSEST_CELLS || cur.dims.iter().all(|&d| d < 4) {
                let coarsest = dense_cholesky(cur);
                buffers.push(Buffers {
                    r: vec![0.0; n],
                    z: vec![0.0; n],
                    ..Buffers::default()
                });
                return Self {
                    levels,
                    to_coarse,
                    coarsest,
                    coarsest_cells: n,
                    buffers,
                    scratch: Vec::new(),
                    coarse_rhs: vec![0.0; n],
                };
            }
            let pivots = dilu_pivots(cur);
            levels.push(Level::new(cur, &d0, &pivots));
            let dirs = if levels.len() == 1 {
                FINE_COARSENED_DIRECTIONS
            } else {
                3
            };
            let (next, map) = coarsen(cur, dirs);
            let mut d0c = vec![0.0; next.diag.len()];
            for (i, &c) in map.iter().enumerate() {
                d0c[c] += d0[i];
            }
            d0 = d0c;
            to_coarse.push(Transfer::new(cur.dims, next.dims, &map));
            buffers.push(Buffers {
                r: vec![0.0; n],
                z: vec![0.0; n],
                res: vec![0.0; n],
                dz: vec![0.0; n],
                kb: vec![0.0; n],
                v1: vec![0.0; n],
                w1: vec![0.0; n],
            });
            owned = Some(next);
        }
    }

    /// Number of levels (the fine one included).
    pub fn levels(&self) -> usize {
        self.levels.len() + 1
    }

    /// z = B·r, one cycle (module doc), in single precision on r scaled to max |r_i| = 1.
    pub fn apply(&mut self, r: &[f64], z: &mut [f64]) {
        let scale = r.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        self.apply_scaled(r, scale, z, &[]);
    }

    /// z/scale = B·(r/scale) in single precision, `scale` = max |r_i|, left in
    /// [`Self::fine_z`]; `false` (nothing done) when the hierarchy is the coarsest level alone.
    pub fn apply_single(&mut self, r: &[f64], scale: f64) -> bool {
        if self.levels.is_empty() || !(scale > 0.0 && scale.is_finite()) {
            return false;
        }
        let inv = 1.0 / scale;
        for (a, &b) in self.buffers[0].r.iter_mut().zip(r) {
            *a = (b * inv) as f32;
        }
        self.cycle();
        true
    }

    /// y = K̃·x, returning x·y: K̃ the fine matrix with its permeances rounded to the single
    /// precision of the cycle's fine level when there is one ([`Level::matvec_dot`], products
    /// and sums in double precision), else K itself. The conjugate gradients solve K̃·ψ = b:
    /// permeances within 6·10⁻⁸ of K's (relative), which moves the torques by 4·10⁻⁹ of the peak
    /// (medium mesh, against MIC(0) on K, both at the relative residual 10⁻⁹).
    pub fn fine_matvec_dot(&self, k: &Stencil, x: &[f64], y: &mut [f64]) -> f64 {
        match self.levels.first() {
            Some(lv) => lv.matvec_dot(x, y),
            None => matvec_dot(k, x, y),
        }
    }

    /// The fine level's z of the last [`Self::apply_single`].
    pub fn fine_z(&self) -> &[f32] {
        &self.buffers[0].z
    }

    /// [`Self::apply`] with `scale` = max |r_i| given, returning z·q (0 if `q` is empty).
    pub fn apply_scaled(&mut self, r: &[f64], scale: f64, z: &mut [f64], q: &[f64]) -> f64 {
        if !(scale > 0.0 && scale.is_finite()) {
            z.fill(if scale == 0.0 { 0.0 } else { f64::NAN });
            return if scale == 0.0 { 0.0 } else { f64::NAN };
        }
        if self.levels.is_empty() {
            // the coarsest level alone: solved exactly, in double precision
            self.coarse_rhs.copy_from_slice(r);
            self.solve_coarsest();
            z.copy_from_slice(&self.coarse_rhs);
            return z.iter().zip(q).map(|(a, b)| a * b).sum();
        }
        let inv = 1.0 / scale;
        for (a, &b) in self.buffers[0].r.iter_mut().zip(r) {
            *a = (b * inv) as f32;
        }
        self.cycle();
        let mut zq = 0.0;
        if q.is_empty() {
            for (a, &b) in z.iter_mut().zip(&self.buffers[0].z) {
                *a = f64::from(b) * scale;
            }
        } else {
            for ((a, &b), &c) in z.iter_mut().zip(&self.buffers[0].z).zip(q) {
                *a = f64::from(b) * scale;
                zq += *a * c;
            }
        }
        zq
    }

    /// coarse_rhs ← (L·Lᵀ)⁻¹·coarse_rhs on the coarsest level.
    fn solve_coarsest(&mut self) {
        let n = self.coarsest_cells;
        let a = &self.coarsest;
        let y = &mut self.coarse_rhs;
        for i in 0..n {
            let mut v = y[i];
            for p in 0..i {
                v -= a[i * n + p] * y[p];
            }
            y[i] = v / a[i * n + i];
        }
        for i in (0..n).rev() {
            let mut v = y[i];
            for p in i + 1..n {
                v -= a[p * n + i] * y[p];
            }
            y[i] = v / a[i * n + i];
        }
    }

    fn cycle(&mut self) {
        self.vcycle(0);
    }

    /// buffers[l].z = B_l·buffers[l].r: smoothing on level l, the coarse correction from
    /// [`Self::coarse_solve`] of level l + 1.
    fn vcycle(&mut self, l: usize) {
        {
            let (here, below) = self.buffers.split_at_mut(l + 1);
            let bu = &mut here[l];
            let lv = &self.levels[l];
            lv.precondition(&bu.r, &mut bu.z, &mut self.scratch);
            lv.residual(&bu.z, &bu.r, &mut bu.res);
            self.to_coarse[l].restrict(&bu.res, &mut below[0].r);
        }
        self.coarse_solve(l + 1);
        let (here, below) = self.buffers.split_at_mut(l + 1);
        let bu = &mut here[l];
        self.to_coarse[l].prolong(&below[0].z, &mut bu.z);
        let lv = &self.levels[l];
        lv.residual(&bu.z, &bu.r, &mut bu.res);
        lv.precondition(&bu.res, &mut bu.dz, &mut self.scratch);
        for (zi, &d) in bu.z.iter_mut().zip(&bu.dz) {
            *zi += d;
        }
    }

    /// buffers[l].z ≈ K_l⁻¹·buffers[l].r: exact on the coarsest level, else two steps of
    /// flexible CG preconditioned by [`Self::vcycle`] (the K-cycle), or one V-cycle.
    fn coarse_solve(&mut self, l: usize) {
        let nl = self.levels.len();
        if l == nl {
            for (y, &x) in self.coarse_rhs.iter_mut().zip(&self.buffers[nl].r) {
                *y = f64::from(x);
            }
            self.solve_coarsest();
            for (zi, &yi) in self.buffers[nl].z.iter_mut().zip(&self.coarse_rhs) {
                *zi = yi as f32;
            }
            return;
        }
        let dot = |a: &[f32], b: &[f32]| {
            a.iter()
                .zip(b)
                .map(|(&x, &y)| f64::from(x) * f64::from(y))
                .sum::<f64>()
        };
        let mut kb = std::mem::take(&mut self.buffers[l].kb);
        let mut v1 = std::mem::take(&mut self.buffers[l].v1);
        let mut w1 = std::mem::take(&mut self.buffers[l].w1);
        kb.copy_from_slice(&self.buffers[l].r);
        self.vcycle(l);
        v1.copy_from_slice(&self.buffers[l].z);
        let lv = &self.levels[l];
        // w1 = −K·v1 (the residual of v1 for a zero right-hand side)
        self.buffers[l].dz.fill(0.0);
        lv.residual(&v1, &self.buffers[l].dz, &mut w1);
        let rho1 = dot(&v1, &kb);
        let alpha1 = -dot(&v1, &w1);
        let put_back = |bu: &mut Buffers, kb, v1, w1| {
            bu.kb = kb;
            bu.v1 = v1;
            bu.w1 = w1;
        };
        if alpha1.is_nan() || alpha1 <= 0.0 {
            put_back(&mut self.buffers[l], kb, v1, w1);
            return;
        }
        let c1 = rho1 / alpha1;
        // r2 = b − c1·K·v1
        let bu = &mut self.buffers[l];
        for ((r, &b), &w) in bu.r.iter_mut().zip(&kb).zip(&w1) {
            *r = b + (c1 as f32) * w;
        }
        let bn = dot(&kb, &kb);
        let rn = dot(&bu.r, &bu.r);
        if rn <= KCYCLE_TOLERANCE * KCYCLE_TOLERANCE * bn {
            for (z, &v) in bu.z.iter_mut().zip(&v1) {
                *z = (c1 as f32) * v;
            }
            put_back(bu, kb, v1, w1);
            return;
        }
        self.vcycle(l);
        let lv = &self.levels[l];
        let bu = &mut self.buffers[l];
        // w2 = −K·v2 in res
        bu.dz.fill(0.0);
        lv.residual(&bu.z, &bu.dz, &mut bu.res);
        let gamma = -dot(&bu.z, &w1);
        let beta = -dot(&bu.z, &bu.res);
        let rho2 = dot(&bu.z, &bu.r);
        let alpha2 = beta - gamma * gamma / alpha1;
        if alpha2 > 0.0 {
            let a = (c1 - gamma * rho2 / (alpha1 * alpha2)) as f32;
            let b = (rho2 / alpha2) as f32;
            for (z, &v) in bu.z.iter_mut().zip(&v1) {
                *z = a * v + b * *z;
            }
        } else {
            for (z, &v) in bu.z.iter_mut().zip(&v1) {
                *z = (c1 as f32) * v;
            }
        }
        put_back(bu, kb, v1, w1);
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
    fn vectorised_kernels_equal_the_stencil_s_own() {
        // the row-wise product and factorisation against the cell-by-cell ones of pcg.rs, on
        // a periodic direction of 2 cells as well as a long one
        for dims in [[5, 4, 9], [3, 5, 2]] {
            let k = stencil(dims);
            let n = k.diag.len();
            let x: Vec<f64> = (0..n).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
            let (mut y0, mut y1) = (vec![0.0; n], vec![0.0; n]);
            k.matvec(&x, &mut y0);
            matvec(&k, &x, &mut y1);
            let d = k.pivots_with(0.3);
            let inv: Vec<f64> = d.iter().map(|v| 1.0 / v).collect();
            let (mut z0, mut z1) = (vec![0.0; n], vec![0.0; n]);
            k.precondition(&d, &x, &mut z0);
            precondition(&k, &inv, &x, &mut z1);
            for (a, b) in y0.iter().zip(&y1).chain(z0.iter().zip(&z1)) {
                assert!(
                    (a - b).abs() <= 1e-12 * (1.0 + a.abs()),
                    "{dims:?}: {a} vs {b}"
                );
            }
        }
    }

    #[test]
    fn single_precision_level_equals_the_double_kernels() {
        // the difference-form residual and product, and the wavefront D-ILU solve, against the
        // double-precision kernels, to single precision (on a smooth z as well, where the
        // residual is a small difference of large terms)
        for dims in [[5, 4, 9], [3, 5, 2], [12, 11, 16]] {
            let k = stencil(dims);
            let n = k.diag.len();
            let d0 = boundary_part(&k);
            let piv = dilu_pivots(&k);
            let lv = Level::new(&k, &d0, &piv);
            let inv: Vec<f64> = piv.iter().map(|v| 1.0 / v).collect();
            let rough: Vec<f64> = (0..n).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
            let smooth: Vec<f64> = (0..n).map(|i| 100.0 + 1e-3 * rough[i]).collect();
            for x in [&rough, &smooth] {
                let mut kx = vec![0.0; n];
                k.matvec(x, &mut kx);
                let scale = kx.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                // the single-precision residual of the single-precision x
                let xs: Vec<f32> = x.iter().map(|&v| v as f32).collect();
                let xr: Vec<f64> = xs.iter().map(|&v| f64::from(v)).collect();
                let mut kxr = vec![0.0; n];
                k.matvec(&xr, &mut kxr);
                let scale_r = kxr.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let zero = vec![0f32; n];
                let mut res = vec![0f32; n];
                lv.residual(&xs, &zero, &mut res);
                let mut y = vec![0.0; n];
                let dot = lv.matvec_dot(x, &mut y);
                let mut dot_ref = 0.0;
                for i in 0..n {
                    dot_ref += kx[i] * x[i];
                    assert!(
                        (f64::from(-res[i]) - kxr[i]).abs() < 1e-4 * scale_r,
                        "{dims:?}: {} vs {}",
                        -res[i],
                        kxr[i]
                    );
                    assert!((y[i] - kx[i]).abs() < 1e-5 * scale, "{dims:?}");
                }
                assert!(
                    (dot - dot_ref).abs() < 1e-5 * dot_ref.abs(),
                    "{dot} vs {dot_ref}"
                );
            }
            let mut z0 = vec![0.0; n];
            precondition(&k, &inv, &rough, &mut z0);
            let rs: Vec<f32> = rough.iter().map(|&v| v as f32).collect();
            let mut z1 = vec![0f32; n];
            let mut scratch = Vec::new();
            lv.precondition(&rs, &mut z1, &mut scratch);
            let scale = z0.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (a, b) in z0.iter().zip(&z1) {
                assert!(
                    (a - f64::from(*b)).abs() < 1e-5 * scale,
                    "{dims:?}: {a} vs {b}"
                );
            }
        }
    }

    #[test]
    fn row_wise_pivots_equal_the_stencil_s_own() {
        for dims in [[5, 4, 9], [3, 5, 2]] {
            let k = stencil(dims);
            let a = k.pivots_with(0.0);
            let b = dilu_pivots(&k);
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() <= 1e-12 * x.abs(), "{dims:?}: {x} vs {y}");
            }
        }
    }

    #[test]
    fn coarsest_level_is_solved_exactly() {
        // a matrix small enough to be the coarsest level: one cycle is K⁻¹
        let k = stencil([4, 5, 6]);
        let n = k.diag.len();
        assert!(n <= COARSEST_CELLS);
        let mut mg = Multigrid::new(&k);
        assert_eq!(mg.levels(), 1);
        let b: Vec<f64> = (0..n).map(|i| ((i * 13) % 7) as f64 - 3.0).collect();
        let mut x = vec![0.0; n];
        mg.apply(&b, &mut x);
        let mut kx = vec![0.0; n];
        k.matvec(&x, &mut kx);
        let bn = b.iter().map(|v| v * v).sum::<f64>().sqrt();
        let rn = kx
            .iter()
            .zip(&b)
            .map(|(a, c)| (a - c).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(rn < 1e-10 * bn, "{rn} vs {bn}");
    }

    #[test]
    fn coarse_matrix_is_galerkin() {
        let k = stencil([9, 7, 10]);
        let (c, map) = coarsen(&k, FINE_COARSENED_DIRECTIONS);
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
                assert!(
                    (a - b).abs() <= 1e-12 * k.diag[0].max(1.0) * 1e3,
                    "{a} vs {b}"
                );
            }
        }
    }

    #[test]
    fn multigrid_cg_solves_the_same_system_in_fewer_iterations() {
        let k = stencil([24, 20, 40]);
        let n = k.diag.len();
        let b: Vec<f64> = (0..n).map(|i| ((i * 31) % 17) as f64 - 8.0).collect();
        let mic = super::super::pcg::solve(&k, &b, 1e-10, 5000);
        let mut mg = Multigrid::new(&k);
        assert!(mg.levels() >= 3, "{}", mg.levels());
        let sol = super::super::pcg::solve_multigrid(&k, &mut mg, &b, None, 1e-10, 5000);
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
