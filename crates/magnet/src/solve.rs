//! Solving the network: nodal equations K·ψ = Φ_inj, and the steel's saturation.
//!
//! **Nodal solve.** K is symmetric positive definite for a connected network with positive
//! permeances, so a failed Cholesky factorisation K = L·Lᵀ means a singular network (and a
//! near-singular one is caught by the residual of the solved equations). K is sparse: a ring of
//! N pitches (each pitch's nodes coupled to the neighbouring pitches' and, through the air gap,
//! to the limb tips of the next one or two pitches), the reference node (the hub) eliminated.
//! The free nodes are put in reverse Cuthill–McKee order (`Plan`; a ring then becomes a band
//! about twice a pitch's coupling wide), and the factorisation and the triangular solves run
//! over the envelope of that ordering only (skyline storage: row p from its first non-zero
//! column on, where L's non-zeros are confined), with the index ranges of every entry's dot
//! product worked out once (the symbolic factorisation). At the bench state, N = 12 (48 free
//! nodes): 285 stored values instead of the lower triangle's 1 176, and 528 multiply-adds per
//! factorisation instead of about 18 400. The plan depends on the branch pattern only, which
//! changes only when an air-gap pair appears or disappears, so each thread keeps the plans of
//! its last few patterns (`pattern`); being a function of the pattern, a reused plan gives the
//! same bits as a new one. The part of K that does not depend on the steel (air, leakage,
//! magnets) is assembled once per call; nothing is allocated inside the iteration.
//!
//! **Saturation.** Newton's method on x = ln μr of the steel branches for
//! F_i(x) = ln μr(B_i(x)) − x_i = 0 ([`solve_network`]; 4 linear solves at the bench state
//! against the damped fixed point's 20), falling back to the damped fixed point on μr(B) if a
//! step does not reduce the residual; both stop on the same residual max |F_i|, so they agree
//! to its tolerance. The Newton step costs one more factorisation of the same pattern
//! (`newton_step`): linearising K(x)·ψ = Φ_inj and F at fixed sources gives, with G_i the
//! branch permeance, u_i its MMF, Φ_i = G_i·u_i, s_i = ∂ln μr/∂|B|·sign(B_i)/A_i and
//! c_i = 1 − s_i·Φ_i = 1 − ∂ln μr/∂ln|B| (= ∂ln H/∂ln B, positive for a monotone B(H)),
//!
//!   δx_i = (F_i + s_i·G_i·δu_i)/c_i,
//!   (K_lin + Σ_i e_i·e_iᵀ·G_i/c_i)·δψ = −Σ_i e_i·Φ_i·F_i/c_i,
//!
//! the nodal system with every steel branch at its differential permeance G_i/c_i = ∂Φ_i/∂u_i.
//! This is exactly the Newton step of the tangent J = diag(s)·∂Φ/∂x − I (∂Φ_i/∂x_j =
//! δ_ij·Φ_i − G_i·G_j·u_j·(Eᵀ·K⁻¹·E)_ij) eliminated through the nodal equations, without forming
//! Eᵀ·K⁻¹·E or solving the ns × ns system J. A tangent that is not positive definite (some
//! c_i ≤ 0: a B(H) law that is not monotone) falls back to the damped fixed point.

use crate::error::{Error, Singularity};
use crate::material::Steel;
use crate::network::SteelBranch;
use std::cell::RefCell;
use std::rc::Rc;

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

/// Position of the reference node in a [`Plan`] (it has none).
const REF: usize = usize::MAX;

/// The ordering and envelope of the nodal matrix of one branch pattern: free node `v` sits at
/// position `pos[v]` (the reference node, the last, at [`REF`]); row p of K and of its factor L
/// is non-zero only in columns `first[p]..=p`, stored contiguously (skyline storage) at
/// `off[p]..off[p + 1]` of a value array, the diagonal last.
#[derive(Debug, Clone, Default)]
struct Plan {
    nf: usize,
    pos: Vec<usize>,
    first: Vec<usize>,
    off: Vec<usize>,
    /// The symbolic factorisation: for every stored value of an off-diagonal L_pj, where the
    /// dot product of rows p and j over their common columns starts in each row, its length,
    /// and where L_jj is (unused for the diagonals).
    sym: Vec<Sym>,
}

