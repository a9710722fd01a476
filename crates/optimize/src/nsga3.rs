//! NSGA-III environmental selection (Deb & Jain 2014, "An evolutionary many-objective
//! optimization algorithm using reference-point-based nondominated sorting approach, part I",
//! IEEE TEVC 18(4), §IV): reference directions on the unit simplex (Das & Dennis 1998),
//! normalisation by the ideal point and the intercepts of the extreme points' hyperplane, and
//! niching on the reference lines.

use crate::rng::Rng;
use crate::sort::Evaluation;

/// Das–Dennis reference directions: every point of the unit simplex in `m` dimensions whose
/// coordinates are multiples of 1/p; C(p + m − 1, m − 1) of them, in lexicographic order.
pub fn das_dennis(m: usize, p: usize) -> Vec<Vec<f64>> {
    fn rec(m: usize, left: usize, p: usize, cur: &mut Vec<f64>, out: &mut Vec<Vec<f64>>) {
        if cur.len() == m - 1 {
            cur.push(left as f64 / p as f64);
            out.push(cur.clone());
            cur.pop();
            return;
        }
        for k in 0..=left {
            cur.push(k as f64 / p as f64);
            rec(m, left - k, p, cur, out);
            cur.pop();
        }
    }
    let mut out = Vec::new();
    if m == 0 || p == 0 {
        return out;
    }
    rec(m, p, p, &mut Vec::new(), &mut out);
    out
}

/// The largest number of divisions p ≥ 1 with at most `population` directions in `m`
/// objectives (1 if even p = 1 gives more).
pub fn divisions_for(m: usize, population: usize) -> usize {
    let count = |p: usize| -> u128 {
        // C(p + m − 1, m − 1)
        let mut c: u128 = 1;
        for i in 1..m as u128 {
            c = c * (p as u128 + i) / i;
        }
        c
    };
    let mut p = 1;
    while p < 10_000 && count(p + 1) <= population as u128 {
        p += 1;
    }
    p
}

/// Chooses `n` members of `evals` (whose sorted `fronts` are given): whole fronts while they
/// fit, then the last front's members by niching (§IV-E). Returns the chosen indices.
pub fn select(
    evals: &[Evaluation],
    fronts: &[Vec<usize>],
    n: usize,
    refs: &[Vec<f64>],
    rng: &mut Rng,
) -> Vec<usize> {
    let mut chosen: Vec<usize> = Vec::with_capacity(n);
    let mut last: &[usize] = &[];
    for f in fronts {
        if chosen.len() + f.len() <= n {
            chosen.extend_from_slice(f);
            if chosen.len() == n {
                return chosen;
            }
        } else {
            last = f;
            break;
        }
    }
    if last.is_empty() {
        return chosen;
    }
    let k = n - chosen.len();
    // an infeasible last front has one violation for all: take its members in index order
    if !evals[last[0]].is_feasible() {
        chosen.extend_from_slice(&last[..k]);
        return chosen;
    }
    let s: Vec<usize> = chosen.iter().chain(last).copied().collect();
    let normed = normalise(evals, &s);
    // association: nearest reference line by perpendicular distance
    let units: Vec<Vec<f64>> = refs
        .iter()
        .map(|w| {
            let l = w.iter().map(|x| x * x).sum::<f64>().sqrt();
            w.iter().map(|x| x / l).collect()
        })
        .collect();
    let assoc: Vec<(usize, f64)> = normed
        .iter()
        .map(|f| {
            units
                .iter()
                .enumerate()
                .map(|(j, w)| {
                    let dot: f64 = f.iter().zip(w).map(|(a, b)| a * b).sum();
                    let d2: f64 = f.iter().zip(w).map(|(a, b)| (a - dot * b).powi(2)).sum();
                    (j, d2.max(0.0).sqrt())
                })
                .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a })
        })
        .collect();
    let mut niche = vec![0usize; refs.len()];
    for a in &assoc[..chosen.len()] {
        niche[a.0] += 1;
    }
    let offset = chosen.len();
    let mut pool: Vec<Vec<usize>> = vec![Vec::new(); refs.len()];
    for (i, a) in assoc[offset..].iter().enumerate() {
        pool[a.0].push(i);
    }
    let mut open = vec![true; refs.len()];
    let mut taken = 0;
    while taken < k {
        let min = (0..refs.len())
            .filter(|&j| open[j])
            .map(|j| niche[j])
            .min()
            .expect("an open reference line remains while members remain");
        let ties: Vec<usize> = (0..refs.len())
            .filter(|&j| open[j] && niche[j] == min)
            .collect();
        let j = ties[rng.below(ties.len())];
        if pool[j].is_empty() {
            open[j] = false;
            continue;
        }
        let pick = if niche[j] == 0 {
            // the nearest to the line
            (0..pool[j].len())
                .min_by(|&a, &b| {
                    assoc[offset + pool[j][a]]
                        .1
                        .total_cmp(&assoc[offset + pool[j][b]].1)
                })
                .expect("non-empty")
        } else {
            rng.below(pool[j].len())
        };
        let i = pool[j].remove(pick);
        chosen.push(last[i]);
        niche[j] += 1;
        taken += 1;
    }
    chosen
}

