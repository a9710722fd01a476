//! The generational loop as ask / tell steps, so that the caller evaluates a whole generation
//! at once (in parallel, on a cluster, from a cache) and can checkpoint between generations:
//!
//! 1. [`Optimizer::initial`]: generation 0's designs (a Latin hypercube);
//! 2. [`Optimizer::survive`] of the evaluated designs: the population (rank, crowding);
//! 3. for g = 1, 2, …: [`Optimizer::offspring`]`(population, g)` → evaluate →
//!    [`Optimizer::survive`]`(population ∪ offspring, g)`.
//!
//! Every random draw of generation g comes from the stream (seed, g) ([`crate::rng`]): a
//! generation's offspring are a function of the seed, g and the population only. Restarting
//! from a saved population at generation g gives the same search as never stopping.

use crate::error::Error;
use crate::nsga3;
use crate::operators::{crossover, mutate, Operators};
use crate::rng::Rng;
use crate::sort::{crowding_distance, non_dominated_sort, ranks, Evaluation};
use crate::variable::{latin_hypercube, Variable};
use std::collections::HashSet;

/// Which survival.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Algorithm {
    /// NSGA-II: non-dominated fronts, then crowding distance (Deb et al. 2002).
    Nsga2,
    /// NSGA-III: non-dominated fronts, then niching on Das–Dennis reference lines (Deb & Jain
    /// 2014); for three or more objectives.
    Nsga3,
}

/// Largest population accepted (a generation is held in memory twice).
pub const MAX_POPULATION: usize = 100_000;

/// The search settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// Designs per generation (≥ 2; NSGA-II uses an even number, rounding up).
    pub population: usize,
    /// Seed of every random draw.
    pub seed: u64,
    /// Survival.
    pub algorithm: Algorithm,
    /// Variation.
    pub operators: Operators,
}

/// One member of a population.
#[derive(Debug, Clone, PartialEq)]
pub struct Member {
    /// The design (one gene per variable).
    pub x: Vec<f64>,
    /// Its evaluation.
    pub eval: Evaluation,
    /// Non-dominated rank in the set it was selected from (0: best front).
    pub rank: usize,
    /// Crowding distance within its front there (+∞ at the front's ends).
    pub crowding: f64,
}

/// What survival decided for a set of evaluated designs.
#[derive(Debug, Clone, PartialEq)]
pub struct Survival {
    /// The next population, in the order of the input set.
    pub population: Vec<Member>,
    /// Rank of every input design (aligned with the input).
    pub ranks: Vec<usize>,
    /// Crowding distance of every input design within its front.
    pub crowding: Vec<f64>,
    /// Whether each input design survived.
    pub survived: Vec<bool>,
}

/// The optimiser of a problem: its variables, number of objectives and settings.
#[derive(Debug, Clone)]
pub struct Optimizer {
    vars: Vec<Variable>,
    objectives: usize,
    config: Config,
    refs: Vec<Vec<f64>>,
}

const INIT: u64 = 0;
const VARIATION: u64 = 1;
const NICHING: u64 = 2;

impl Optimizer {
    /// Checks the variables and settings.
    pub fn new(vars: Vec<Variable>, objectives: usize, config: Config) -> Result<Self, Error> {
        if vars.is_empty() {
            return Err(Error::Config {
                field: "variables",
                why: "no variable".into(),
            });
        }
        for (i, v) in vars.iter().enumerate() {
            v.validate(i)?;
        }
        if objectives == 0 {
            return Err(Error::Config {
                field: "objectives",
                why: "no objective".into(),
            });
        }
        if config.population < 2 || config.population > MAX_POPULATION {
            return Err(Error::Config {
                field: "population",
                why: format!("must be in 2..={MAX_POPULATION}, got {}", config.population),
            });
        }
        let o = &config.operators;
        let ok = (0.0..=1.0).contains(&o.crossover_prob)
            && o.crossover_eta >= 0.0
            && o.mutation_eta >= 0.0;
        if !ok || o.mutation_prob.is_some_and(|p| !(0.0..=1.0).contains(&p)) {
            return Err(Error::Config {
                field: "operators",
                why: "probabilities must be in [0, 1] and distribution indices >= 0".into(),
            });
        }
        let refs = match config.algorithm {
            Algorithm::Nsga2 => Vec::new(),
            Algorithm::Nsga3 => nsga3::das_dennis(
                objectives,
                nsga3::divisions_for(objectives, config.population),
            ),
        };
        Ok(Self {
            vars,
            objectives,
            config,
            refs,
        })
    }

