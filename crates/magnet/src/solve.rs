//! Solving the network: nodal equations K·ψ = Φ_inj with a dense Cholesky factorisation (K is symmetric
//! positive definite for a connected network with positive permeances, so a failed factorisation
//! means a singular network), and the steel's saturation by a damped fixed point on μr(B).

use crate::error::Error;
use crate::material::Steel;
use crate::network::SteelBranch;
use faer::linalg::solvers::Solve;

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

/// Largest system solved by [`cholesky_solve`] (N ≤ 6); beyond it faer's blocked, vectorised
/// Cholesky is faster (measured by instruction counts, N = 12: 48 unknowns).
const SMALL_SYSTEM: usize = 24;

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
    for i in 0..n {
        let row = &k[i * n..i * n + n];
        rhs[i] = (rhs[i] - dot(&row[..i], &rhs[..i])) / row[i];
    }
    for i in (0..n).rev() {
        let mut s = rhs[i];
        for p in i + 1..n {
            s -= k[p * n + i] * rhs[p];
        }
        rhs[i] = s / k[i * n + i];
    }
    Ok(())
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
    if nf <= SMALL_SYSTEM {
        cholesky_solve(k, nf, &mut w.psi).map_err(|pivot| Error::Singular {
            detail: format!(
                "nodal matrix not positive definite (pivot {pivot:e}): a node is not connected"
            ),
        })?;
    } else {
        let m = faer::MatRef::from_row_major_slice(k, nf, nf);
        let llt = m.llt(faer::Side::Lower).map_err(|e| Error::Singular {
            detail: format!("nodal matrix not positive definite ({e:?}): a node is not connected"),
        })?;
        let mut rhs = faer::Mat::<f64>::from_fn(nf, 1, |i, _| inj[i]);
        llt.solve_in_place(rhs.as_mut());
        for (i, p) in w.psi.iter_mut().enumerate() {
            *p = rhs[(i, 0)];
        }
    }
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
/// steel by the damped fixed point of [`SolveOptions`], starting from `mu_start` (or μr(0)).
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
            omega = (0.5 * omega).max(0.05);
        }
        prev = residual;
        for (m, s) in mu.iter_mut().zip(&step) {
            *m *= (omega * s).exp();
        }
    }
    Err(Error::NotConverged {
        iters: opts.max_iterations.max(1),
        residual,
    })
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
