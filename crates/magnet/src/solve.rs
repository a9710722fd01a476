//! Solving the network: nodal equations K·ψ = Φ_inj with a dense Cholesky factorisation (K is symmetric
//! positive definite for a connected network with positive permeances, so a failed factorisation
//! means a singular network), and the steel's saturation: Newton's method on ln μr with the
//! analytic tangent ([`solve_network`]; 4 linear solves at the bench state against the damped
//! fixed point's 20), falling back to the damped fixed point on μr(B) if a step does not reduce
//! the residual. Both stop on the same residual, so they agree to its tolerance.

use crate::error::Error;
use crate::material::Steel;
use crate::network::SteelBranch;

/// Options of the saturation iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveOptions {
    /// Stop when max |ln(μr(B)/μr)| over the steel branches is below this.
    pub tolerance: f64,
    /// Give up (with [`Error::NotConverged`]) after this many linear solves.
    pub max_iterations: usize,
    /// Initial damping ω of the update ln μr ← ln μr + ω·ln(μr(B)/μr); halved whenever the
    /// residual grows.
    pub damping: f64,
}

impl Default for SolveOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 400,
            damping: 0.7,
        }
    }
}

/// A solved network.
#[derive(Debug, Clone, PartialEq)]
pub struct Solved {
    /// Node potentials [A], the reference node (last) at 0.
    pub psi: Vec<f64>,
    /// μr of every steel branch.
    pub mu_r: Vec<f64>,
    /// Linear solves done.
    pub iterations: usize,
    /// Final residual max |ln(μr(B)/μr)|.
    pub residual: f64,
}

/// Scratch memory of the nodal solve (reused across the saturation iterations).
#[derive(Debug, Clone, Default)]
struct Work {
    k: Vec<f64>,
    psi: Vec<f64>,
    res: Vec<f64>,
}

/// Solves K·ψ = inj with the last node as reference. `linear` holds (from, to, permeance).
pub fn solve_linear(
    n_nodes: usize,
    linear: &[(usize, usize, f64)],
    inj: &[f64],
) -> Result<Vec<f64>, Error> {
    let mut w = Work::default();
    solve_linear_in(n_nodes, linear, inj, &mut w)?;
    Ok(w.psi)
}

/// In-place dense Cholesky factorisation K = L·Lᵀ of the row-major `n`×`n` matrix `k` (lower
/// triangle used and overwritten by L), then L·Lᵀ·x = `rhs` in place. `Err` when a pivot is not
/// positive (K not positive definite). The matrices are small (4N nodes) and dense enough that
/// a plain loop beats a general solver's set-up.
fn cholesky_solve(k: &mut [f64], n: usize, rhs: &mut [f64]) -> Result<(), f64> {
    let dot = |a: &[f64], b: &[f64]| -> f64 {
        // four partial sums (the compiler keeps them in registers)
        let mut acc = [0.0f64; 4];
        let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
        let (ra, rb) = (ca.remainder(), cb.remainder());
        for (x, y) in ca.zip(cb) {
            for i in 0..4 {
                acc[i] += x[i] * y[i];
            }
        }
        let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
        for (x, y) in ra.iter().zip(rb) {
            s += x * y;
        }
        s
    };
    for j in 0..n {
        let (above, rest) = k.split_at_mut(j * n);
        let (row_j, below) = rest.split_at_mut(n);
        let d = row_j[j] - dot(&row_j[..j], &row_j[..j]);
        if d.is_nan() || d <= 0.0 {
            return Err(d);
        }
        let ljj = d.sqrt();
        row_j[j] = ljj;
        let _ = above;
        for row_i in below.chunks_exact_mut(n) {
            row_i[j] = (row_i[j] - dot(&row_i[..j], &row_j[..j])) / ljj;
        }
    }
    factor_solve(k, n, rhs);
    Ok(())
}

/// L·y = `rhs` in place (L the factor [`cholesky_solve`] left in `k`), for a `rhs` whose entries
/// before `start` are zero (so are y's).
fn forward_solve(k: &[f64], n: usize, rhs: &mut [f64], start: usize) {
    for i in start..n {
        let row = &k[i * n..i * n + n];
        let mut s = rhs[i];
        for p in start..i {
            s -= row[p] * rhs[p];
        }
        rhs[i] = s / row[i];
    }
}

/// L·Lᵀ·x = `rhs` in place, with L the factor [`cholesky_solve`] left in `k`.
fn factor_solve(k: &[f64], n: usize, rhs: &mut [f64]) {
    for i in 0..n {
        let row = &k[i * n..i * n + n];
        let mut s = rhs[i];
        for p in 0..i {
            s -= row[p] * rhs[p];
        }
        rhs[i] = s / row[i];
    }
    for i in (0..n).rev() {
        let mut s = rhs[i];
        for p in i + 1..n {
            s -= k[p * n + i] * rhs[p];
        }
        rhs[i] = s / k[i * n + i];
    }
}