    /// The variables.
    pub fn variables(&self) -> &[Variable] {
        &self.vars
    }

    /// The settings.
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// Number of objectives.
    pub fn objectives(&self) -> usize {
        self.objectives
    }

    /// NSGA-III's reference directions (empty for NSGA-II).
    pub fn reference_directions(&self) -> &[Vec<f64>] {
        &self.refs
    }

    /// Generation 0: a Latin hypercube of `population` designs.
    pub fn initial(&self) -> Vec<Vec<f64>> {
        latin_hypercube(
            &self.vars,
            self.config.population,
            &mut Rng::stream(self.config.seed, 0, INIT),
        )
    }

    /// Survival of `set` (the evaluated generation 0, or population ∪ offspring of generation
    /// `generation`) down to the population size.
    pub fn survive(
        &self,
        set: Vec<(Vec<f64>, Evaluation)>,
        generation: u64,
    ) -> Result<Survival, Error> {
        if let Some((x, e)) = set
            .iter()
            .find(|(x, e)| x.len() != self.vars.len() || e.objectives.len() != self.objectives)
        {
            return Err(Error::Shape {
                genes: self.vars.len(),
                objectives: self.objectives,
                got_genes: x.len(),
                got_objectives: e.objectives.len(),
            });
        }
        let evals: Vec<Evaluation> = set.iter().map(|(_, e)| e.clone()).collect();
        let n = self.config.population.min(set.len());
        let fronts = non_dominated_sort(&evals);
        let rank = ranks(&fronts, evals.len());
        let mut crowd = vec![0.0; evals.len()];
        for f in &fronts {
            for (i, d) in f.iter().zip(crowding_distance(&evals, f)) {
                crowd[*i] = d;
            }
        }
        let chosen: Vec<usize> = match self.config.algorithm {
            Algorithm::Nsga2 => {
                let mut chosen = Vec::with_capacity(n);
                for f in &fronts {
                    if chosen.len() + f.len() <= n {
                        chosen.extend_from_slice(f);
                    } else {
                        let mut rest = f.clone();
                        rest.sort_by(|&a, &b| crowd[b].total_cmp(&crowd[a]).then(a.cmp(&b)));
                        chosen.extend_from_slice(&rest[..n - chosen.len()]);
                    }
                    if chosen.len() == n {
                        break;
                    }
                }
                chosen
            }
            Algorithm::Nsga3 => nsga3::select(
                &evals,
                &fronts,
                n,
                &self.refs,
                &mut Rng::stream(self.config.seed, generation, NICHING),
            ),
        };
        let mut survived = vec![false; set.len()];
        for &i in &chosen {
            survived[i] = true;
        }
        let population = set
            .into_iter()
            .enumerate()
            .filter(|(i, _)| survived[*i])
            .map(|(i, (x, eval))| Member {
                x,
                eval,
                rank: rank[i],
                crowding: crowd[i],
            })
            .collect();
        Ok(Survival {
            population,
            ranks: rank,
            crowding: crowd,
            survived,
        })
    }

