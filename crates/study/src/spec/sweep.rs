//! The `[sweep]` table: parameters by dotted key and how they combine into design points.
//!
//! - `grid`: cartesian product of every parameter's values (lists and `{ start, stop, steps }`
//!   ranges); the first parameter in the file varies slowest.
//! - `zip`: the i-th point takes the i-th value of every parameter (all of one length).
//! - `random`: `samples` points, each parameter drawn independently (`{ min, max }` uniform,
//!   a list uniformly among its values) from a seeded generator.
//! - `latin-hypercube`: `samples` points; each parameter's range is cut into `samples` equal
//!   strata, each stratum used exactly once, strata paired by seeded permutations.
//!
//! Points are computed one at a time from their index ([`Sweep::point`]), never all held in
//! memory: a grid index is decoded digit by digit, a random draw jumps the counter-based
//! generator to the point's first draw. Sizes are checked against [`crate::spec::limits`] before
//! anything is allocated.

use crate::error::Error;
use crate::spec::limits::{self, Limits};
use crate::spec::rng::SplitMix64;
use crate::spec::study_file::error_at;
use rmct_core::design::line_of_key;
use rmct_core::Named;
use std::path::Path;

/// How parameters combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SweepMode {
    /// Cartesian product.
    Grid,
    /// Element-wise.
    Zip,
    /// Independent seeded draws.
    Random,
    /// Latin hypercube with seeded permutations.
    LatinHypercube,
}

impl Named for SweepMode {
    const ALL: &'static [Self] = &[
        SweepMode::Grid,
        SweepMode::Zip,
        SweepMode::Random,
        SweepMode::LatinHypercube,
    ];
}

impl SweepMode {
    /// Name as written in study files (`grid`, `zip`, `random`, `latin-hypercube`;
    /// [`Named::name`]).
    pub fn as_str(&self) -> &'static str {
        self.name()
    }
}

/// The values one parameter takes.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ParamSpec {
    /// Explicit values (numbers or strings, as in the file).
    List(Vec<toml::Value>),
    /// `{ min, max }`: uniform on [min, max] (integers inclusive when both are integers).
    Uniform {
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
        /// Both bounds were integers: draw integers.
        integer: bool,
    },
}

/// One swept parameter.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SweepParam {
    /// Dotted key: a design key (`fem_fit.pole_count`), `operating.*` or `models.*`.
    pub key: String,
    /// Its values.
    pub spec: ParamSpec,
}

/// The parsed `[sweep]` table.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Sweep {
    /// How the parameters combine.
    pub mode: SweepMode,
    /// Seed of the random modes (default 0).
    pub seed: u64,
    /// Number of points of the random modes.
    pub samples: usize,
    /// The parameters, in file order.
    pub params: Vec<SweepParam>,
    /// `latin-hypercube`: the stratum of each parameter at each sample (seeded permutations).
    #[serde(skip)]
    strata: Vec<Vec<u32>>,
}

const RESERVED: [&str; 3] = ["mode", "seed", "samples"];
const SPEC_KEYS: [&str; 5] = ["start", "stop", "steps", "min", "max"];

impl Sweep {
    /// Parses `[sweep]` with the default limits; `source` and `path` locate errors.
    pub fn parse(table: &toml::Table, source: &str, path: &Path) -> Result<Self, Error> {
        Self::parse_with(table, source, path, Limits::default())
    }