/// One off-diagonal entry's part of the envelope Cholesky factorisation ([`Plan::sym`]).
#[derive(Debug, Clone, Copy, Default)]
struct Sym {
    a0: u32,
    b0: u32,
    len: u32,
    dj: u32,
}

/// Where one branch's permeance goes in the skyline values: the two diagonals and the
/// off-diagonal entry ([`REF`] for those of the reference node).
#[derive(Debug, Clone, Copy)]
struct Stamp {
    da: usize,
    db: usize,
    ab: usize,
}

impl Plan {
    /// Reverse Cuthill–McKee ordering of the `nf = n_nodes − 1` free nodes of the graph with
    /// edges `edges` (the branches; repeated and reference-node edges allowed): breadth-first
    /// from a pseudo-peripheral node of each connected component, neighbours by increasing
    /// degree (ties by index), then reversed. Deterministic: a function of the edge list only.
    fn new(n_nodes: usize, edges: impl Iterator<Item = (usize, usize)> + Clone) -> Self {
        let nf = n_nodes.saturating_sub(1);
        let free = |(a, b): (usize, usize)| a < nf && b < nf && a != b;
        // adjacency in compressed rows, then repeated neighbours removed
        let mut start = vec![0usize; nf + 1];
        for (a, b) in edges.clone().filter(|&e| free(e)) {
            start[a + 1] += 1;
            start[b + 1] += 1;
        }
        for i in 0..nf {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut adj = vec![0usize; start[nf]];
        for (a, b) in edges.clone().filter(|&e| free(e)) {
            adj[fill[a]] = b;
            fill[a] += 1;
            adj[fill[b]] = a;
            fill[b] += 1;
        }
        let mut mark = vec![usize::MAX; nf];
        let mut len = 0;
        for v in 0..nf {
            let (lo, hi) = (start[v], start[v + 1]);
            start[v] = len;
            for q in lo..hi {
                let w = adj[q];
                if mark[w] != v {
                    mark[w] = v;
                    adj[len] = w;
                    len += 1;
                }
            }
        }
        start[nf] = len;
        let degree = |v: usize| start[v + 1] - start[v];
        let mut order = Vec::with_capacity(nf);
        let mut placed = vec![false; nf];
        // `mark` reused as the breadth-first level
        mark.fill(usize::MAX);
        let (mut seen, mut scratch) = (Vec::with_capacity(nf), Vec::new());
        for seed in 0..nf {
            if placed[seed] {
                continue;
            }
            // pseudo-peripheral start (George & Liu): breadth-first searches from the
            // lowest-degree node of the last level while the eccentricity grows
            let mut root = seed;
            let mut ecc = 0;
            for _ in 0..3 {
                seen.clear();
                seen.push(root);
                mark[root] = 0;
                let mut head = 0;
                while head < seen.len() {
                    let v = seen[head];
                    head += 1;
                    for &w in &adj[start[v]..start[v + 1]] {
                        if !placed[w] && mark[w] == usize::MAX {
                            mark[w] = mark[v] + 1;
                            seen.push(w);
                        }
                    }
                }
                let depth = mark[seen[seen.len() - 1]];
                let cand = seen
                    .iter()
                    .copied()
                    .filter(|&v| mark[v] == depth)
                    .min_by_key(|&v| (degree(v), v))
                    .unwrap_or(root);
                for &v in &seen {
                    mark[v] = usize::MAX;
                }
                if depth <= ecc || cand == root {
                    break;
                }
                ecc = depth;
                root = cand;
            }
            let mut head = order.len();
            order.push(root);
            placed[root] = true;
            while head < order.len() {
                let v = order[head];
                head += 1;
                scratch.clear();
                for &w in &adj[start[v]..start[v + 1]] {
                    if !placed[w] {
                        placed[w] = true;
                        scratch.push(w);
                    }
                }
                scratch.sort_unstable_by_key(|&w| (degree(w), w));
                order.extend_from_slice(&scratch);
            }
        }
        order.reverse();
        let mut pos = vec![REF; n_nodes];
        for (p, &v) in order.iter().enumerate() {
            pos[v] = p;
        }
        let mut first: Vec<usize> = (0..nf).collect();
        for (a, b) in edges.filter(|&e| free(e)) {
            let (pa, pb) = (pos[a], pos[b]);
            let (lo, hi) = if pa < pb { (pa, pb) } else { (pb, pa) };
            first[hi] = first[hi].min(lo);
        }
        let mut off = Vec::with_capacity(nf + 1);
        off.push(0);
        for (p, &f) in first.iter().enumerate() {
            off.push(off[p] + p - f + 1);
        }
        let mut sym = vec![Sym::default(); off[nf]];
        for p in 0..nf {
            let fp = first[p];
            for j in fp..p {
                let fj = first[j];
                let f = fj.max(fp);
                let idx = |i: usize| u32::try_from(i).unwrap_or(u32::MAX);
                sym[off[p] + j - fp] = Sym {
                    a0: idx(off[p] + f - fp),
                    b0: idx(off[j] + f - fj),
                    len: idx(j - f),
                    dj: idx(off[j + 1] - 1),
                };
            }
        }
        Self {
            nf,
            pos,
            first,
            off,
            sym,
        }
    }

    /// Number of stored values.
    fn len(&self) -> usize {
        self.off[self.nf]
    }

    /// Index of K(p, j), j ≤ p inside the envelope.
    #[inline]
    fn at(&self, p: usize, j: usize) -> usize {
        self.off[p] + j - self.first[p]
    }

    /// The skyline indices a branch between nodes `a` and `b` adds its permeance to.
    fn stamp_of(&self, a: usize, b: usize) -> Stamp {
        let (pa, pb) = (self.pos[a], self.pos[b]);
        if pa == pb {
            // a loop (or the reference to itself) adds nothing
            return Stamp {
                da: REF,
                db: REF,
                ab: REF,
            };
        }
        let diag = |p: usize| if p == REF { REF } else { self.at(p, p) };
        let ab = if pa == REF || pb == REF {
            REF
        } else if pa < pb {
            self.at(pb, pa)
        } else {
            self.at(pa, pb)
        };
        Stamp {
            da: diag(pa),
            db: diag(pb),
            ab,
        }
    }

    /// In-place envelope Cholesky factorisation K = L·Lᵀ of the skyline values `k` (row by row:
    /// L_pj for j in `first[p]..p`, then L_pp); `Err` with the pivot when one is not positive
    /// (K not positive definite).
    fn factor(&self, k: &mut [f64]) -> Result<(), f64> {
        for p in 0..self.nf {
            let (op, od) = (self.off[p], self.off[p + 1] - 1);
            for q in op..od {
                let o = self.sym[q];
                let (a0, b0) = (o.a0 as usize, o.b0 as usize);
                let mut s = k[q];
                for t in 0..o.len as usize {
                    s -= k[a0 + t] * k[b0 + t];
                }
                k[q] = s / k[o.dj as usize];
            }
            let mut d = k[od];
            for &l in &k[op..od] {
                d -= l * l;
            }
            if d.is_nan() || d <= 0.0 {
                return Err(d);
            }
            k[od] = d.sqrt();
        }
        Ok(())
    }

    /// L·Lᵀ·x = `x` in place (positions), with L the factor [`Self::factor`] left in `k`.
    fn solve(&self, k: &[f64], x: &mut [f64]) {
        for p in 0..self.nf {
            let (f, op) = (self.first[p], self.off[p]);
            let n = p - f;
            let mut s = x[p];
            for (l, xq) in k[op..op + n].iter().zip(&x[f..p]) {
                s -= l * xq;
            }
            x[p] = s / k[op + n];
        }
        for p in (0..self.nf).rev() {
            let (f, op) = (self.first[p], self.off[p]);
            let n = p - f;
            let xp = x[p] / k[op + n];
            x[p] = xp;
            for (xq, l) in x[f..p].iter_mut().zip(&k[op..op + n]) {
                *xq -= l * xp;
            }
        }
    }
}

/// Adds permeance `g` at `st` to the skyline values `k`.
#[inline]
fn stamp(k: &mut [f64], st: Stamp, g: f64) {
    if st.da != REF {
        k[st.da] += g;
    }
    if st.db != REF {
        k[st.db] += g;
    }
    if st.ab != REF {
        k[st.ab] -= g;
    }
}

/// A [`Plan`] with the skyline indices of every branch of its pattern.
#[derive(Debug)]
struct Pattern {
    n_nodes: usize,
    /// Number of linear branches.
    n_linear: usize,
    /// (from, to) of the linear branches, then of the steel branches: the key.
    edges: Vec<(usize, usize)>,
    plan: Plan,
    /// Where each branch (in `edges` order) goes in the skyline values.
    stamps: Vec<Stamp>,
}

/// Patterns kept per thread ([`pattern`]).
const PATTERN_CACHE: usize = 8;

thread_local! {
    /// The last patterns planned on this thread, most recent first.
    static PATTERNS: RefCell<Vec<Rc<Pattern>>> = const { RefCell::new(Vec::new()) };
}

/// The plan of the branch pattern (`n_nodes`, the (from, to) of `linear` then of `steel`):
/// the pattern of a network changes only when an air-gap pair appears or disappears, so the
/// last [`PATTERN_CACHE`] plans of this thread are kept and one with the same pattern (compared
/// in full) is reused. The plan is a function of the pattern only, so reuse changes no bit.
fn pattern(n_nodes: usize, linear: &[(usize, usize, f64)], steel: &[SteelBranch]) -> Rc<Pattern> {
    let edges = || {
        linear
            .iter()
            .map(|&(a, b, _)| (a, b))
            .chain(steel.iter().map(|b| (b.from, b.to)))
    };
    let m = linear.len() + steel.len();
    PATTERNS.with(|cache| {
        let mut cache = cache.borrow_mut();
        let hit = cache.iter().position(|p| {
            p.n_nodes == n_nodes
                && p.n_linear == linear.len()
                && p.edges.len() == m
                && p.edges.iter().copied().eq(edges())
        });
        if let Some(i) = hit {
            let p = cache.remove(i);
            cache.insert(0, p.clone());
            return p;
        }
        let plan = Plan::new(n_nodes, edges());
        let stamps = edges().map(|(a, b)| plan.stamp_of(a, b)).collect();
        let p = Rc::new(Pattern {
            n_nodes,
            n_linear: linear.len(),
            edges: edges().collect(),
            plan,
            stamps,
        });
        cache.insert(0, p.clone());
        cache.truncate(PATTERN_CACHE);
        p
    })
}

/// Scratch memory of one network solve (allocated once, reused by every iteration).
#[derive(Debug)]
struct Work {
    pat: Rc<Pattern>,
    /// The steel-independent part of K (skyline values).
    klin: Vec<f64>,
    /// K or the tangent matrix, then its factor.
    k: Vec<f64>,
    /// Right-hand side / solution in positions.
    x: Vec<f64>,
    /// Node potentials.
    psi: Vec<f64>,
    /// Node flux balance of the residual check.
    res: Vec<f64>,
}

impl Work {
    /// Plans the pattern of `linear` and `steel` ([`pattern`]) and assembles the
    /// steel-independent part of K; [`Error::Singular`] for a non-finite permeance.
    fn new(
        n_nodes: usize,
        linear: &[(usize, usize, f64)],
        steel: &[SteelBranch],
    ) -> Result<Self, Error> {
        for &(a, b, g) in linear {
            check_permeance(a, b, g)?;
        }
        let pat = pattern(n_nodes, linear, steel);
        let mut klin = vec![0.0; pat.plan.len()];
        for (&(_, _, g), &st) in linear.iter().zip(&pat.stamps) {
            // negative permeances come only from interpolated faces (their element form is a
            // square), so the matrix stays positive definite; the factorisation checks it
            stamp(&mut klin, st, g);
        }
        Ok(Self {
            k: vec![0.0; pat.plan.len()],
            x: vec![0.0; pat.plan.nf],
            psi: vec![0.0; n_nodes],
            res: vec![0.0; n_nodes],
            pat,
            klin,
        })
    }

