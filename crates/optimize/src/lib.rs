//! Multi-objective evolutionary optimisation: NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002)
//! and NSGA-III (Deb & Jain 2014) with Deb's feasibility-first constraint handling, for
//! continuous, integer and choice variables, and the exact hypervolume indicator.
//!
//! Pure algorithms: no files, no printing, no threads. The caller evaluates a whole generation
//! per step ([`Optimizer::offspring`] → evaluate → [`Optimizer::survive`]), so the evaluations
//! can run in parallel and the search can be checkpointed between generations. Every draw
//! comes from a seeded, counter-based generator per generation ([`rng`]): the same seed gives
//! the same search on every machine and thread count, and a restart from a saved population
//! continues it exactly.
//!
//! ```
//! use rmct_optimize::{minimize, Algorithm, Config, Evaluation, Optimizer, Variable};
//! // minimise (x², (x − 2)²) on [−5, 5]: the front is x ∈ [0, 2]
//! let opt = Optimizer::new(
//!     vec![Variable::Real { lo: -5.0, hi: 5.0 }],
//!     2,
//!     Config { population: 20, seed: 1, algorithm: Algorithm::Nsga2, operators: Default::default() },
//! )?;
//! let (pop, _) = minimize(&opt, 30, |xs| {
//!     xs.iter().map(|x| Evaluation::feasible(vec![x[0] * x[0], (x[0] - 2.0).powi(2)])).collect()
//! })?;
//! assert!(pop.iter().all(|m| (-0.01..=2.01).contains(&m.x[0])));
//! # Ok::<(), rmct_optimize::Error>(())
//! ```
#![warn(missing_docs)]

pub mod algorithm;
pub mod error;
pub mod hypervolume;
pub mod nsga3;
pub mod operators;
pub mod rng;
pub mod sort;
pub mod variable;

pub use algorithm::{
    minimize, Algorithm, Config, History, Member, Optimizer, Survival, MAX_POPULATION,
};
pub use error::Error;
pub use hypervolume::hypervolume;
pub use operators::Operators;
pub use sort::{
    constrained_dominates, crowding_distance, non_dominated_sort, pareto_filter, Evaluation,
};
pub use variable::Variable;
