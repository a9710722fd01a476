//! Constrained domination, the fast non-dominated sort and the crowding distance (Deb, Pratap,
//! Agarwal & Meyarivan 2002, "A fast and elitist multiobjective genetic algorithm: NSGA-II",
//! IEEE TEVC 6(2), §III-A, §III-B and §IV for constraints).
//!
//! Every objective is minimised. An evaluation is feasible when its total constraint
//! violation is 0.

/// What one evaluation gave: objectives (minimised) and the total constraint violation
/// Σ max(0, g_j) (0: feasible; +∞: the evaluation failed).
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Objective values, all minimised.
    pub objectives: Vec<f64>,
    /// Total constraint violation ≥ 0.
    pub violation: f64,
}

impl Evaluation {
    /// A feasible evaluation.
    pub fn feasible(objectives: Vec<f64>) -> Self {
        Self {
            objectives,
            violation: 0.0,
        }
    }

    /// From objectives and constraint values g_j (g_j ≤ 0 satisfied): violation Σ max(0, g_j).
    /// A NaN objective or constraint makes the evaluation a failure (violation +∞).
    pub fn constrained(objectives: Vec<f64>, constraints: &[f64]) -> Self {
        let bad = objectives.iter().chain(constraints).any(|v| v.is_nan());
        let violation = if bad {
            f64::INFINITY
        } else {
            constraints.iter().map(|g| g.max(0.0)).sum()
        };
        Self {
            objectives,
            violation,
        }
    }

    /// A failed evaluation of `n_obj` objectives: infeasible beyond any other.
    pub fn failed(n_obj: usize) -> Self {
        Self {
            objectives: vec![f64::INFINITY; n_obj],
            violation: f64::INFINITY,
        }
    }

    /// Violation 0.
    pub fn is_feasible(&self) -> bool {
        self.violation == 0.0
    }
}

/// Pareto domination of minimised objectives: a ≤ b everywhere and < somewhere.
pub fn pareto_dominates(a: &[f64], b: &[f64]) -> bool {
    let mut strictly = false;
    for (x, y) in a.iter().zip(b) {
        if x > y {
            return false;
        }
        strictly |= x < y;
    }
    strictly
}

/// Deb's constrained domination: a feasible evaluation beats an infeasible one; of two
/// infeasible ones the smaller violation wins; of two feasible ones Pareto domination decides.
pub fn constrained_dominates(a: &Evaluation, b: &Evaluation) -> bool {
    match (a.is_feasible(), b.is_feasible()) {
        (true, false) => true,
        (false, true) => false,
        (false, false) => a.violation < b.violation,
        (true, true) => pareto_dominates(&a.objectives, &b.objectives),
    }
}

/// The fast non-dominated sort under [`constrained_dominates`]: the fronts, best first, each a
/// list of indices in increasing order. O(M·n²).
pub fn non_dominated_sort(evals: &[Evaluation]) -> Vec<Vec<usize>> {
    let n = evals.len();
    let mut dominated_by = vec![0usize; n];
    let mut dominates: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in 0..n {
        for j in i + 1..n {
            if constrained_dominates(&evals[i], &evals[j]) {
                dominates[i].push(j);
                dominated_by[j] += 1;
            } else if constrained_dominates(&evals[j], &evals[i]) {
                dominates[j].push(i);
                dominated_by[i] += 1;
            }
        }
    }
    let mut fronts = Vec::new();
    let mut current: Vec<usize> = (0..n).filter(|&i| dominated_by[i] == 0).collect();
    while !current.is_empty() {
        let mut next = Vec::new();
        for &i in &current {
            for &j in &dominates[i] {
                dominated_by[j] -= 1;
                if dominated_by[j] == 0 {
                    next.push(j);
                }
            }
        }
        next.sort_unstable();
        fronts.push(current);
        current = next;
    }
    fronts
}

/// Indices of the points that no other point Pareto-dominates, duplicates kept once (the
/// first), in increasing order: sorted lexicographically, each point is compared with the
/// kept ones only, O(n·k) for k kept.
pub fn pareto_filter(points: &[Vec<f64>]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    let lex = |a: &Vec<f64>, b: &Vec<f64>| {
        a.iter()
            .zip(b)
            .map(|(x, y)| x.total_cmp(y))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    };
    order.sort_by(|&a, &b| lex(&points[a], &points[b]).then(a.cmp(&b)));
    let mut kept: Vec<usize> = Vec::new();
    for i in order {
        // a point can only be dominated by (or equal to) a lexicographically earlier one
        if !kept
            .iter()
            .any(|&k| points[k] == points[i] || pareto_dominates(&points[k], &points[i]))
        {
            kept.push(i);
        }
    }
    kept.sort_unstable();
    kept
}