    /// Solves K·ψ = `inj` with K = the linear part plus the steel branches at permeances `gs`,
    /// into `self.psi` (the reference node at 0); [`Error::Singular`] if K is not positive
    /// definite or the solved equations' residual shows it near-singular.
    fn solve_nodal(
        &mut self,
        linear: &[(usize, usize, f64)],
        steel: &[SteelBranch],
        gs: &[f64],
        inj: &[f64],
    ) -> Result<(), Error> {
        let plan = &self.pat.plan;
        let nf = plan.nf;
        self.k.copy_from_slice(&self.klin);
        for ((b, &g), &st) in steel
            .iter()
            .zip(gs)
            .zip(&self.pat.stamps[self.pat.n_linear..])
        {
            check_permeance(b.from, b.to, g)?;
            stamp(&mut self.k, st, g);
        }
        for (v, &p) in plan.pos[..nf].iter().enumerate() {
            self.x[p] = inj[v];
        }
        plan.factor(&mut self.k).map_err(|pivot| Error::Singular {
            cause: Singularity::Pivot { pivot },
        })?;
        plan.solve(&self.k, &mut self.x);
        for (v, &p) in plan.pos[..nf].iter().enumerate() {
            self.psi[v] = self.x[p];
        }
        if let Some(reference) = self.psi.get_mut(nf) {
            *reference = 0.0;
        }
        let psi = &self.psi;
        // a near-singular matrix passes the factorisation with a tiny pivot: check the residual
        let scale = inj
            .iter()
            .fold(0.0f64, |m, x| m.max(x.abs()))
            .max(f64::MIN_POSITIVE);
        let res = &mut self.res;
        res.fill(0.0);
        for &(a, b, g) in linear {
            let f = g * (psi[a] - psi[b]);
            res[a] += f;
            res[b] -= f;
        }
        for (br, &g) in steel.iter().zip(gs) {
            let f = g * (psi[br.from] - psi[br.to]);
            res[br.from] += f;
            res[br.to] -= f;
        }
        let worst = (0..nf).fold(0.0f64, |m, i| m.max((res[i] - inj[i]).abs()));
        if worst.is_nan() || worst > 1e-8 * scale || psi.iter().any(|x| !x.is_finite()) {
            return Err(Error::Singular {
                cause: Singularity::Residual {
                    residual_wb: worst,
                    sources_wb: scale,
                },
            });
        }
        Ok(())
    }
}

/// [`Error::Singular`] for a non-finite permeance of branch `a`–`b`.
fn check_permeance(a: usize, b: usize, g: f64) -> Result<(), Error> {
    if g.is_finite() {
        Ok(())
    } else {
        Err(Error::Singular {
            cause: Singularity::Permeance {
                from: a,
                to: b,
                permeance: g,
            },
        })
    }
}

/// Solves K·ψ = inj with the last node as reference. `linear` holds (from, to, permeance).
pub fn solve_linear(
    n_nodes: usize,
    linear: &[(usize, usize, f64)],
    inj: &[f64],
) -> Result<Vec<f64>, Error> {
    let mut w = Work::new(n_nodes, linear, &[])?;
    w.solve_nodal(linear, &[], &[], inj)?;
    Ok(w.psi)
}

/// Per-branch state of the saturation iteration at the current x = ln μr.
#[derive(Debug, Clone, Copy, Default)]
struct SteelState {
    /// Permeance G [Wb/A].
    g: f64,
    /// MMF u [A].
    u: f64,
    /// Residual F = ln(μr(B)/μr).
    f: f64,
    /// ∂ln μr/∂|B| at B [1/T].
    dln: f64,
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
    let mut work = Work::new(n_nodes, linear, steel_branches)?;
    let mut gs = vec![0.0; ns];
    let mut st = vec![SteelState::default(); ns];
    let mut step = vec![0.0; ns];
    let mut omega = opts.damping;
    let mut newton = true;
    let mut prev = f64::INFINITY;
    let mut residual = f64::INFINITY;
    for iter in 1..=opts.max_iterations.max(1) {
        for ((g, b), m) in gs.iter_mut().zip(steel_branches).zip(&mu) {
            *g = b.element.permeance(*m);
        }
        work.solve_nodal(linear, steel_branches, &gs, inj)?;
        if steel.is_linear() {
            return Ok(Solved {
                psi: work.psi,
                mu_r: mu,
                iterations: 1,
                residual: 0.0,
            });
        }
        let psi = &work.psi;
        residual = 0.0;
        for (i, (b, m)) in steel_branches.iter().zip(&mu).enumerate() {
            let (g, u) = (gs[i], psi[b.from] - psi[b.to]);
            let (target, dln) = steel.mu_r_and_dln_mu_r_d_abs_b(g * u / b.element.area_m2);
            let f = (target / m).ln();
            st[i] = SteelState { g, u, f, dln };
            residual = residual.max(f.abs());
        }
        if !residual.is_finite() {
            return Err(Error::NonFinite {
                what: "steel permeability",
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
        if newton && newton_step(&mut work, steel_branches, &st, &mut step) {
            for (m, s) in mu.iter_mut().zip(&step) {
                *m *= s.exp();
            }
        } else {
            for (m, s) in mu.iter_mut().zip(&st) {
                *m *= (omega * s.f).exp();
            }
        }
    }
    Err(Error::NotConverged {
        iters: opts.max_iterations.max(1),
        residual,
    })
}

/// One Newton step δx on x = ln μr for F(x) = ln μr(B(x)) − x = 0 at the branch states `st`
/// (module doc): the nodal system with the steel at its differential permeances G_i/c_i,
/// right-hand side −Σ e_i·Φ_i·F_i/c_i, factorised over the same envelope, then
/// δx_i = (F_i + s_i·G_i·δu_i)/c_i. Writes δx into `step`; `false` (use the fixed point
/// instead) if the tangent is not positive definite or the step not finite.
fn newton_step(
    work: &mut Work,
    branches: &[SteelBranch],
    st: &[SteelState],
    step: &mut [f64],
) -> bool {
    let plan = &work.pat.plan;
    let stamps = &work.pat.stamps[work.pat.n_linear..];
    work.k.copy_from_slice(&work.klin);
    work.x.fill(0.0);
    for ((b, s), &stp) in branches.iter().zip(st).zip(stamps) {
        let phi = s.g * s.u;
        // c = 1 − ∂ln μr/∂ln|B| = 1 − s·Φ with s = ∂ln μr/∂|B|·sign(B)/A
        let c = 1.0 - s.dln * (phi / b.element.area_m2).abs();
        if !(c > 0.0 && c.is_finite()) {
            return false;
        }
        stamp(&mut work.k, stp, s.g / c);
        let r = -phi * s.f / c;
        let (pa, pb) = (plan.pos[b.from], plan.pos[b.to]);
        if pa != REF {
            work.x[pa] += r;
        }
        if pb != REF {
            work.x[pb] -= r;
        }
    }
    if plan.factor(&mut work.k).is_err() {
        return false;
    }
    plan.solve(&work.k, &mut work.x);
    let at = |v: usize| match plan.pos[v] {
        REF => 0.0,
        p => work.x[p],
    };
    let mut finite = true;
    for ((d, b), s) in step.iter_mut().zip(branches).zip(st) {
        let area = b.element.area_m2;
        let bt = s.g * s.u / area;
        let c = 1.0 - s.dln * bt.abs();
        let slope_g = s.dln * bt.signum() * s.g / area;
        *d = (s.f + slope_g * (at(b.from) - at(b.to))) / c;
        finite &= d.is_finite();
    }
    finite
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

    /// Linear branches, steel branches, injections.
    type Network = (Vec<(usize, usize, f64)>, Vec<SteelBranch>, Vec<f64>);

    /// A ring of 8 free nodes (air permeances between neighbours and across) with steel
    /// branches to the reference node 8 and along two chords, driven hard enough to saturate.
    fn ring() -> Network {
        let n = 8;
        let mut linear = Vec::new();
        for k in 0..n {
            linear.push((k, (k + 1) % n, 2e-8 * (1.0 + 0.1 * k as f64)));
            linear.push((k, (k + 3) % n, 5e-9));
        }
        let element = crate::geometry::SteelElement {
            area_m2: 1e-4,
            length_m: 0.02,
        };
        let mut steel = Vec::new();
        for (from, to) in [(0, 8), (2, 8), (5, 8), (1, 4), (3, 6), (7, 8)] {
            steel.push(SteelBranch {
                kind: crate::network::BranchKind::Core(from),
                from,
                to,
                element,
            });
        }
        let mut inj = vec![0.0; n + 1];
        inj[1] = 1.6e-4;
        inj[6] = -1.1e-4;
        inj[8] = -0.5e-4;
        (linear, steel, inj)
    }

    /// F(x) = ln μr(B(x)) − x of the ring at x = ln μr (and the branch states).
    fn residual_at(x: &[f64]) -> (Vec<f64>, Work, Vec<SteelState>) {
        let (linear, steel, inj) = ring();
        let law = Steel::aisi_430();
        let mut w = Work::new(9, &linear, &steel).unwrap();
        let gs: Vec<f64> = steel
            .iter()
            .zip(x)
            .map(|(b, x)| b.element.permeance(x.exp()))
            .collect();
        w.solve_nodal(&linear, &steel, &gs, &inj).unwrap();
        let mut f = Vec::new();
        let mut st = Vec::new();
        for (i, b) in steel.iter().enumerate() {
            let u = w.psi[b.from] - w.psi[b.to];
            let (mu, dln) = law.mu_r_and_dln_mu_r_d_abs_b(gs[i] * u / b.element.area_m2);
            f.push(mu.ln() - x[i]);
            st.push(SteelState {
                g: gs[i],
                u,
                f: f[i],
                dln,
            });
        }
        (f, w, st)
    }

    #[test]
    fn newton_step_solves_the_finite_difference_jacobian() {
        // the tangent nodal solve gives the same δx as J·δx = −F with J from central differences
        // of F (no Eᵀ·K⁻¹·E anywhere)
        let (_, steel, _) = ring();
        let ns = steel.len();
        let x0: Vec<f64> = (0..ns).map(|i| (300.0 + 40.0 * i as f64).ln()).collect();
        let (f0, mut w, st) = residual_at(&x0);
        assert!(f0.iter().any(|f| f.abs() > 0.1), "not saturating: {f0:?}");
        let mut step = vec![0.0; ns];
        assert!(newton_step(&mut w, &steel, &st, &mut step));
        let h = 1e-6;
        let mut jac = vec![0.0; ns * ns];
        for j in 0..ns {
            let (mut xp, mut xm) = (x0.clone(), x0.clone());
            xp[j] += h;
            xm[j] -= h;
            let (fp, fm) = (residual_at(&xp).0, residual_at(&xm).0);
            for i in 0..ns {
                jac[i * ns + j] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        // Gaussian elimination with partial pivoting on J·δ = −F
        let mut b: Vec<f64> = f0.iter().map(|f| -f).collect();
        for c in 0..ns {
            let p = (c..ns)
                .max_by(|&i, &j| jac[i * ns + c].abs().total_cmp(&jac[j * ns + c].abs()))
                .unwrap();
            for j in 0..ns {
                jac.swap(c * ns + j, p * ns + j);
            }
            b.swap(c, p);
            for i in c + 1..ns {
                let r = jac[i * ns + c] / jac[c * ns + c];
                for j in c..ns {
                    jac[i * ns + j] -= r * jac[c * ns + j];
                }
                b[i] -= r * b[c];
            }
        }
        for c in (0..ns).rev() {
            let s: f64 = (c + 1..ns).map(|j| jac[c * ns + j] * b[j]).sum();
            b[c] = (b[c] - s) / jac[c * ns + c];
        }
        for (got, want) in step.iter().zip(&b) {
            assert!(
                (got - want).abs() < 1e-6 * want.abs().max(1e-3),
                "{step:?} vs {b:?}"
            );
        }
    }

    #[test]
    fn saturating_ring_converges_and_reused_patterns_give_the_same_bits() {
        let (linear, steel, inj) = ring();
        let law = Steel::aisi_430();
        let opts = SolveOptions::default();
        let a = solve_network(9, &linear, &steel, &law, &inj, &opts, None).unwrap();
        assert!(a.residual < opts.tolerance && a.iterations < 12, "{a:?}");
        // μr is the law at the solved B on every branch
        for (b, mu) in steel.iter().zip(&a.mu_r) {
            let bt = b.element.permeance(*mu) * (a.psi[b.from] - a.psi[b.to]) / b.element.area_m2;
            assert!((law.relative_permeability(bt) / mu).ln().abs() < 1e-10);
        }
        // other patterns in between (evicting nothing and everything), then the first again
        for extra in [1, PATTERN_CACHE + 1] {
            for e in 0..extra {
                let mut other = linear.clone();
                other.push((e % 8, (e + 4) % 8, 1e-9));
                solve_network(9, &other, &steel, &law, &inj, &opts, None).unwrap();
            }
            let again = solve_network(9, &linear, &steel, &law, &inj, &opts, None).unwrap();
            assert_eq!(a, again);
        }
    }

    #[test]
    fn non_finite_permeance_is_singular() {
        let (mut linear, steel, inj) = ring();
        linear[3].2 = f64::NAN;
        let law = Steel::aisi_430();
        let e = solve_network(
            9,
            &linear,
            &steel,
            &law,
            &inj,
            &SolveOptions::default(),
            None,
        )
        .unwrap_err();
        assert!(matches!(e, Error::Singular { .. }), "{e}");
    }
}
