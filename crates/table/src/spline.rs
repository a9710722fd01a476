//! Cubic interpolating splines as linear maps from node values to second derivatives.
//!
//! On a segment [x_k, x_k+1] of width h, with A = (x_k+1 − x)/h, B = 1 − A,
//! S(x) = A·y_k + B·y_k+1 + (A³ − A)·h²/6·M_k + (B³ − B)·h²/6·M_k+1,
//! the second derivatives M solving the continuity of S′ at every interior node (the classic
//! tridiagonal system): **natural** (M = 0 at both ends) or **periodic** (the last segment joins
//! x_n−1 to x_0 + period). Both are linear in the node values, M = K·y, so K is computed once per
//! node set and shared by every slice of a tensor grid.
//!
//! Error of the periodic spline for a smooth f: |f − S| ≤ (5/384)·h⁴·max|f⁗| (Hall & Meyer 1976);
//! the natural spline has the same order away from its ends and O(h²) within a segment of them.

/// The position of a query in a spline: segment ends and the four cubic weights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Left node index.
    pub k0: usize,
    /// Right node index (0 for the closing segment of a periodic spline).
    pub k1: usize,
    /// Weight of y_k0.
    pub a: f64,
    /// Weight of y_k1.
    pub b: f64,
    /// Weight of M_k0.
    pub c: f64,
    /// Weight of M_k1.
    pub d: f64,
    /// Segment width h.
    pub h: f64,
}

impl Segment {
    /// S(x) from node values `y` and second derivatives `m`.
    pub fn value(&self, y: &[f64], m: &[f64]) -> f64 {
        self.a * y[self.k0] + self.b * y[self.k1] + self.c * m[self.k0] + self.d * m[self.k1]
    }

    /// ∫ S from x_k0 to x, from node values `y` and second derivatives `m`.
    pub fn partial_integral(&self, y: &[f64], m: &[f64]) -> f64 {
        let (a, b, h) = (self.a, self.b, self.h);
        let ia = h * (1.0 - a * a) / 2.0;
        let ib = h * b * b / 2.0;
        let ic = h * h * h / 6.0 * ((1.0 - a.powi(4)) / 4.0 - (1.0 - a * a) / 2.0);
        let id = h * h * h / 6.0 * (b.powi(4) / 4.0 - b * b / 2.0);
        ia * y[self.k0] + ib * y[self.k1] + ic * m[self.k0] + id * m[self.k1]
    }
}

/// Most nodes of a spline whose value → second-derivative map K is stored dense (n² values):
/// up to it every query reads rows of K; above it (long twist axes of fine tables) K is never
/// formed and the second derivatives come from an O(n) tridiagonal solve.
pub const DENSE_MAX_NODES: usize = 128;

/// A cubic spline's node set and its value → second-derivative map K.
///
/// The continuity equations are A·M = R·y with A symmetric tridiagonal (cyclic for a periodic
/// spline: corner entries h_n−1/6), strictly diagonally dominant, and R tridiagonal (cyclic).
/// K = A⁻¹·R is stored dense for n ≤ [`DENSE_MAX_NODES`]; above, [`Spline::second_derivatives`]
/// solves A·M = R·y by the Thomas algorithm (with a Sherman–Morrison correction for the corners of
/// the periodic system), O(n) time and memory, and [`Spline::weights`] uses A's symmetry:
/// row k of K is (A⁻¹·e_k)ᵀ·R.
#[derive(Debug, Clone, PartialEq)]
pub struct Spline {
    x: Vec<f64>,
    period: Option<f64>,
    /// Row-major n×n: M = K·y (empty above [`DENSE_MAX_NODES`]).
    k: Vec<f64>,
    /// The tridiagonal systems (used above [`DENSE_MAX_NODES`]).
    tri: Tridiagonal,
}

/// The equations A·M = R·y of a spline (module doc) in band form: the unknowns are all n
/// second derivatives, with M_0 = M_n−1 = 0 for a natural spline as rows of the identity.
#[derive(Debug, Clone, PartialEq, Default)]
struct Tridiagonal {
    /// A's diagonal.
    diag: Vec<f64>,
    /// A(i, i+1) = A(i+1, i) (index n−1: the corner A(n−1, 0) of a periodic spline, else 0).
    off: Vec<f64>,
    /// R's rows: (weight of y_i−1, of y_i, of y_i+1), indices cyclic for a periodic spline.
    r: Vec<[f64; 3]>,
    periodic: bool,
}