    /// Parses `[sweep]`, refusing sizes beyond `limits` before allocating.
    pub fn parse_with(
        table: &toml::Table,
        source: &str,
        path: &Path,
        limits: Limits,
    ) -> Result<Self, Error> {
        let err = |key: &str, m: String| error_at(path, source, key, m);
        let mode = match table.get("mode") {
            None => SweepMode::Grid,
            Some(toml::Value::String(s)) => match SweepMode::from_name(s) {
                Some(mode) => mode,
                None => {
                    return Err(err(
                        "sweep.mode",
                        format!("unknown mode `{s}`, expected {}", SweepMode::expected()),
                    ))
                }
            },
            Some(v) => return Err(err("sweep.mode", format!("expected a string, got {v}"))),
        };
        let int = |k: &str| -> Result<Option<i64>, Error> {
            match table.get(k) {
                None => Ok(None),
                Some(toml::Value::Integer(i)) if *i >= 0 => Ok(Some(*i)),
                Some(v) => Err(err(
                    &format!("sweep.{k}"),
                    format!("expected an integer >= 0, got {v}"),
                )),
            }
        };
        let seed = int("seed")?.unwrap_or(0) as u64;
        let samples = int("samples")?;
        let random = matches!(mode, SweepMode::Random | SweepMode::LatinHypercube);
        let samples = match (random, samples) {
            (true, None) => {
                return Err(err(
                    "sweep",
                    "mode random / latin-hypercube needs `samples`".into(),
                ))
            }
            (true, Some(0)) => return Err(err("sweep.samples", "must be at least 1".into())),
            (true, Some(n)) => {
                let hard = if mode == SweepMode::LatinHypercube {
                    limits::HARD_MAX_LHS_SAMPLES
                } else {
                    limits::HARD_MAX_POINTS
                };
                limits
                    .count("samples", n as u64, limits::MAX_POINTS, Some(hard))
                    .map_err(|m| err("sweep.samples", m))?;
                n as usize
            }
            (false, Some(_)) => {
                return Err(err(
                    "sweep.samples",
                    "only used by mode random / latin-hypercube".into(),
                ))
            }
            (false, None) => 0,
        };
        let mut params = Vec::new();
        collect(table, "", &mut params, &|k, m| err(k, m), mode, limits)?;
        if params.is_empty() {
            return Err(err("sweep", "empty sweep: give at least one parameter by dotted key, e.g. \"fem_fit.pole_count\" = [2, 4, 6]".into()));
        }
        check_duplicates(&params, source, path)?;
        // file order (toml tables are sorted by key)
        params.sort_by_key(|p| {
            line_of_key(source, &format!("sweep.{}", p.key)).unwrap_or(usize::MAX)
        });
        if mode == SweepMode::Zip {
            let n = params[0].len();
            if let Some(p) = params.iter().find(|p| p.len() != n) {
                return Err(err(
                    &format!("sweep.{}", p.key),
                    format!(
                        "zip needs lists of one length: {} has {}, {} has {n}",
                        p.key,
                        p.len(),
                        params[0].key
                    ),
                ));
            }
        }
        let mut sweep = Sweep {
            mode,
            seed,
            samples,
            params,
            strata: Vec::new(),
        };
        let count = sweep.count();
        limits
            .count(
                "design points",
                count.unwrap_or(u64::MAX),
                limits::MAX_POINTS,
                Some(limits::HARD_MAX_POINTS),
            )
            .map_err(|m| err("sweep", m))?;
        if mode == SweepMode::LatinHypercube {
            let mut rng = SplitMix64::new(seed);
            sweep.strata = sweep
                .params
                .iter()
                .map(|_| {
                    rng.permutation(samples)
                        .into_iter()
                        .map(|i| i as u32)
                        .collect()
                })
                .collect();
        }
        Ok(sweep)
    }

    /// Number of points (`None` if it overflows `u64`).
    pub fn count(&self) -> Option<u64> {
        match self.mode {
            SweepMode::Grid => self
                .params
                .iter()
                .try_fold(1u64, |n, p| n.checked_mul(p.len() as u64)),
            SweepMode::Zip => Some(self.params[0].len() as u64),
            SweepMode::Random | SweepMode::LatinHypercube => Some(self.samples as u64),
        }
    }

    /// The values of point `i` (< [`Sweep::count`]), aligned with [`Sweep::params`].
    pub fn point(&self, i: usize) -> Vec<toml::Value> {
        let np = self.params.len() as u64;
        match self.mode {
            SweepMode::Grid => {
                // the last parameter varies fastest
                let mut rest = i;
                let mut v: Vec<toml::Value> = self
                    .params
                    .iter()
                    .rev()
                    .map(|p| {
                        let vals = p.list();
                        let d = rest % vals.len();
                        rest /= vals.len();
                        vals[d].clone()
                    })
                    .collect();
                v.reverse();
                v
            }
            SweepMode::Zip => self.params.iter().map(|p| p.list()[i].clone()).collect(),
            SweepMode::Random => {
                // point i takes draws i·np … i·np + np − 1 of the sequence
                let mut rng = SplitMix64::skip(self.seed, i as u64 * np);
                self.params.iter().map(|p| p.at(rng.next_f64())).collect()
            }
            SweepMode::LatinHypercube => {
                // after the permutations' n − 1 draws per parameter, np draws per point
                let n = self.samples as u64;
                let mut rng = SplitMix64::skip(self.seed, np * (n - 1) + i as u64 * np);
                self.params
                    .iter()
                    .zip(&self.strata)
                    .map(|(p, perm)| p.at((perm[i] as f64 + rng.next_f64()) / n as f64))
                    .collect()
            }
        }
    }