/// Rank (0 = first front) of each evaluation.
pub fn ranks(fronts: &[Vec<usize>], n: usize) -> Vec<usize> {
    let mut r = vec![usize::MAX; n];
    for (k, f) in fronts.iter().enumerate() {
        for &i in f {
            r[i] = k;
        }
    }
    r
}

/// Crowding distance of the members `front` of `evals` (aligned with `front`): per objective,
/// sorted by it, the boundary members get +∞ and the others the gap between their neighbours
/// divided by the objective's range; summed over objectives (NSGA-II §III-B). Ties in an
/// objective are broken by index, so the result does not depend on the order of `front`.
pub fn crowding_distance(evals: &[Evaluation], front: &[usize]) -> Vec<f64> {
    let n = front.len();
    let mut d = vec![0.0; n];
    if n <= 2 {
        return vec![f64::INFINITY; n];
    }
    let m = evals[front[0]].objectives.len();
    let mut order: Vec<usize> = (0..n).collect();
    for k in 0..m {
        let f = |i: usize| evals[front[i]].objectives[k];
        order.sort_by(|&a, &b| f(a).total_cmp(&f(b)).then(front[a].cmp(&front[b])));
        let (lo, hi) = (f(order[0]), f(order[n - 1]));
        d[order[0]] = f64::INFINITY;
        d[order[n - 1]] = f64::INFINITY;
        let range = hi - lo;
        if !(range > 0.0 && range.is_finite()) {
            continue;
        }
        for w in 1..n - 1 {
            d[order[w]] += (f(order[w + 1]) - f(order[w - 1])) / range;
        }
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(o: &[f64]) -> Evaluation {
        Evaluation::feasible(o.to_vec())
    }

    #[test]
    fn sort_finds_the_hand_computed_fronts() {
        // (1,4) (2,2) (4,1) are mutually non-dominated; (3,3) is beaten by (2,2) only;
        // (4,4) by all of those; (2,5) by (1,4)
        let e = [
            ev(&[3.0, 3.0]),
            ev(&[1.0, 4.0]),
            ev(&[4.0, 4.0]),
            ev(&[2.0, 2.0]),
            ev(&[4.0, 1.0]),
            ev(&[2.0, 5.0]),
        ];
        let f = non_dominated_sort(&e);
        assert_eq!(f, vec![vec![1, 3, 4], vec![0, 5], vec![2]]);
        assert_eq!(ranks(&f, 6), vec![1, 0, 2, 0, 0, 1]);
        let pts: Vec<Vec<f64>> = e.iter().map(|x| x.objectives.clone()).collect();
        assert_eq!(pareto_filter(&pts), vec![1, 3, 4]);
        let dup = vec![vec![1.0, 1.0], vec![1.0, 1.0], vec![0.0, 2.0]];
        assert_eq!(pareto_filter(&dup), vec![0, 2]);
    }

    #[test]
    fn feasibility_comes_first_then_the_smaller_violation() {
        let good = ev(&[10.0, 10.0]);
        let mut bad = ev(&[0.0, 0.0]);
        bad.violation = 0.5;
        let mut worse = ev(&[-1.0, -1.0]);
        worse.violation = 2.0;
        let failed = Evaluation::failed(2);
        assert!(constrained_dominates(&good, &bad));
        assert!(!constrained_dominates(&bad, &good));
        assert!(constrained_dominates(&bad, &worse));
        assert!(constrained_dominates(&worse, &failed));
        let f = non_dominated_sort(&[failed, worse, bad, good]);
        assert_eq!(f, vec![vec![3], vec![2], vec![1], vec![0]]);
        assert_eq!(
            Evaluation::constrained(vec![1.0], &[-1.0, 0.25, 0.5]).violation,
            0.75
        );
        assert!(Evaluation::constrained(vec![f64::NAN], &[])
            .violation
            .is_infinite());
    }

    #[test]
    fn crowding_of_a_hand_computed_front() {
        // a line f2 = 4 - f1 at f1 = 0, 1, 3, 4: ranges 4 and 4
        let e = [
            ev(&[0.0, 4.0]),
            ev(&[3.0, 1.0]),
            ev(&[1.0, 3.0]),
            ev(&[4.0, 0.0]),
        ];
        let d = crowding_distance(&e, &[0, 1, 2, 3]);
        assert!(d[0].is_infinite() && d[3].is_infinite());
        // member (1,3): neighbours f1 0 and 3, f2 4 and 1: 3/4 + 3/4
        assert_eq!(d[2], 1.5);
        // member (3,1): neighbours f1 1 and 4, f2 3 and 0
        assert_eq!(d[1], 1.5);
        assert_eq!(crowding_distance(&e, &[0, 1]), vec![f64::INFINITY; 2]);
    }
}