impl Tridiagonal {
    fn natural(x: &[f64]) -> Self {
        let n = x.len();
        let mut t = Self {
            diag: vec![1.0; n],
            off: vec![0.0; n],
            r: vec![[0.0; 3]; n],
            periodic: false,
        };
        for i in 1..n.saturating_sub(1) {
            let (h0, h1) = (x[i] - x[i - 1], x[i + 1] - x[i]);
            t.diag[i] = (h0 + h1) / 3.0;
            if i >= 2 {
                t.off[i - 1] = h0 / 6.0;
            }
            if i + 2 < n {
                t.off[i] = h1 / 6.0;
            }
            t.r[i] = [1.0 / h0, -(1.0 / h0 + 1.0 / h1), 1.0 / h1];
        }
        t
    }

    fn periodic(x: &[f64], period: f64) -> Self {
        let n = x.len();
        let gap = |i: usize| {
            if i + 1 < n {
                x[i + 1] - x[i]
            } else {
                x[0] + period - x[n - 1]
            }
        };
        let mut t = Self {
            diag: vec![0.0; n],
            off: vec![0.0; n],
            r: vec![[0.0; 3]; n],
            periodic: true,
        };
        for i in 0..n {
            let (h0, h1) = (gap((i + n - 1) % n), gap(i));
            t.diag[i] = (h0 + h1) / 3.0;
            t.off[i] = h1 / 6.0;
            t.r[i] = [1.0 / h0, -(1.0 / h0 + 1.0 / h1), 1.0 / h1];
        }
        t
    }

    /// R·y.
    fn rhs(&self, y: &[f64]) -> Vec<f64> {
        let n = y.len();
        (0..n)
            .map(|i| {
                let [a, b, c] = self.r[i];
                if a == 0.0 && b == 0.0 && c == 0.0 {
                    return 0.0;
                }
                a * y[(i + n - 1) % n] + b * y[i] + c * y[(i + 1) % n]
            })
            .collect()
    }

    /// Solves the band part (A without its corners) in place: Thomas algorithm, stable for a
    /// diagonally dominant A.
    fn thomas(&self, d: &mut [f64], diag0: f64, diag_last: f64) {
        let n = d.len();
        let diag = |i: usize| match i {
            0 => diag0,
            i if i == n - 1 => diag_last,
            i => self.diag[i],
        };
        let mut c = vec![0.0; n];
        let mut beta = diag(0);
        d[0] /= beta;
        for i in 1..n {
            c[i - 1] = self.off[i - 1] / beta;
            beta = diag(i) - self.off[i - 1] * c[i - 1];
            d[i] = (d[i] - self.off[i - 1] * d[i - 1]) / beta;
        }
        for i in (0..n - 1).rev() {
            d[i] -= c[i] * d[i + 1];
        }
    }

    /// A⁻¹·b (O(n)): Thomas, and for the periodic corners A = T + u·vᵀ with u = (γ, 0…, corner),
    /// v = (1, 0…, corner/γ), γ = −A(0, 0) (Sherman–Morrison).
    fn solve(&self, mut b: Vec<f64>) -> Vec<f64> {
        let n = b.len();
        if n == 1 {
            b[0] /= self.diag[0];
            return b;
        }
        let corner = if self.periodic { self.off[n - 1] } else { 0.0 };
        if corner == 0.0 {
            self.thomas(&mut b, self.diag[0], self.diag[n - 1]);
            return b;
        }
        let gamma = -self.diag[0];
        let (d0, dl) = (
            self.diag[0] - gamma,
            self.diag[n - 1] - corner * corner / gamma,
        );
        self.thomas(&mut b, d0, dl);
        let mut u = vec![0.0; n];
        u[0] = gamma;
        u[n - 1] = corner;
        self.thomas(&mut u, d0, dl);
        let f = (b[0] + corner * b[n - 1] / gamma) / (1.0 + u[0] + corner * u[n - 1] / gamma);
        for (bi, ui) in b.iter_mut().zip(&u) {
            *bi -= f * ui;
        }
        b
    }
}