    /// The values of every point, in point order (tests and small sweeps; a run never holds
    /// them all).
    pub fn expand(&self) -> Vec<Vec<toml::Value>> {
        (0..self.count().unwrap_or(0) as usize)
            .map(|i| self.point(i))
            .collect()
    }
}

/// Refuses one parameter swept twice under two spellings (`"fem_fit.x" = […]` and
/// `[sweep.fem_fit] x = […]`), naming both lines.
fn check_duplicates(params: &[SweepParam], source: &str, path: &Path) -> Result<(), Error> {
    for (i, p) in params.iter().enumerate() {
        if params[..i].iter().any(|q| q.key == p.key) {
            let full = format!("sweep.{}", p.key);
            let lines: Vec<usize> = (1..=source.lines().count())
                .filter(|&l| {
                    crate::spec::study_file::key_at_line(source, l).as_deref() == Some(&full)
                })
                .collect();
            let (first, second) = match lines.as_slice() {
                [a, b, ..] => (Some(*a), Some(*b)),
                [a] => (Some(*a), None),
                [] => (None, None),
            };
            let where_ = match (first, second) {
                (Some(a), Some(b)) => format!("on lines {a} and {b}"),
                _ => "twice".into(),
            };
            return Err(Error::StudyFile {
                path: path.to_path_buf(),
                line: second.or(first),
                key: Some(full),
                message: format!(
                    "`{}` is swept {where_}, under two spellings (a quoted dotted key and a [sweep.…] table); keep one",
                    p.key
                ),
            });
        }
    }
    Ok(())
}

impl SweepParam {
    fn len(&self) -> usize {
        match &self.spec {
            ParamSpec::List(v) => v.len(),
            ParamSpec::Uniform { .. } => 0,
        }
    }

    fn list(&self) -> &[toml::Value] {
        match &self.spec {
            ParamSpec::List(v) => v,
            ParamSpec::Uniform { .. } => &[],
        }
    }

    /// The value at quantile `u` ∈ [0, 1).
    fn at(&self, u: f64) -> toml::Value {
        match &self.spec {
            ParamSpec::List(v) => v[((u * v.len() as f64) as usize).min(v.len() - 1)].clone(),
            ParamSpec::Uniform {
                min,
                max,
                integer: true,
            } => {
                let span = (max - min + 1.0).max(1.0);
                toml::Value::Integer((min + (u * span).floor()).min(*max) as i64)
            }
            ParamSpec::Uniform { min, max, .. } => toml::Value::Float(min + u * (max - min)),
        }
    }
}

fn collect(
    table: &toml::Table,
    prefix: &str,
    out: &mut Vec<SweepParam>,
    err: &dyn Fn(&str, String) -> Error,
    mode: SweepMode,
    limits: Limits,
) -> Result<(), Error> {
    for (k, v) in table {
        if prefix.is_empty() && RESERVED.contains(&k.as_str()) {
            continue;
        }
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        let at = format!("sweep.{key}");
        let spec = match v {
            toml::Value::Array(a) => {
                if a.is_empty() {
                    return Err(err(&at, "empty list of values".into()));
                }
                if let Some(bad) = a.iter().find(|x| {
                    !matches!(
                        x,
                        toml::Value::Integer(_)
                            | toml::Value::Float(_)
                            | toml::Value::String(_)
                            | toml::Value::Boolean(_)
                    )
                }) {
                    return Err(err(
                        &at,
                        format!("values must be numbers, strings or booleans, got {bad}"),
                    ));
                }
                ParamSpec::List(a.clone())
            }
            toml::Value::Table(t) if t.keys().any(|k| SPEC_KEYS.contains(&k.as_str())) => {
                spec_of(t, &at, err, mode, limits)?
            }
            toml::Value::Table(t) => {
                collect(t, &key, out, err, mode, limits)?;
                continue;
            }
            other => {
                if prefix.is_empty() && !k.contains('.') {
                    return Err(err(&at, format!("unknown key `{k}` in [sweep] (expected mode, seed, samples or a dotted parameter)")));
                }
                return Err(err(&at, format!("expected a list of values, {{ start, stop, steps }} or {{ min, max }}, got {other}")));
            }
        };
        if !key.contains('.') {
            return Err(err(&at, format!("unknown key `{key}` in [sweep] (expected mode, seed, samples or a dotted parameter)")));
        }
        out.push(SweepParam { key, spec });
    }
    Ok(())
}

