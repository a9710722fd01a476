//! Decision variables: continuous, integer on a step, and choices. A design is a `Vec<f64>`
//! with one gene per variable: the value itself (continuous and integer variables) or the index
//! of the choice.

use crate::error::Error;
use crate::rng::Rng;

/// One decision variable.
#[derive(Debug, Clone, PartialEq)]
pub enum Variable {
    /// A real in [lo, hi].
    Real {
        /// Lower bound.
        lo: f64,
        /// Upper bound (> lo).
        hi: f64,
    },
    /// An integer lo, lo + step, …, ≤ hi (e.g. an even pole count: lo = 2, step = 2).
    Integer {
        /// Lower bound.
        lo: i64,
        /// Upper bound (≥ lo).
        hi: i64,
        /// Step (≥ 1).
        step: i64,
    },
    /// One of `count` choices (gene: the index 0..count).
    Choice {
        /// Number of choices (≥ 1).
        count: usize,
    },
}

impl Variable {
    /// Checks the bounds (`index` names the variable in the error).
    pub fn validate(&self, index: usize) -> Result<(), Error> {
        let bad = |why: String| Err(Error::Variable { index, why });
        match *self {
            Variable::Real { lo, hi } => {
                if !(lo.is_finite() && hi.is_finite()) {
                    return bad(format!("bounds must be finite, got [{lo}, {hi}]"));
                }
                if lo >= hi {
                    return bad(format!("empty or reversed bounds [{lo}, {hi}]"));
                }
            }
            Variable::Integer { lo, hi, step } => {
                if step < 1 {
                    return bad(format!("step must be >= 1, got {step}"));
                }
                if lo > hi {
                    return bad(format!("reversed bounds [{lo}, {hi}]"));
                }
            }
            Variable::Choice { count } => {
                if count == 0 {
                    return bad("no choices".into());
                }
            }
        }
        Ok(())
    }

    /// The gene's range as reals [lo, hi] (choices: [0, count − 1]).
    pub fn range(&self) -> (f64, f64) {
        match *self {
            Variable::Real { lo, hi } => (lo, hi),
            Variable::Integer { lo, hi, step } => {
                (lo as f64, (lo + (hi - lo) / step * step) as f64)
            }
            Variable::Choice { count } => (0.0, (count - 1) as f64),
        }
    }

    /// The nearest allowed value to `x`, clamped into the range.
    pub fn repair(&self, x: f64) -> f64 {
        let (lo, hi) = self.range();
        let x = if x.is_nan() { lo } else { x.clamp(lo, hi) };
        match *self {
            Variable::Real { .. } => x,
            Variable::Integer { step, .. } => {
                let k = ((x - lo) / step as f64).round();
                (lo + k * step as f64).min(hi)
            }
            Variable::Choice { .. } => x.round(),
        }
    }

    /// Number of distinct values (`None`: continuous).
    pub fn levels(&self) -> Option<u64> {
        match *self {
            Variable::Real { .. } => None,
            Variable::Integer { lo, hi, step } => Some(((hi - lo) / step) as u64 + 1),
            Variable::Choice { count } => Some(count as u64),
        }
    }

    /// The value in stratum `k` of `n` at the fraction `u` ∈ [0, 1) within it (Latin
    /// hypercube): lo + (k + u)/n·(hi − lo), discrete values by equal-width bins.
    pub fn stratum_value(&self, k: usize, n: usize, u: f64) -> f64 {
        let t = (k as f64 + u) / n as f64;
        match self.levels() {
            None => {
                let (lo, hi) = self.range();
                lo + t * (hi - lo)
            }
            Some(levels) => {
                let (lo, hi) = self.range();
                let j = ((t * levels as f64).floor() as u64).min(levels - 1);
                let v = if levels > 1 {
                    lo + (hi - lo) * j as f64 / (levels - 1) as f64
                } else {
                    lo
                };
                self.repair(v)
            }
        }
    }
}

/// A Latin hypercube of `n` designs over `vars`: each variable's range cut into n strata, each
/// used once, paired by random permutations.
pub fn latin_hypercube(vars: &[Variable], n: usize, rng: &mut Rng) -> Vec<Vec<f64>> {
    let perms: Vec<Vec<usize>> = vars.iter().map(|_| rng.permutation(n)).collect();
    (0..n)
        .map(|i| {
            vars.iter()
                .zip(&perms)
                .map(|(v, p)| v.stratum_value(p[i], n, rng.next_f64()))
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integers_snap_to_their_step_and_choices_to_an_index() {
        let even = Variable::Integer {
            lo: 2,
            hi: 13,
            step: 2,
        };
        assert_eq!(even.range(), (2.0, 12.0));
        assert_eq!(even.repair(4.9), 4.0);
        assert_eq!(even.repair(5.1), 6.0);
        assert_eq!(even.repair(99.0), 12.0);
        assert_eq!(even.levels(), Some(6));
        let c = Variable::Choice { count: 3 };
        assert_eq!(c.repair(1.6), 2.0);
        assert_eq!(c.repair(-4.0), 0.0);
        assert!(Variable::Real { lo: 1.0, hi: 1.0 }.validate(0).is_err());
        assert!(Variable::Integer {
            lo: 3,
            hi: 1,
            step: 1
        }
        .validate(0)
        .is_err());
    }

    #[test]
    fn latin_hypercube_uses_each_stratum_once() {
        let vars = [
            Variable::Real { lo: 0.0, hi: 10.0 },
            Variable::Integer {
                lo: 2,
                hi: 12,
                step: 2,
            },
        ];
        let pts = latin_hypercube(&vars, 12, &mut Rng::new(5));
        let mut strata: Vec<usize> = pts.iter().map(|p| (p[0] / 10.0 * 12.0) as usize).collect();
        strata.sort();
        assert_eq!(strata, (0..12).collect::<Vec<_>>());
        // 12 strata over 6 levels: each level twice
        for lvl in [2.0, 4.0, 6.0, 8.0, 10.0, 12.0] {
            assert_eq!(pts.iter().filter(|p| p[1] == lvl).count(), 2, "{lvl}");
        }
    }
}