/// Solves the dense `n`×`n` system A·x = b in place (Gaussian elimination, partial pivoting);
/// `false` if A is singular.
fn gauss_solve(a: &mut [f64], n: usize, b: &mut [f64]) -> bool {
    for c in 0..n {
        let p = (c..n)
            .max_by(|&i, &j| a[i * n + c].abs().total_cmp(&a[j * n + c].abs()))
            .unwrap_or(c);
        if a[p * n + c] == 0.0 || !a[p * n + c].is_finite() {
            return false;
        }
        if p != c {
            for j in 0..n {
                a.swap(c * n + j, p * n + j);
            }
            b.swap(c, p);
        }
        let d = a[c * n + c];
        for i in c + 1..n {
            let f = a[i * n + c] / d;
            if f != 0.0 {
                for j in c..n {
                    a[i * n + j] -= f * a[c * n + j];
                }
                b[i] -= f * b[c];
            }
        }
    }
    for c in (0..n).rev() {
        let mut s = b[c];
        for j in c + 1..n {
            s -= a[c * n + j] * b[j];
        }
        b[c] = s / a[c * n + c];
    }
    true
}

fn solve_linear_in(
    n_nodes: usize,
    linear: &[(usize, usize, f64)],
    inj: &[f64],
    w: &mut Work,
) -> Result<(), Error> {
    let nf = n_nodes - 1;
    w.k.clear();
    w.k.resize(nf * nf, 0.0);
    let k = &mut w.k;
    for &(a, b, g) in linear {
        // negative permeances come only from interpolated faces (their element form is a
        // square), so the matrix stays positive definite; the factorisation checks it
        if !g.is_finite() {
            return Err(Error::Singular {
                detail: format!("branch {a}-{b} has permeance {g}"),
            });
        }
        if a < nf {
            k[a * nf + a] += g;
        }
        if b < nf {
            k[b * nf + b] += g;
        }
        if a < nf && b < nf {
            k[a * nf + b] -= g;
            k[b * nf + a] -= g;
        }
    }
    w.psi.clear();
    w.psi.extend_from_slice(&inj[..nf]);
    cholesky_solve(k, nf, &mut w.psi).map_err(|pivot| Error::Singular {
        detail: format!(
            "nodal matrix not positive definite (pivot {pivot:e}): a node is not connected"
        ),
    })?;
    w.psi.push(0.0);
    let psi = &w.psi;
    // a near-singular matrix passes the factorisation with a tiny pivot: check the residual
    let scale = inj
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()))
        .max(f64::MIN_POSITIVE);
    w.res.clear();
    w.res.resize(n_nodes, 0.0);
    let res = &mut w.res;
    for &(a, b, g) in linear {
        let f = g * (psi[a] - psi[b]);
        res[a] += f;
        res[b] -= f;
    }
    let worst = (0..nf).fold(0.0f64, |m, i| m.max((res[i] - inj[i]).abs()));
    if worst.is_nan() || worst > 1e-8 * scale || psi.iter().any(|x| !x.is_finite()) {
        return Err(Error::Singular {
            detail: format!("nodal residual {worst:e} Wb for sources of {scale:e} Wb"),
        });
    }
    Ok(())
}

/// Solves the network with steel branches of law `steel`: linear steel in one solve, saturating
/// steel by Newton steps on ln μr ([`newton_step`]) until max |ln(μr(B)/μr)| < `tolerance`;
/// from the first step that does not reduce that residual on, the damped fixed point of
/// [`SolveOptions`]. Starts from `mu_start` (or μr(0)).
pub fn solve_network(
    n_nodes: usize,
    linear: &[(usize, usize, f64)],
    steel_branches: &[SteelBranch],
    steel: &Steel,
    inj: &[f64],
    opts: &SolveOptions,
    mu_start: Option<&[f64]>,
) -> Result<Solved, Error> {
    let ns = steel_branches.len();
    let mut mu: Vec<f64> = match mu_start {
        Some(m) if m.len() == ns => m.to_vec(),
        _ => vec![steel.relative_permeability(0.0); ns],
    };
    let mut all = Vec::with_capacity(linear.len() + ns);
    let mut work = Work::default();
    let mut step = vec![0.0; ns];
    let mut omega = opts.damping;
    let mut newton = true;
    let mut prev = f64::INFINITY;
    let mut residual = f64::INFINITY;
    for iter in 1..=opts.max_iterations.max(1) {
        all.clear();
        all.extend_from_slice(linear);
        for (b, m) in steel_branches.iter().zip(&mu) {
            all.push((b.from, b.to, b.element.permeance(*m)));
        }
        solve_linear_in(n_nodes, &all, inj, &mut work)?;
        let psi = &work.psi;
        if steel.is_linear() {
            return Ok(Solved {
                psi: work.psi,
                mu_r: mu,
                iterations: 1,
                residual: 0.0,
            });
        }
        residual = 0.0;
        for (i, (b, m)) in steel_branches.iter().zip(&mu).enumerate() {
            let flux = b.element.permeance(*m) * (psi[b.from] - psi[b.to]);
            let target = steel.relative_permeability(flux / b.element.area_m2);
            step[i] = (target / m).ln();
            residual = residual.max(step[i].abs());
        }
        if !residual.is_finite() {
            return Err(Error::NonFinite {
                what: "steel permeability".into(),
            });
        }
        if residual < opts.tolerance {
            return Ok(Solved {
                psi: work.psi,
                mu_r: mu,
                iterations: iter,
                residual,
            });
        }
        if residual > prev {
            // the last step did not reduce the residual: damped fixed-point steps from here
            newton = false;
            omega = (0.5 * omega).max(0.05);
        }
        prev = residual;
        if newton && newton_step(n_nodes, steel_branches, steel, &mu, &work, &mut step) {
            for (m, s) in mu.iter_mut().zip(&step) {
                *m *= s.exp();
            }
        } else {
            for (m, s) in mu.iter_mut().zip(&step) {
                *m *= (omega * s).exp();
            }
        }
    }
    Err(Error::NotConverged {
        iters: opts.max_iterations.max(1),
        residual,
    })
}

