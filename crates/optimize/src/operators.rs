//! Variation operators: simulated binary crossover (SBX; Deb & Agrawal 1995, "Simulated binary
//! crossover for continuous search space", Complex Systems 9) and polynomial mutation (Deb &
//! Goyal 1996), both in the bounded form of Deb's NSGA-II reference code; for choices, uniform
//! crossover and a uniform redraw. Integer variables vary as reals and are snapped back to
//! their step ([`Variable::repair`]).

use crate::rng::Rng;
use crate::variable::Variable;

/// Operator settings (defaults as in Deb's NSGA-II code and pymoo).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Operators {
    /// Probability that a pair of parents is crossed (default 0.9).
    pub crossover_prob: f64,
    /// SBX distribution index η_c (default 15; larger: children nearer their parents).
    pub crossover_eta: f64,
    /// Per-variable mutation probability (default `None`: 1/number of variables).
    pub mutation_prob: Option<f64>,
    /// Polynomial-mutation distribution index η_m (default 20).
    pub mutation_eta: f64,
}

impl Default for Operators {
    fn default() -> Self {
        Self {
            crossover_prob: 0.9,
            crossover_eta: 15.0,
            mutation_prob: None,
            mutation_eta: 20.0,
        }
    }
}

/// The spread factor β_q of SBX for a uniform draw `u`, with α = 2 − β^−(η+1) bounding the
/// child inside the variable's range.
fn sbx_beta_q(u: f64, beta: f64, eta: f64) -> f64 {
    let alpha = 2.0 - beta.powf(-(eta + 1.0));
    if u <= 1.0 / alpha {
        (u * alpha).powf(1.0 / (eta + 1.0))
    } else {
        (1.0 / (2.0 - u * alpha)).powf(1.0 / (eta + 1.0))
    }
}

/// Two children of parents `a` and `b` (each variable crossed with probability 1/2 when the
/// pair is crossed).
pub fn crossover(
    vars: &[Variable],
    a: &[f64],
    b: &[f64],
    o: &Operators,
    rng: &mut Rng,
) -> (Vec<f64>, Vec<f64>) {
    let (mut c1, mut c2) = (a.to_vec(), b.to_vec());
    if rng.next_f64() >= o.crossover_prob {
        return (c1, c2);
    }
    for (i, v) in vars.iter().enumerate() {
        let swap_or_cross = rng.next_f64() < 0.5;
        match v {
            Variable::Choice { .. } => {
                if swap_or_cross {
                    std::mem::swap(&mut c1[i], &mut c2[i]);
                }
            }
            _ => {
                let u = rng.next_f64();
                let flip = rng.next_f64() < 0.5;
                let (lo, hi) = v.range();
                let (y1, y2) = (a[i].min(b[i]), a[i].max(b[i]));
                if !swap_or_cross || y2 - y1 <= 1e-14 * (hi - lo).max(1e-300) {
                    continue;
                }
                let eta = o.crossover_eta;
                let bq1 = sbx_beta_q(u, 1.0 + 2.0 * (y1 - lo) / (y2 - y1), eta);
                let bq2 = sbx_beta_q(u, 1.0 + 2.0 * (hi - y2) / (y2 - y1), eta);
                let x1 = v.repair(0.5 * ((y1 + y2) - bq1 * (y2 - y1)));
                let x2 = v.repair(0.5 * ((y1 + y2) + bq2 * (y2 - y1)));
                (c1[i], c2[i]) = if flip { (x2, x1) } else { (x1, x2) };
            }
        }
    }
    (c1, c2)
}

/// Mutates `x` in place: each variable with probability p_m (polynomial mutation; a choice is
/// redrawn uniformly among the others).
pub fn mutate(vars: &[Variable], x: &mut [f64], o: &Operators, rng: &mut Rng) {
    let pm = o.mutation_prob.unwrap_or(1.0 / vars.len().max(1) as f64);
    for (i, v) in vars.iter().enumerate() {
        let hit = rng.next_f64() < pm;
        let u = rng.next_f64();
        if !hit {
            continue;
        }
        match *v {
            Variable::Choice { count } => {
                if count > 1 {
                    let k = ((u * (count - 1) as f64) as usize).min(count - 2);
                    let cur = x[i] as usize;
                    x[i] = (if k >= cur { k + 1 } else { k }) as f64;
                }
            }
            _ => {
                let (lo, hi) = v.range();
                if hi <= lo {
                    continue;
                }
                let y = x[i];
                let (d1, d2) = ((y - lo) / (hi - lo), (hi - y) / (hi - lo));
                let pow = 1.0 / (o.mutation_eta + 1.0);
                let dq = if u < 0.5 {
                    let val = 2.0 * u + (1.0 - 2.0 * u) * (1.0 - d1).powf(o.mutation_eta + 1.0);
                    val.powf(pow) - 1.0
                } else {
                    let val =
                        2.0 * (1.0 - u) + 2.0 * (u - 0.5) * (1.0 - d2).powf(o.mutation_eta + 1.0);
                    1.0 - val.powf(pow)
                };
                x[i] = v.repair(y + dq * (hi - lo));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sbx_children_stay_in_bounds_and_contract_as_often_as_they_expand() {
        // SBX: the children's spread β = |c1 − c2|/|p1 − p2| has P(β < 1) = 1/2 (the
        // polynomial density is split equally between contraction and expansion), and a
        // crossed pair keeps the parents' mean (here far from the bounds, β_q is symmetric)
        let vars = [Variable::Real {
            lo: -100.0,
            hi: 100.0,
        }];
        let o = Operators {
            crossover_prob: 1.0,
            ..Default::default()
        };
        let mut rng = Rng::new(9);
        let (mut contracted, mut crossed) = (0usize, 0usize);
        for _ in 0..20_000 {
            let (c1, c2) = crossover(&vars, &[-1.0], &[1.0], &o, &mut rng);
            assert!(c1[0].abs() <= 100.0 && c2[0].abs() <= 100.0);
            assert!((c1[0] + c2[0]).abs() < 1e-12);
            if c1[0].abs() != 1.0 {
                crossed += 1;
                contracted += ((c1[0] - c2[0]).abs() < 2.0) as usize;
            }
        }
        // half the variables are crossed; sd of the fraction 1/(2 sqrt(10^4)) = 0.005
        assert!((crossed as f64 / 20_000.0 - 0.5).abs() < 0.025);
        let f = contracted as f64 / crossed as f64;
        assert!((f - 0.5).abs() < 0.025, "{f}");
    }

    #[test]
    fn mutation_respects_bounds_steps_and_choices() {
        let vars = [
            Variable::Real { lo: 0.0, hi: 1.0 },
            Variable::Integer {
                lo: 2,
                hi: 12,
                step: 2,
            },
            Variable::Choice { count: 3 },
        ];
        let o = Operators {
            mutation_prob: Some(1.0),
            ..Default::default()
        };
        let mut rng = Rng::new(4);
        for _ in 0..5000 {
            let mut x = vec![0.999, 12.0, 1.0];
            mutate(&vars, &mut x, &o, &mut rng);
            assert!((0.0..=1.0).contains(&x[0]));
            assert!(x[1] >= 2.0 && x[1] <= 12.0 && x[1] % 2.0 == 0.0);
            assert!(
                x[2] == 0.0 || x[2] == 2.0,
                "a choice mutates to another one"
            );
        }
    }
}