/// Rounds to 12 significant digits, so that `{ start = 0.8, stop = 2.2, steps = 8 }` gives 1.2,
/// not 1.2000000000000002 (far below any physical tolerance; deterministic).
fn round12(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
}

fn num(v: Option<&toml::Value>) -> Option<(f64, bool)> {
    match v? {
        toml::Value::Integer(i) => Some((*i as f64, true)),
        toml::Value::Float(f) => Some((*f, false)),
        _ => None,
    }
}

fn spec_of(
    t: &toml::Table,
    at: &str,
    err: &dyn Fn(&str, String) -> Error,
    mode: SweepMode,
    limits: Limits,
) -> Result<ParamSpec, Error> {
    if let Some(k) = t.keys().find(|k| !SPEC_KEYS.contains(&k.as_str())) {
        return Err(err(
            &format!("{at}.{k}"),
            format!("unknown key `{k}` (a range has start, stop, steps; a distribution min, max)"),
        ));
    }
    let finite = |x: f64, what: &str| {
        if x.is_finite() {
            Ok(x)
        } else {
            Err(err(at, format!("`{what}` must be finite")))
        }
    };
    if t.contains_key("min") || t.contains_key("max") {
        let (min, imin) =
            num(t.get("min")).ok_or_else(|| err(at, "`min` must be a number".into()))?;
        let (max, imax) =
            num(t.get("max")).ok_or_else(|| err(at, "`max` must be a number".into()))?;
        if !matches!(mode, SweepMode::Random | SweepMode::LatinHypercube) {
            return Err(err(
                at,
                "{ min, max } needs mode = \"random\" or \"latin-hypercube\"".into(),
            ));
        }
        let (min, max) = (finite(min, "min")?, finite(max, "max")?);
        if max < min {
            return Err(err(at, format!("max ({max}) is below min ({min})")));
        }
        return Ok(ParamSpec::Uniform {
            min,
            max,
            integer: imin && imax,
        });
    }
    let (start, istart) =
        num(t.get("start")).ok_or_else(|| err(at, "a range needs a number `start`".into()))?;
    let (stop, istop) =
        num(t.get("stop")).ok_or_else(|| err(at, "a range needs a number `stop`".into()))?;
    let steps = match t.get("steps") {
        Some(toml::Value::Integer(n)) if *n >= 1 => {
            limits
                .count(
                    "values",
                    *n as u64,
                    limits::MAX_POINTS,
                    Some(limits::HARD_MAX_RANGE_STEPS),
                )
                .map_err(|m| err(&format!("{at}.steps"), m))?;
            *n as usize
        }
        Some(toml::Value::Integer(n)) => {
            return Err(err(
                &format!("{at}.steps"),
                format!("steps must be at least 1 (the number of values), got {n}"),
            ))
        }
        _ => {
            return Err(err(
                at,
                "a range needs an integer `steps` (the number of values)".into(),
            ))
        }
    };
    let (start, stop) = (finite(start, "start")?, finite(stop, "stop")?);
    let vals: Vec<f64> = (0..steps)
        .map(|i| {
            if steps == 1 {
                start
            } else {
                round12(start + (stop - start) * i as f64 / (steps - 1) as f64)
            }
        })
        .collect();
    let integer = istart && istop && vals.iter().all(|v| v.fract() == 0.0);
    Ok(ParamSpec::List(
        vals.into_iter()
            .map(|v| {
                if integer {
                    toml::Value::Integer(v as i64)
                } else {
                    toml::Value::Float(v)
                }
            })
            .collect(),
    ))
}

#[cfg(test)]
mod tests;