    /// Binary tournament: feasibility and violation first; then (NSGA-II) lower rank, then
    /// larger crowding; remaining ties (and, for NSGA-III, any two feasible members) at random.
    fn tournament<'p>(&self, pop: &'p [Member], rng: &mut Rng) -> &'p Member {
        let a = &pop[rng.below(pop.len())];
        let b = &pop[rng.below(pop.len())];
        let coin = rng.next_f64() < 0.5;
        let (va, vb) = (a.eval.violation, b.eval.violation);
        if va != vb {
            return if va < vb { a } else { b };
        }
        if self.config.algorithm == Algorithm::Nsga2 && va == 0.0 {
            if a.rank != b.rank {
                return if a.rank < b.rank { a } else { b };
            }
            if a.crowding != b.crowding {
                return if a.crowding > b.crowding { a } else { b };
            }
        }
        if coin {
            a
        } else {
            b
        }
    }

    /// Generation `generation`'s offspring of `pop`: `population` new designs by tournament,
    /// SBX and polynomial mutation. A child equal to a member or to an earlier child is bred
    /// again (up to 50 tries per child, then kept): a discrete space is not re-evaluated in
    /// vain.
    pub fn offspring(&self, pop: &[Member], generation: u64) -> Vec<Vec<f64>> {
        let mut rng = Rng::stream(self.config.seed, generation, VARIATION);
        let key = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<u64>>();
        let mut seen: HashSet<Vec<u64>> = pop.iter().map(|m| key(&m.x)).collect();
        let n = self.config.population;
        let mut out: Vec<Vec<f64>> = Vec::with_capacity(n);
        let o = &self.config.operators;
        let mut tries = 0usize;
        while out.len() < n {
            let (p1, p2) = (
                self.tournament(pop, &mut rng),
                self.tournament(pop, &mut rng),
            );
            let (mut c1, mut c2) = crossover(&self.vars, &p1.x, &p2.x, o, &mut rng);
            mutate(&self.vars, &mut c1, o, &mut rng);
            mutate(&self.vars, &mut c2, o, &mut rng);
            for c in [c1, c2] {
                if out.len() < n && (seen.insert(key(&c)) || tries >= 50 * n) {
                    out.push(c);
                }
            }
            tries += 1;
        }
        out
    }
}

/// Every evaluation of a run: (design, evaluation, generation).
pub type History = Vec<(Vec<f64>, Evaluation, u64)>;

/// Runs `generations` generations after generation 0 with a batch evaluator (`evaluate` gets a
/// whole generation and returns its evaluations in order); returns the final population and
/// every evaluation (design, evaluation, generation).
pub fn minimize(
    opt: &Optimizer,
    generations: u64,
    mut evaluate: impl FnMut(&[Vec<f64>]) -> Vec<Evaluation>,
) -> Result<(Vec<Member>, History), Error> {
    let x0 = opt.initial();
    let e0 = evaluate(&x0);
    let mut history: History = Vec::new();
    check_batch(&x0, &e0)?;
    history.extend(
        x0.iter()
            .cloned()
            .zip(e0.iter().cloned())
            .map(|(x, e)| (x, e, 0)),
    );
    let mut pop = opt.survive(x0.into_iter().zip(e0).collect(), 0)?.population;
    for g in 1..=generations {
        let q = opt.offspring(&pop, g);
        let e = evaluate(&q);
        check_batch(&q, &e)?;
        history.extend(
            q.iter()
                .cloned()
                .zip(e.iter().cloned())
                .map(|(x, e)| (x, e, g)),
        );
        let set: Vec<(Vec<f64>, Evaluation)> = pop
            .into_iter()
            .map(|m| (m.x, m.eval))
            .chain(q.into_iter().zip(e))
            .collect();
        pop = opt.survive(set, g)?.population;
    }
    Ok((pop, history))
}

fn check_batch(x: &[Vec<f64>], e: &[Evaluation]) -> Result<(), Error> {
    if x.len() != e.len() {
        return Err(Error::BatchSize {
            designs: x.len(),
            evaluations: e.len(),
        });
    }
    Ok(())
}