impl Spline {
    /// Natural spline on strictly increasing `x` (n ≥ 1; n ≤ 2 is linear / constant).
    pub fn natural(x: Vec<f64>) -> Self {
        let n = x.len();
        let tri = Tridiagonal::natural(&x);
        if n > DENSE_MAX_NODES {
            return Self {
                x,
                period: None,
                k: Vec::new(),
                tri,
            };
        }
        let mut k = vec![0.0; n * n];
        if n >= 3 {
            // interior equations i = 1..n-2 in the unknowns M_1..M_n-2
            let m = n - 2;
            let mut a = vec![0.0; m * m];
            let mut rhs = vec![0.0; m * n];
            for i in 1..n - 1 {
                let (h0, h1) = (x[i] - x[i - 1], x[i + 1] - x[i]);
                let r = i - 1;
                if i >= 2 {
                    a[r * m + r - 1] = h0 / 6.0;
                }
                a[r * m + r] = (h0 + h1) / 3.0;
                if i < n - 2 {
                    a[r * m + r + 1] = h1 / 6.0;
                }
                rhs[r * n + i - 1] += 1.0 / h0;
                rhs[r * n + i] -= 1.0 / h0 + 1.0 / h1;
                rhs[r * n + i + 1] += 1.0 / h1;
            }
            let sol = solve(a, m, rhs, n);
            for r in 0..m {
                k[(r + 1) * n..(r + 2) * n].copy_from_slice(&sol[r * n..(r + 1) * n]);
            }
        }
        Self {
            x,
            period: None,
            k,
            tri,
        }
    }