/// Normalised objectives of members `s` (§IV-C): translated by the ideal point, divided by
/// the intercepts of the hyperplane through the extreme points (the minimisers of the
/// achievement scalarising function along each axis); where that plane is degenerate, by the
/// largest translated value per objective.
fn normalise(evals: &[Evaluation], s: &[usize]) -> Vec<Vec<f64>> {
    let m = evals[s[0]].objectives.len();
    let ideal: Vec<f64> = (0..m)
        .map(|j| {
            s.iter()
                .map(|&i| evals[i].objectives[j])
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    let tr: Vec<Vec<f64>> = s
        .iter()
        .map(|&i| {
            evals[i]
                .objectives
                .iter()
                .zip(&ideal)
                .map(|(f, z)| f - z)
                .collect()
        })
        .collect();
    let extremes: Vec<&Vec<f64>> = (0..m)
        .map(|ax| {
            let asf = |f: &Vec<f64>| {
                (0..m)
                    .map(|j| f[j] / if j == ax { 1.0 } else { 1e-6 })
                    .fold(f64::NEG_INFINITY, f64::max)
            };
            tr.iter()
                .min_by(|a, b| asf(a).total_cmp(&asf(b)))
                .expect("non-empty")
        })
        .collect();
    let worst: Vec<f64> = (0..m)
        .map(|j| tr.iter().map(|f| f[j]).fold(0.0, f64::max))
        .collect();
    let mut intercepts = plane_intercepts(&extremes).unwrap_or_else(|| worst.clone());
    for (a, w) in intercepts.iter_mut().zip(&worst) {
        if !(a.is_finite() && *a > 1e-10) {
            *a = *w;
        }
        if *a <= 1e-10 {
            *a = 1.0;
        }
    }
    tr.into_iter()
        .map(|f| f.iter().zip(&intercepts).map(|(x, a)| x / a).collect())
        .collect()
}

/// Intercepts a_j of the hyperplane Σ_j x_j/a_j = 1 through the m points (Gaussian elimination
/// with partial pivoting on E·b = 1, a_j = 1/b_j); `None` when singular or an intercept is
/// not positive.
fn plane_intercepts(pts: &[&Vec<f64>]) -> Option<Vec<f64>> {
    let m = pts.len();
    let mut a: Vec<Vec<f64>> = pts
        .iter()
        .map(|p| {
            let mut r = p.to_vec();
            r.push(1.0);
            r
        })
        .collect();
    for c in 0..m {
        let piv = (c..m).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[piv][c].abs() < 1e-12 {
            return None;
        }
        a.swap(c, piv);
        for r in 0..m {
            if r != c {
                let f = a[r][c] / a[c][c];
                let pivot_row = a[c].clone();
                for (x, p) in a[r].iter_mut().zip(&pivot_row).skip(c) {
                    *x -= f * p;
                }
            }
        }
    }
    let b: Vec<f64> = (0..m).map(|i| a[i][m] / a[i][i]).collect();
    b.iter()
        .all(|x| *x > 0.0)
        .then(|| b.iter().map(|x| 1.0 / x).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn das_dennis_counts_and_simplex() {
        let r = das_dennis(3, 4);
        assert_eq!(r.len(), 15); // C(6, 2)
        assert!(r
            .iter()
            .all(|w| (w.iter().sum::<f64>() - 1.0).abs() < 1e-12));
        assert_eq!(das_dennis(2, 3).len(), 4);
        assert_eq!(divisions_for(3, 100), 12); // C(14,2) = 91, C(15,2) = 105
        assert_eq!(divisions_for(3, 91), 12);
    }

    #[test]
    fn intercepts_of_a_known_plane() {
        // x/2 + y/4 + z/5 = 1 through its axis points
        let p = [
            vec![2.0, 0.0, 0.0],
            vec![0.0, 4.0, 0.0],
            vec![0.0, 0.0, 5.0],
        ];
        let a = plane_intercepts(&p.iter().collect::<Vec<_>>()).unwrap();
        for (x, y) in a.iter().zip([2.0, 4.0, 5.0]) {
            assert!((x - y).abs() < 1e-12);
        }
    }

    #[test]
    fn niching_spreads_a_front_over_the_lines() {
        // 3 clusters of a linear 2-D front near directions (1,0), (0.5,0.5), (0,1); choose 3:
        // one from each cluster
        let mut evals = Vec::new();
        for c in [[0.0, 1.0], [0.5, 0.5], [1.0, 0.0]] {
            for e in [0.0, 0.01, 0.02] {
                evals.push(Evaluation::feasible(vec![c[0] + e, c[1] - e]));
            }
        }
        let fronts = crate::sort::non_dominated_sort(&evals);
        assert_eq!(fronts.len(), 1);
        let refs = das_dennis(2, 2);
        let got = select(&evals, &fronts, 3, &refs, &mut Rng::new(1));
        let mut clusters: Vec<usize> = got.iter().map(|i| i / 3).collect();
        clusters.sort();
        assert_eq!(clusters, vec![0, 1, 2]);
    }
}
