//! Anderson mixing (type II, a multisecant quasi-Newton method) for a fixed point x = G(x): from
//! the last m steps ΔX = [x_k − x_{k−1}, …] and ΔF = [f_k − f_{k−1}, …] of the residual
//! f = G(x) − x, γ = argmin ‖f_k − ΔF·γ‖ and x_{k+1} = x_k + f_k − (ΔX + ΔF)·γ. On an affine
//! map it is GMRES-like (exact after at most dim + 1 steps); the saturation iteration of the mesh
//! level uses it on its steel cells' ln μ ([`super::MeshModel`], module doc "Saturation").

use std::collections::VecDeque;

/// Anderson mixing of depth `depth`.
#[derive(Debug, Clone)]
pub struct Anderson {
    depth: usize,
    dx: VecDeque<Vec<f64>>,
    df: VecDeque<Vec<f64>>,
    last: Option<(Vec<f64>, Vec<f64>)>,
}

impl Anderson {
    /// Mixing over the last `depth` steps (0: the plain fixed point x + f).
    pub fn new(depth: usize) -> Self {
        Self {
            depth,
            dx: VecDeque::new(),
            df: VecDeque::new(),
            last: None,
        }
    }

    /// Forgets the history (the next step is the plain x + f).
    pub fn reset(&mut self) {
        self.dx.clear();
        self.df.clear();
        self.last = None;
    }

    /// The next iterate from x_k and its residual f_k = G(x_k) − x_k.
    pub fn step(&mut self, x: &[f64], f: &[f64]) -> Vec<f64> {
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(p, q)| p * q).sum::<f64>();
        if let Some((lx, lf)) = self.last.take() {
            if self.depth > 0 {
                self.dx
                    .push_back(x.iter().zip(&lx).map(|(a, b)| a - b).collect());
                self.df
                    .push_back(f.iter().zip(&lf).map(|(a, b)| a - b).collect());
                if self.dx.len() > self.depth {
                    self.dx.pop_front();
                    self.df.pop_front();
                }
            }
        }
        self.last = Some((x.to_vec(), f.to_vec()));
        let m = self.df.len();
        let plain = || x.iter().zip(f).map(|(a, b)| a + b).collect::<Vec<f64>>();
        if m == 0 {
            return plain();
        }
        // normal equations (ΔFᵀΔF + ε·I)·γ = ΔFᵀ·f, ε a 10⁻¹⁰ of the mean diagonal
        let mut a: Vec<Vec<f64>> = self
            .df
            .iter()
            .map(|dp| {
                let mut row: Vec<f64> = self.df.iter().map(|dq| dot(dp, dq)).collect();
                row.push(dot(dp, f));
                row
            })
            .collect();
        let eps = 1e-10 * (0..m).map(|p| a[p][p]).sum::<f64>() / m as f64;
        for (p, row) in a.iter_mut().enumerate() {
            row[p] += eps;
        }
        let Some(gamma) = gauss(a) else {
            self.reset();
            self.last = Some((x.to_vec(), f.to_vec()));
            return plain();
        };
        let mut out = plain();
        for (g, (dx, df)) in gamma.iter().zip(self.dx.iter().zip(&self.df)) {
            for (o, (u, v)) in out.iter_mut().zip(dx.iter().zip(df)) {
                *o -= g * (u + v);
            }
        }
        out
    }
}

/// Solves the m × m system of the augmented rows `a` (Gaussian elimination, partial pivoting);
/// `None` if singular or not finite.
fn gauss(mut a: Vec<Vec<f64>>) -> Option<Vec<f64>> {
    let m = a.len();
    for c in 0..m {
        let p = (c..m).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        a.swap(c, p);
        let piv = a[c][c];
        if !(piv.abs() > 0.0 && piv.is_finite()) {
            return None;
        }
        let (top, bottom) = a.split_at_mut(c + 1);
        let pivot_row = &top[c];
        for row in bottom.iter_mut() {
            let k = row[c] / piv;
            for (x, y) in row[c..].iter_mut().zip(&pivot_row[c..]) {
                *x -= k * y;
            }
        }
    }
    let mut x = vec![0.0; m];
    for c in (0..m).rev() {
        let s: f64 = (c + 1..m).map(|q| a[c][q] * x[q]).sum();
        x[c] = (a[c][m] - s) / a[c][c];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

#[cfg(test)]
mod tests {
    //! On an affine contraction whose plain fixed point converges slowly (rate 0.95) Anderson
    //! mixing reaches the fixed point in a few steps; depth 0 is the plain iteration.
    use super::*;

    fn residual(x: &[f64]) -> Vec<f64> {
        // G(x) = x* + M·(x − x*), M = diag(0.95, 0.5, −0.3, 0.9), x* = (1, −2, 0.5, 3)
        let xs = [1.0, -2.0, 0.5, 3.0];
        let m = [0.95, 0.5, -0.3, 0.9];
        (0..4)
            .map(|i| xs[i] + m[i] * (x[i] - xs[i]) - x[i])
            .collect()
    }

    fn run(depth: usize, steps: usize) -> f64 {
        let mut a = Anderson::new(depth);
        let mut x = vec![0.0; 4];
        for _ in 0..steps {
            let f = residual(&x);
            x = a.step(&x, &f);
        }
        residual(&x).iter().fold(0.0f64, |m, v| m.max(v.abs()))
    }

    #[test]
    fn anderson_accelerates_a_slow_affine_fixed_point() {
        let plain = run(0, 8);
        let mixed = run(5, 8);
        assert!(plain > 0.1, "{plain}");
        assert!(mixed < 1e-8, "{mixed}");
    }
}