    /// Periodic spline on strictly increasing `x` spanning less than `period` (n ≥ 3).
    pub fn periodic(x: Vec<f64>, period: f64) -> Self {
        let n = x.len();
        let tri = Tridiagonal::periodic(&x, period);
        if n > DENSE_MAX_NODES {
            return Self {
                x,
                period: Some(period),
                k: Vec::new(),
                tri,
            };
        }
        let gap = |i: usize| {
            if i + 1 < n {
                x[i + 1] - x[i]
            } else {
                x[0] + period - x[n - 1]
            }
        };
        let mut a = vec![0.0; n * n];
        let mut rhs = vec![0.0; n * n];
        for i in 0..n {
            let prev = (i + n - 1) % n;
            let next = (i + 1) % n;
            let (h0, h1) = (gap(prev), gap(i));
            a[i * n + prev] += h0 / 6.0;
            a[i * n + i] += (h0 + h1) / 3.0;
            a[i * n + next] += h1 / 6.0;
            rhs[i * n + prev] += 1.0 / h0;
            rhs[i * n + i] -= 1.0 / h0 + 1.0 / h1;
            rhs[i * n + next] += 1.0 / h1;
        }
        let k = solve(a, n, rhs, n);
        Self {
            x,
            period: Some(period),
            k,
            tri,
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether the spline has no node.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// The nodes.
    pub fn nodes(&self) -> &[f64] {
        &self.x
    }

    /// Whether K is stored dense (n ≤ [`DENSE_MAX_NODES`]).
    fn dense(&self) -> bool {
        self.k.len() == self.x.len() * self.x.len()
    }

    /// Second derivatives M = K·y of the spline through `y` (dense K, or the O(n) solve of
    /// A·M = R·y above [`DENSE_MAX_NODES`] nodes).
    pub fn second_derivatives(&self, y: &[f64]) -> Vec<f64> {
        let n = self.x.len();
        if self.dense() {
            return (0..n)
                .map(|i| (0..n).map(|j| self.k[i * n + j] * y[j]).sum())
                .collect();
        }
        self.banded_second_derivatives(y)
    }

    /// M from the O(n) solve of A·M = R·y, whatever n.
    fn banded_second_derivatives(&self, y: &[f64]) -> Vec<f64> {
        let n = self.x.len();
        if n < 3 {
            return vec![0.0; n];
        }
        self.tri.solve(self.tri.rhs(y))
    }
    /// The segment holding `x` (periodic: wrapped into [x_0, x_0 + period); natural: clamped to
    /// the node range). Needs n ≥ 2.
    pub fn locate(&self, x: f64) -> Segment {
        let n = self.x.len();
        let x0 = self.x[0];
        let x = match self.period {
            Some(p) => x0 + (x - x0).rem_euclid(p),
            None => x.clamp(x0, self.x[n - 1]),
        };
        // last node <= x
        let k0 = match self.x.partition_point(|&v| v <= x) {
            0 => 0,
            i => (i - 1).min(if self.period.is_some() { n - 1 } else { n - 2 }),
        };
        let (k1, x1) = if k0 + 1 < n {
            (k0 + 1, self.x[k0 + 1])
        } else {
            (0, x0 + self.period.unwrap_or(0.0))
        };
        let h = x1 - self.x[k0];
        let a = ((x1 - x) / h).clamp(0.0, 1.0);
        let b = 1.0 - a;
        Segment {
            k0,
            k1,
            a,
            b,
            c: (a * a * a - a) * h * h / 6.0,
            d: (b * b * b - b) * h * h / 6.0,
            h,
        }
    }

    /// Interpolation weights w_i(x) with S(x) = Σ w_i·y_i, written into `out` (length n).
    pub fn weights(&self, x: f64, out: &mut [f64]) {
        let n = self.x.len();
        out[..n].iter_mut().for_each(|w| *w = 0.0);
        if n == 1 {
            out[0] = 1.0;
            return;
        }
        let s = self.locate(x);
        out[s.k0] += s.a;
        out[s.k1] += s.b;
        if self.dense() {
            let (r0, r1) = (&self.k[s.k0 * n..][..n], &self.k[s.k1 * n..][..n]);
            for j in 0..n {
                out[j] += s.c * r0[j] + s.d * r1[j];
            }
        } else if n >= 3 {
            // c·K_k0 + d·K_k1 = zᵀ·R with z = A⁻¹·(c·e_k0 + d·e_k1) (A symmetric)
            let mut e = vec![0.0; n];
            e[s.k0] += s.c;
            e[s.k1] += s.d;
            let z = self.tri.solve(e);
            for (i, zi) in z.iter().enumerate() {
                let [a, b, c] = self.tri.r[i];
                out[(i + n - 1) % n] += zi * a;
                out[i] += zi * b;
                out[(i + 1) % n] += zi * c;
            }
        }
    }
}

/// Solves A·X = B (A m×m, B m×cols, row-major) by Gaussian elimination with partial pivoting.
/// A is a spline system (diagonally dominant), never singular.
fn solve(mut a: Vec<f64>, m: usize, mut b: Vec<f64>, cols: usize) -> Vec<f64> {
    for c in 0..m {
        let p = (c..m)
            .max_by(|&i, &j| a[i * m + c].abs().total_cmp(&a[j * m + c].abs()))
            .unwrap_or(c);
        if p != c {
            for j in 0..m {
                a.swap(c * m + j, p * m + j);
            }
            for j in 0..cols {
                b.swap(c * cols + j, p * cols + j);
            }
        }
        let d = a[c * m + c];
        for r in c + 1..m {
            let f = a[r * m + c] / d;
            if f != 0.0 {
                for j in c..m {
                    a[r * m + j] -= f * a[c * m + j];
                }
                for j in 0..cols {
                    b[r * cols + j] -= f * b[c * cols + j];
                }
            }
        }
    }
    for c in (0..m).rev() {
        let d = a[c * m + c];
        for j in 0..cols {
            let mut v = b[c * cols + j];
            for k in c + 1..m {
                v -= a[c * m + k] * b[k * cols + j];
            }
            b[c * cols + j] = v / d;
        }
    }
    b
}

#[cfg(test)]
mod tests {
    //! A spline reproduces its nodes, a cubic spline reproduces a straight line exactly, a
    //! periodic spline of sin has the (5/384)·h⁴ error bound, and the integral of the spline of
    //! cos is sin.
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn nodes_lines_and_sine() {
        let x: Vec<f64> = (0..7)
            .map(|i| i as f64 * 0.5 + 0.1 * (i % 2) as f64)
            .collect();
        let y: Vec<f64> = x.iter().map(|v| 2.0 * v - 1.0).collect();
        let s = Spline::natural(x.clone());
        let m = s.second_derivatives(&y);
        for t in 0..100 {
            let xv = 3.0 * t as f64 / 100.0;
            assert!((s.locate(xv).value(&y, &m) - (2.0 * xv - 1.0)).abs() < 1e-12);
        }
        let n = 16;
        let h = 2.0 * PI / n as f64;
        let px: Vec<f64> = (0..n).map(|i| i as f64 * h).collect();
        let py: Vec<f64> = px.iter().map(|v| v.sin()).collect();
        let p = Spline::periodic(px.clone(), 2.0 * PI);
        let pm = p.second_derivatives(&py);
        let mut w = vec![0.0; n];
        let mut worst: f64 = 0.0;
        for t in 0..1000 {
            let xv = -7.0 + 14.0 * t as f64 / 1000.0;
            let v = p.locate(xv).value(&py, &pm);
            p.weights(xv, &mut w);
            let vw: f64 = w.iter().zip(&py).map(|(a, b)| a * b).sum();
            assert!((v - vw).abs() < 1e-12);
            worst = worst.max((v - xv.sin()).abs());
        }
        assert!(worst <= 5.0 / 384.0 * h.powi(4), "{worst}");
        assert!(
            worst > 0.1 * 5.0 / 384.0 * h.powi(4),
            "bound not tight: {worst}"
        );
        for (i, &xi) in px.iter().enumerate() {
            assert!((p.locate(xi).value(&py, &pm) - py[i]).abs() < 1e-15);
        }
        // ∫_0^x cos = sin x
        let cy: Vec<f64> = px.iter().map(|v| v.cos()).collect();
        let cm = p.second_derivatives(&cy);
        let mut acc = 0.0;
        for k in 0..n / 4 {
            acc += p.locate(px[k + 1] - 1e-15).partial_integral(&cy, &cm);
        }
        assert!((acc - 1.0).abs() < 5.0 / 384.0 * h.powi(4) * PI, "{acc}");
    }
}

#[cfg(test)]
mod banded_tests {
    //! The O(n) solves (Thomas; Sherman–Morrison for the periodic corners) give the dense map's
    //! second derivatives and weights to rounding, on uneven nodes of every size up to the dense
    //! limit; above it a fine periodic spline of sin keeps the (5/384)·h⁴ error bound.
    use super::*;
    use std::f64::consts::PI;

    fn nodes(n: usize, span: f64) -> Vec<f64> {
        (0..n)
            .map(|i| span * (i as f64 + 0.3 * ((i * 7) % 5) as f64 / 5.0) / n as f64)
            .collect()
    }

    #[test]
    fn banded_solves_match_the_dense_map() {
        for n in [3usize, 4, 5, 8, 13, 36, 64, DENSE_MAX_NODES] {
            let period = 2.0 * PI / 4.0;
            let x = nodes(n, period);
            let y: Vec<f64> = x
                .iter()
                .map(|v| (4.0 * v).sin() + 0.3 * (12.0 * v).cos())
                .collect();
            for s in [
                Spline::periodic(x.clone(), period),
                Spline::natural(x.clone()),
            ] {
                assert!(s.dense());
                let dense = s.second_derivatives(&y);
                let banded = s.banded_second_derivatives(&y);
                let scale = dense.iter().fold(1e-300f64, |m, v| m.max(v.abs()));
                for (a, b) in dense.iter().zip(&banded) {
                    assert!((a - b).abs() <= 1e-12 * scale, "n = {n}: {a} vs {b}");
                }
                // weights: dense rows of K against zᵀ·R
                let mut sparse = s.clone();
                sparse.k.clear();
                let (mut wd, mut wb) = (vec![0.0; n], vec![0.0; n]);
                for t in 0..50 {
                    let q = -0.2 + 1.9 * t as f64 / 50.0;
                    s.weights(q, &mut wd);
                    sparse.weights(q, &mut wb);
                    for (a, b) in wd.iter().zip(&wb) {
                        assert!((a - b).abs() <= 1e-12, "n = {n}, x = {q}: {a} vs {b}");
                    }
                }
            }
        }
    }

    #[test]
    fn a_fine_periodic_spline_is_banded_and_keeps_the_error_bound() {
        let n = 20_000;
        let h = 2.0 * PI / n as f64;
        let x: Vec<f64> = (0..n).map(|i| i as f64 * h).collect();
        let y: Vec<f64> = x.iter().map(|v| v.sin()).collect();
        let s = Spline::periodic(x, 2.0 * PI);
        assert!(!s.dense() && s.k.is_empty());
        let m = s.second_derivatives(&y);
        // M_i = −sin x_i to O(h²)
        for (i, mi) in m.iter().enumerate().step_by(997) {
            assert!((mi + y[i]).abs() < h * h, "{i}: {mi}");
        }
        for t in 0..1000 {
            let q = -7.0 + 14.0 * t as f64 / 1000.0;
            let v = s.locate(q).value(&y, &m);
            assert!(
                (v - q.sin()).abs() <= 1e-15 + 5.0 / 384.0 * h.powi(4),
                "{q}: {v}"
            );
        }
    }
}
