//! Deterministic slices of a study for scale-out: shard I of N (1-based on the command line)
//! holds the design points whose index ≡ I − 1 (mod N) — round-robin, so that expensive corners
//! of a grid spread over every shard.
//!
//! When `--shard` is not given, the standard array variables select the shard:
//! - Slurm job arrays: `SLURM_ARRAY_TASK_ID`, `SLURM_ARRAY_TASK_COUNT`, `SLURM_ARRAY_TASK_MIN`
//!   (shard = ID − MIN of COUNT; the array must be contiguous, e.g. `--array=1-8` or `0-7`);
//! - Kubernetes Indexed Jobs: `JOB_COMPLETION_INDEX` (0-based) with `--shard-count N`.

use crate::error::Error;

/// One slice of a study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Shard {
    /// 0-based shard index (< count).
    pub index: usize,
    /// Number of shards (≥ 1).
    pub count: usize,
}

impl Shard {
    /// Parses `I/N` (1-based I, 1 ≤ I ≤ N).
    pub fn parse(spec: &str) -> Result<Self, Error> {
        let bad = |m: &str| Error::Shard {
            spec: spec.to_string(),
            message: m.to_string(),
        };
        let (i, n) = spec
            .split_once('/')
            .ok_or_else(|| bad("expected I/N, e.g. 2/8"))?;
        let i: usize = i
            .trim()
            .parse()
            .map_err(|_| bad("I is not a positive integer"))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| bad("N is not a positive integer"))?;
        if n == 0 || i == 0 || i > n {
            return Err(bad("need 1 <= I <= N"));
        }
        Ok(Shard {
            index: i - 1,
            count: n,
        })
    }

    /// The shard from the process environment (see the module doc); `Ok(None)` if no array
    /// variable is set.
    pub fn from_env(shard_count: Option<usize>) -> Result<Option<Self>, Error> {
        Self::from_vars(|k| std::env::var(k).ok(), shard_count)
    }

    /// The shard from variables looked up by `get` (testable form of [`Shard::from_env`]).
    pub fn from_vars(
        get: impl Fn(&str) -> Option<String>,
        shard_count: Option<usize>,
    ) -> Result<Option<Self>, Error> {
        let num = |k: &str| -> Result<Option<usize>, Error> {
            match get(k) {
                None => Ok(None),
                Some(v) => v.trim().parse().map(Some).map_err(|_| Error::Shard {
                    spec: format!("{k}={v}"),
                    message: "not a non-negative integer".into(),
                }),
            }
        };
        let make = |index: usize, count: usize, spec: String| {
            if count == 0 || index >= count {
                Err(Error::Shard {
                    spec,
                    message: format!("index {index} is not below count {count}"),
                })
            } else {
                Ok(Some(Shard { index, count }))
            }
        };
        if let Some(id) = num("SLURM_ARRAY_TASK_ID")? {
            let count = match shard_count {
                Some(c) => c,
                None => num("SLURM_ARRAY_TASK_COUNT")?.ok_or_else(|| Error::Shard {
                    spec: format!("SLURM_ARRAY_TASK_ID={id}"),
                    message: "SLURM_ARRAY_TASK_COUNT is not set (give --shard-count)".into(),
                })?,
            };
            let min = num("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            let index = id.checked_sub(min).ok_or_else(|| Error::Shard {
                spec: format!("SLURM_ARRAY_TASK_ID={id}"),
                message: format!("below SLURM_ARRAY_TASK_MIN={min}"),
            })?;
            return make(index, count, format!("SLURM_ARRAY_TASK_ID={id}"));
        }
        if let Some(i) = num("JOB_COMPLETION_INDEX")? {
            let count = shard_count.ok_or_else(|| Error::Shard {
                spec: format!("JOB_COMPLETION_INDEX={i}"),
                message: "needs --shard-count N".into(),
            })?;
            return make(i, count, format!("JOB_COMPLETION_INDEX={i}"));
        }
        Ok(None)
    }

    /// Whether design point `point` belongs to this shard.
    pub fn contains(&self, point: usize) -> bool {
        point % self.count == self.index
    }

    /// Sub-directory a shard writes into: `shard-I-of-N` (1-based I).
    pub fn dir_name(&self) -> String {
        format!("shard-{}-of-{}", self.index + 1, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    #[test]
    fn parses_one_based_specs_and_rejects_bad_ones() {
        assert_eq!(Shard::parse("1/3").unwrap(), Shard { index: 0, count: 3 });
        assert_eq!(Shard::parse("3/3").unwrap(), Shard { index: 2, count: 3 });
        for bad in ["0/3", "4/3", "1/0", "x/2", "2"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn shards_partition_the_points() {
        let shards: Vec<Shard> = (1..=3)
            .map(|i| Shard::parse(&format!("{i}/3")).unwrap())
            .collect();
        for p in 0..100 {
            assert_eq!(shards.iter().filter(|s| s.contains(p)).count(), 1);
        }
    }

    #[test]
    fn slurm_and_kubernetes_variables() {
        let env = |pairs: &[(&str, &str)]| {
            let m: HashMap<String, String> = pairs
                .iter()
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect();
            move |k: &str| m.get(k).cloned()
        };
        // --array=1-4: ids 1..4, min 1
        let s = Shard::from_vars(
            env(&[
                ("SLURM_ARRAY_TASK_ID", "3"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
            ]),
            None,
        )
        .unwrap();
        assert_eq!(s, Some(Shard { index: 2, count: 4 }));
        let s = Shard::from_vars(env(&[("JOB_COMPLETION_INDEX", "0")]), Some(5)).unwrap();
        assert_eq!(s, Some(Shard { index: 0, count: 5 }));
        assert!(Shard::from_vars(env(&[("JOB_COMPLETION_INDEX", "0")]), None).is_err());
        assert!(Shard::from_vars(
            env(&[
                ("SLURM_ARRAY_TASK_ID", "9"),
                ("SLURM_ARRAY_TASK_COUNT", "4")
            ]),
            None
        )
        .is_err());
        assert_eq!(Shard::from_vars(env(&[]), None).unwrap(), None);
    }
}