/// One Newton step on x = ln μ for F(x) = ln μr(B(x)) − x = 0 (the fixed point's residual, in
/// `step` on entry), with the analytic tangent: for steel branches i, j (incidence vectors e,
/// permeance G = c·μ, MMF u, flux Φ = G·u, Z = Eᵀ·K⁻¹·E from the factor in `work`),
/// ∂Φ_i/∂x_j = δ_ij·Φ_i − G_i·G_j·u_j·Z_ij, and J = diag(∂ln μr/∂|B|·sign B / A)·∂Φ/∂x − I.
/// Writes the step δx = −J⁻¹F into `step`; `false` (step untouched) if J is singular.
fn newton_step(
    n_nodes: usize,
    branches: &[SteelBranch],
    steel: &Steel,
    mu: &[f64],
    work: &Work,
    step: &mut [f64],
) -> bool {
    let (nf, ns) = (n_nodes - 1, branches.len());
    let psi = &work.psi;
    // Z = Eᵀ·K⁻¹·E = (L⁻¹E)ᵀ·(L⁻¹E): one forward substitution per steel branch (from the first
    // non-zero of its incidence vector), then the Gram matrix of the columns
    let mut w = vec![0.0; ns * nf];
    for (j, bj) in branches.iter().enumerate() {
        let col = &mut w[j * nf..(j + 1) * nf];
        if bj.from < nf {
            col[bj.from] += 1.0;
        }
        if bj.to < nf {
            col[bj.to] -= 1.0;
        }
        let start = bj.from.min(bj.to).min(nf);
        forward_solve(&work.k, nf, col, start);
    }
    let mut z = vec![0.0; ns * ns];
    for i in 0..ns {
        for j in i..ns {
            let (a, b) = (&w[i * nf..(i + 1) * nf], &w[j * nf..(j + 1) * nf]);
            let v: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
            z[i * ns + j] = v;
            z[j * ns + i] = v;
        }
    }
    let g: Vec<f64> = branches
        .iter()
        .zip(mu)
        .map(|(b, m)| b.element.permeance(*m))
        .collect();
    let u: Vec<f64> = branches.iter().map(|b| psi[b.from] - psi[b.to]).collect();
    let mut jac = vec![0.0; ns * ns];
    for i in 0..ns {
        let b = g[i] * u[i] / branches[i].element.area_m2;
        let slope = steel.dln_mu_r_d_abs_b(b) * b.signum() / branches[i].element.area_m2;
        for j in 0..ns {
            let mut dphi = -g[i] * g[j] * u[j] * z[i * ns + j];
            if i == j {
                dphi += g[i] * u[i];
            }
            jac[i * ns + j] = slope * dphi - if i == j { 1.0 } else { 0.0 };
        }
    }
    let mut rhs: Vec<f64> = step.iter().map(|f| -f).collect();
    if !gauss_solve(&mut jac, ns, &mut rhs) || rhs.iter().any(|x| !x.is_finite()) {
        return false;
    }
    step.copy_from_slice(&rhs);
    true
}

#[cfg(test)]
mod tests {
    //! A floating node is an error, not a NaN; a series circuit gives Φ = F/ΣR.
    use super::*;

    #[test]
    fn floating_node_is_singular() {
        // node 1 is connected to nothing
        let e = solve_linear(3, &[(0, 2, 1e-6)], &[1e-4, 0.0, -1e-4]).unwrap_err();
        assert!(matches!(e, Error::Singular { .. }), "{e}");
    }

    #[test]
    fn series_permeances_add_as_reluctances() {
        // source Φ into node 0, through G1 to node 1, G2 to ground: ψ0 = Φ(1/G1 + 1/G2)
        let (g1, g2, phi) = (2e-6, 3e-6, 1e-4);
        let psi = solve_linear(3, &[(0, 1, g1), (1, 2, g2)], &[phi, 0.0, -phi]).unwrap();
        assert!((psi[0] - phi * (1.0 / g1 + 1.0 / g2)).abs() < 1e-9 * psi[0]);
    }
}
