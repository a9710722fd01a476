//! The optimisation file (`studies optimize FILE.toml`): the study sections (`name`,
//! `base_design`, `[models]`, `[metrics]`) and `[optimize]` (variables, objectives,
//! constraints, algorithm, population, generations, seed), parsed and checked
//! (docs/study-file.md, "Optimisation files"). Every error names the file, the line and the
//! entry.

use crate::error::Error;
use crate::model::metrics::Metric;
use crate::number::as_f64;
use crate::spec::study::{LoadOptions, Study};
use crate::spec::study_file::{
    error_at, DynamicChoice, MetricsSection, ModelsSection, OneOrMany, StudyFile,
};
use rmct_core::design::line_of_offset;
use rmct_core::Named;
use rmct_optimize::{Algorithm, Config, Variable, MAX_POPULATION};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// Most generations accepted.
pub const MAX_GENERATIONS: i64 = 100_000;

/// The file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct OptimizeFile {
    name: String,
    #[serde(default)]
    description: String,
    base_design: String,
    #[serde(default)]
    models: ModelsSection,
    #[serde(default)]
    metrics: MetricsSection,
    optimize: OptimizeSection,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct OptimizeSection {
    #[serde(default)]
    algorithm: Option<String>,
    population: i64,
    generations: i64,
    #[serde(default)]
    seed: u64,
    variables: Vec<Spanned<VariableSpec>>,
    objectives: Vec<Spanned<GoalSpec>>,
    #[serde(default)]
    constraints: Vec<Spanned<GoalSpec>>,
    #[serde(default)]
    verify_front: bool,
}

/// One `[[optimize.variables]]` entry.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct VariableSpec {
    key: String,
    #[serde(default)]
    kind: Option<String>,
    min: Option<toml::Value>,
    max: Option<toml::Value>,
    step: Option<toml::Value>,
    choices: Option<Vec<toml::Value>>,
}

/// One `[[optimize.objectives]]` or `[[optimize.constraints]]` entry.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct GoalSpec {
    metric: String,
    goal: Option<String>,
    min: Option<f64>,
    max: Option<f64>,
    alpha_deg: Option<f64>,
}

/// A decision variable: a design key (or `operating.*`) and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct OptVariable {
    /// Dotted key applied to the base design.
    pub key: String,
    /// The optimiser's view (the gene's range).
    pub variable: Variable,
    /// For a choice variable, its values (the gene is the index).
    pub choices: Vec<toml::Value>,
}

impl OptVariable {
    /// The design value of gene `x`.
    pub fn value(&self, x: f64) -> toml::Value {
        match self.variable {
            Variable::Real { .. } => toml::Value::Float(x),
            Variable::Integer { .. } => toml::Value::Integer(x as i64),
            Variable::Choice { .. } => self.choices[x as usize].clone(),
        }
    }
}

/// An objective: a metric at an angle, minimised or maximised.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Objective {
    /// The metric.
    pub metric: Metric,
    /// Maximise (else minimise).
    pub maximize: bool,
    /// α at which it is evaluated [deg].
    pub alpha_deg: f64,
}

/// A constraint: metric ≤ bound (`upper`) or ≥ bound, at an angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constraint {
    /// The metric.
    pub metric: Metric,
    /// The bound, in the metric's unit.
    pub bound: f64,
    /// metric ≤ bound (else ≥).
    pub upper: bool,
    /// α at which it is evaluated [deg].
    pub alpha_deg: f64,
}

impl Constraint {
    /// g ≤ 0 when satisfied, scaled by |bound| (or 1 for a zero bound) so that constraints of
    /// different units add up in the total violation: (v − b)/s for ≤, (b − v)/s for ≥.
    pub fn g(&self, value: f64) -> f64 {
        let s = if self.bound != 0.0 {
            self.bound.abs()
        } else {
            1.0
        };
        if self.upper {
            (value - self.bound) / s
        } else {
            (self.bound - value) / s
        }
    }
}

/// A resolved optimisation: the study it evaluates through and the search.
#[derive(Debug, Clone)]
pub struct OptimizeStudy {
    /// The study (base design, models, metrics; its columns are the variables then α).
    pub study: Study,
    /// Decision variables, in file order.
    pub variables: Vec<OptVariable>,
    /// Objectives, in file order.
    pub objectives: Vec<Objective>,
    /// Constraints, in file order.
    pub constraints: Vec<Constraint>,
    /// The distinct angles evaluated per design, in order of first use [deg].
    pub alphas_deg: Vec<f64>,
    /// The optimiser's settings.
    pub config: Config,
    /// Generations after generation 0.
    pub generations: u64,
    /// Re-evaluate the final front at the mesh level ([`crate::optimize::verify_front`]).
    pub verify_front: bool,
}

impl OptimizeStudy {
    /// Reads and resolves an optimisation file.
    pub fn load(path: &Path, options: &LoadOptions) -> Result<Self, Error> {
        let source = crate::model::input_file::read_capped(
            path,
            crate::model::input_file::MAX_TOML_BYTES,
            "an optimisation file",
        )?;
        Self::from_source(path, source, options)
    }

    /// Resolves optimisation text (`path` locates the base design and names errors).
    pub fn from_source(path: &Path, source: String, options: &LoadOptions) -> Result<Self, Error> {
        let file: OptimizeFile = toml::from_str(&source).map_err(|e| {
            let line = e.span().map(|s| line_of_offset(&source, s.start));
            Error::StudyFile {
                path: path.to_path_buf(),
                line,
                key: line.and_then(|l| crate::spec::study_file::key_at_line(&source, l)),
                message: e.message().trim().to_string(),
            }
        })?;
        let at_span = |span: std::ops::Range<usize>, key: String, m: String| Error::StudyFile {
            path: path.to_path_buf(),
            line: Some(line_of_offset(&source, span.start)),
            key: Some(key),
            message: m,
        };
        let err = |key: &str, m: String| error_at(path, &source, key, m);
        let o = &file.optimize;
        if o.population < 2 || o.population > MAX_POPULATION as i64 {
            return Err(err(
                "optimize.population",
                format!("must be in 2..={MAX_POPULATION}, got {}", o.population),
            ));
        }
        if o.generations < 0 || o.generations > MAX_GENERATIONS {
            return Err(err(
                "optimize.generations",
                format!("must be in 0..={MAX_GENERATIONS}, got {}", o.generations),
            ));
        }
        if o.variables.is_empty() {
            return Err(err("optimize.variables", "no variable".into()));
        }
        let reluctance = file.models.coupling == crate::model::models::CouplingKind::Reluctance
            && !o
                .variables
                .iter()
                .any(|v| v.get_ref().key == "models.coupling");
        if o.verify_front && !reluctance {
            return Err(err(
                "optimize.verify_front",
                "the mesh level is a level of the reluctance network: needs models.coupling = \"reluctance\" (not a variable)".into(),
            ));
        }
        if o.objectives.is_empty() {
            return Err(err("optimize.objectives", "no objective".into()));
        }
        let default_alpha = file
            .metrics
            .alpha_deg
            .to_vec()
            .first()
            .copied()
            .unwrap_or(0.0);
        let mut variables = Vec::new();
        for (i, v) in o.variables.iter().enumerate() {
            let name = format!("optimize.variables[{}] ({})", i + 1, v.get_ref().key);
            if v.get_ref().key == crate::spec::study::ALPHA_COLUMN {
                return Err(at_span(
                    v.span(),
                    name,
                    "alpha is not a variable: each objective and constraint gives its alpha_deg"
                        .into(),
                ));
            }
            let var =
                resolve_variable(v.get_ref()).map_err(|m| at_span(v.span(), name.clone(), m))?;
            if variables.iter().any(|w: &OptVariable| w.key == var.key) {
                return Err(at_span(v.span(), name, "the key is given twice".into()));
            }
            variables.push(var);
        }
        let mut alphas_deg: Vec<f64> = Vec::new();
        let mut use_alpha = |a: f64| {
            if !alphas_deg.contains(&a) {
                alphas_deg.push(a);
            }
        };
        let mut objectives = Vec::new();
        for (i, s) in o.objectives.iter().enumerate() {
            let g = s.get_ref();
            let name = format!("optimize.objectives[{}] ({})", i + 1, g.metric);
            let bad = |m: String| at_span(s.span(), name.clone(), m);
            let metric = metric_of(&g.metric).map_err(&bad)?;
            if g.min.is_some() || g.max.is_some() {
                return Err(bad(
                    "an objective takes `goal`, not `min`/`max` (those are for constraints)".into(),
                ));
            }
            let maximize = match g.goal.as_deref() {
                Some("max") => true,
                Some("min") => false,
                other => {
                    return Err(bad(format!(
                        "goal must be \"min\" or \"max\", got {other:?}"
                    )))
                }
            };
            let alpha_deg = check_alpha(g.alpha_deg.unwrap_or(default_alpha)).map_err(&bad)?;
            use_alpha(alpha_deg);
            objectives.push(Objective {
                metric,
                maximize,
                alpha_deg,
            });
        }
        let mut constraints = Vec::new();
        for (i, s) in o.constraints.iter().enumerate() {
            let g = s.get_ref();
            let name = format!("optimize.constraints[{}] ({})", i + 1, g.metric);
            let bad = |m: String| at_span(s.span(), name.clone(), m);
            let metric = metric_of(&g.metric).map_err(&bad)?;
            if g.goal.is_some() {
                return Err(bad("a constraint takes `max` or `min`, not `goal`".into()));
            }
            let (bound, upper) = match (g.max, g.min) {
                (Some(b), None) => (b, true),
                (None, Some(b)) => (b, false),
                _ => {
                    return Err(bad(
                        "give exactly one of `max` (metric <= max) or `min` (metric >= min)".into(),
                    ))
                }
            };
            if !bound.is_finite() {
                return Err(bad(format!("the bound must be finite, got {bound}")));
            }
            let alpha_deg = check_alpha(g.alpha_deg.unwrap_or(default_alpha)).map_err(&bad)?;
            use_alpha(alpha_deg);
            constraints.push(Constraint {
                metric,
                bound,
                upper,
                alpha_deg,
            });
        }
        // the metrics computed: those named, unless the file lists its own (then they must be in it)
        let named: Vec<(String, std::ops::Range<usize>, Metric)> = o
            .objectives
            .iter()
            .enumerate()
            .map(|(i, s)| {
                (
                    format!("optimize.objectives[{}]", i + 1),
                    s.span(),
                    objectives[i].metric,
                )
            })
            .chain(o.constraints.iter().enumerate().map(|(i, s)| {
                (
                    format!("optimize.constraints[{}]", i + 1),
                    s.span(),
                    constraints[i].metric,
                )
            }))
            .collect();
        let mut metrics = file.metrics.clone();
        let compute: Vec<Metric> = match &file.metrics.compute {
            Some(list) => {
                if let Some((name, span, m)) = named.iter().find(|(_, _, m)| !list.contains(m)) {
                    return Err(at_span(
                        span.clone(),
                        format!("{name} ({})", m.name()),
                        format!(
                            "`{}` is not computed: it is not in metrics.compute",
                            m.name()
                        ),
                    ));
                }
                list.clone()
            }
            None => named.iter().map(|n| n.2).collect(),
        };
        let dynamic = file.models.dynamic != DynamicChoice::None
            || variables.iter().any(|v| v.key == "models.dynamic");
        for (name, span, m) in &named {
            if m.is_dynamic() && !dynamic {
                return Err(at_span(
                    span.clone(),
                    format!("{name} ({})", m.name()),
                    format!(
                        "`{}` is not computed: it needs models.dynamic = \"reduced\" or \"rigid\"",
                        m.name()
                    ),
                ));
            }
        }
        metrics.compute = Some(compute);
        metrics.alpha_deg = OneOrMany::Many(alphas_deg.clone());
        // a one-point zip over the variables' lower values: the study checks every key
        // against the base design; the optimiser makes the points
        let mut sweep = toml::Table::new();
        sweep.insert("mode".into(), toml::Value::String("zip".into()));
        for v in &variables {
            let first = match v.variable {
                Variable::Choice { .. } => v.choices[0].clone(),
                _ => v.value(v.variable.range().0),
            };
            insert_dotted(&mut sweep, &v.key, toml::Value::Array(vec![first]));
        }
        let study_file = StudyFile {
            name: file.name.clone(),
            description: file.description.clone(),
            base_design: file.base_design.clone(),
            models: file.models.clone(),
            sweep,
            metrics,
            verify: None,
        };
        let study = Study::from_study_file(path, source.clone(), study_file, options)?;
        for (name, span, m) in &named {
            let missing = if m.is_hydro() && study.base_design.propeller.hydro.is_none() {
                Some("the base design has no [propeller.hydro]")
            } else if (m.is_mass() || matches!(m, Metric::MagnetMinBT | Metric::SteelMaxBT))
                && study.base_design.magnetics.is_none()
            {
                Some("the base design has no [magnetics]")
            } else {
                None
            };
            if let Some(why) = missing {
                return Err(at_span(
                    span.clone(),
                    format!("{name} ({})", m.name()),
                    format!("`{}` is not computed: {why}", m.name()),
                ));
            }
        }
        let algorithm = match o.algorithm.as_deref() {
            None if objectives.len() >= 3 => Algorithm::Nsga3,
            None | Some("nsga2") => Algorithm::Nsga2,
            Some("nsga3") => Algorithm::Nsga3,
            Some(a) => {
                return Err(err(
                    "optimize.algorithm",
                    format!("unknown algorithm `{a}`, expected nsga2 or nsga3"),
                ))
            }
        };
        let config = Config {
            population: o.population as usize,
            seed: o.seed,
            algorithm,
            operators: Default::default(),
        };
        // the optimiser's own checks (already covered above; kept as the last word)
        rmct_optimize::Optimizer::new(
            variables.iter().map(|v| v.variable.clone()).collect(),
            objectives.len(),
            config.clone(),
        )
        .map_err(|e| err("optimize", e.to_string()))?;
        Ok(Self {
            study,
            variables,
            objectives,
            constraints,
            alphas_deg,
            config,
            generations: o.generations as u64,
            verify_front: o.verify_front,
        })
    }

    /// The optimiser.
    pub fn optimizer(&self) -> rmct_optimize::Optimizer {
        rmct_optimize::Optimizer::new(
            self.variables.iter().map(|v| v.variable.clone()).collect(),
            self.objectives.len(),
            self.config.clone(),
        )
        .expect("checked by load")
    }

    /// The default output directory `out/<name>/`.
    pub fn default_out_dir(&self) -> PathBuf {
        self.study.default_out_dir()
    }
}

fn check_alpha(a: f64) -> Result<f64, String> {
    if a.is_finite() && a.abs() < 90.0 {
        Ok(a)
    } else {
        Err(format!("alpha_deg: |alpha| must be below 90 deg, got {a}"))
    }
}

fn metric_of(name: &str) -> Result<Metric, String> {
    Metric::from_name(name).ok_or_else(|| {
        format!(
            "unknown metric `{name}`, expected one of {}",
            Metric::expected()
        )
    })
}

fn insert_dotted(t: &mut toml::Table, key: &str, v: toml::Value) {
    match key.split_once('.') {
        None => {
            t.insert(key.to_string(), v);
        }
        Some((head, rest)) => {
            let sub = t
                .entry(head.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            if let toml::Value::Table(sub) = sub {
                insert_dotted(sub, rest, v);
            }
        }
    }
}

/// A variable entry → its optimiser variable (the message says what is wrong).
fn resolve_variable(v: &VariableSpec) -> Result<OptVariable, String> {
    let kind = match (&v.kind, &v.choices) {
        (Some(k), _) => k.as_str(),
        (None, Some(_)) => "choice",
        (None, None) => "real",
    };
    let num = |name: &str, x: &Option<toml::Value>| -> Result<f64, String> {
        let x = x
            .as_ref()
            .ok_or_else(|| format!("a {kind} variable needs `{name}`"))?;
        as_f64(x)
            .filter(|f| f.is_finite())
            .ok_or_else(|| format!("`{name}` must be a finite number, got {x}"))
    };
    let pole = v.key.ends_with("pole_count");
    match kind {
        "choice" => {
            if v.min.is_some() || v.max.is_some() || v.step.is_some() {
                return Err("a choice variable takes `choices` only".into());
            }
            let choices = v.choices.clone().unwrap_or_default();
            if choices.is_empty() {
                return Err("empty `choices`".into());
            }
            if pole {
                if let Some(c) = choices
                    .iter()
                    .find(|c| !matches!(c, toml::Value::Integer(n) if n % 2 == 0 && *n >= 2))
                {
                    return Err(format!(
                        "a pole count must be an even integer >= 2, got {c}"
                    ));
                }
            }
            Ok(OptVariable {
                key: v.key.clone(),
                variable: Variable::Choice {
                    count: choices.len(),
                },
                choices,
            })
        }
        "real" | "integer" => {
            if v.choices.is_some() {
                return Err(format!(
                    "a {kind} variable takes `min` and `max`, not `choices`"
                ));
            }
            if pole && kind == "real" {
                return Err("a pole count is an integer variable: kind = \"integer\"".into());
            }
            let (lo, hi) = (num("min", &v.min)?, num("max", &v.max)?);
            if lo >= hi {
                return Err(format!(
                    "empty or reversed bounds: min = {lo} >= max = {hi}"
                ));
            }
            if kind == "real" {
                if v.step.is_some() {
                    return Err("a real variable takes no `step`".into());
                }
                return Ok(OptVariable {
                    key: v.key.clone(),
                    variable: Variable::Real { lo, hi },
                    choices: Vec::new(),
                });
            }
            let int = |name: &str, x: f64| -> Result<i64, String> {
                if x.fract() != 0.0 || x.abs() > 1e15 {
                    Err(format!(
                        "integer variable with a non-integer bound: {name} = {x}"
                    ))
                } else {
                    Ok(x as i64)
                }
            };
            let (lo, hi) = (int("min", lo)?, int("max", hi)?);
            let step = match &v.step {
                None if pole => 2,
                None => 1,
                Some(toml::Value::Integer(s)) if *s >= 1 => *s,
                Some(s) => return Err(format!("`step` must be an integer >= 1, got {s}")),
            };
            if pole && (lo < 2 || lo % 2 != 0 || step % 2 != 0) {
                return Err(format!(
                    "a pole count takes even values only: min must be even and >= 2 and step even, got min = {lo}, step = {step}"
                ));
            }
            Ok(OptVariable {
                key: v.key.clone(),
                variable: Variable::Integer { lo, hi, step },
                choices: Vec::new(),
            })
        }
        other => Err(format!(
            "unknown kind `{other}`, expected real, integer or choice"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(body: &str) -> Result<OptimizeStudy, Error> {
        let design = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../geometry/chocron2014.toml"
        );
        let text = format!("name = \"t\"\nbase_design = \"{design}\"\n{body}");
        OptimizeStudy::from_source(Path::new("t.toml"), text, &LoadOptions::default())
    }

    const VARS: &str = r#"
[optimize]
population = 8
generations = 2
[[optimize.variables]]
key = "magnetics.pole_count"
kind = "integer"
min = 4
max = 8
[[optimize.variables]]
key = "magnetics.magnet_height_mm"
choices = [10.0, 20.0]
"#;

    #[test]
    fn three_objectives_default_to_nsga3_and_angles_are_collected_once() {
        let os = load(&format!(
            "{VARS}[[optimize.objectives]]\nmetric = \"slip_torque_nm\"\ngoal = \"max\"\nalpha_deg = 30\n\
             [[optimize.objectives]]\nmetric = \"magnet_mass_kg\"\ngoal = \"min\"\n\
             [[optimize.objectives]]\nmetric = \"stiffness_nm_per_rad\"\ngoal = \"max\"\nalpha_deg = 30\n"
        ))
        .unwrap();
        assert_eq!(os.config.algorithm, Algorithm::Nsga3);
        assert_eq!(os.alphas_deg, vec![30.0, 0.0]);
        // a pole count steps by 2; the choice gene maps to its value
        assert_eq!(
            os.variables[0].variable,
            Variable::Integer {
                lo: 4,
                hi: 8,
                step: 2
            }
        );
        assert_eq!(os.variables[1].value(1.0), toml::Value::Float(20.0));
        assert_eq!(
            os.study.metrics,
            vec![
                Metric::StiffnessNmPerRad,
                Metric::SlipTorqueNm,
                Metric::MagnetMassKg
            ]
        );
        let two = load(&format!(
            "{VARS}[[optimize.objectives]]\nmetric = \"slip_torque_nm\"\ngoal = \"max\"\n"
        ))
        .unwrap();
        assert_eq!(two.config.algorithm, Algorithm::Nsga2);
    }

    #[test]
    fn constraint_values_are_negative_when_satisfied() {
        let c = Constraint {
            metric: Metric::MagnetMinBT,
            bound: 0.4,
            upper: false,
            alpha_deg: 0.0,
        };
        assert!(c.g(0.5) < 0.0 && (c.g(0.3) - 0.25).abs() < 1e-12);
        let u = Constraint {
            upper: true,
            bound: 0.0,
            ..c
        };
        assert_eq!(u.g(0.5), 0.5);
    }

    #[test]
    fn alpha_is_not_a_variable() {
        let e = load(
            "[optimize]\npopulation = 8\ngenerations = 1\n[[optimize.variables]]\nkey = \"operating.alpha_deg\"\nmin = 0.0\nmax = 30.0\n\
             [[optimize.objectives]]\nmetric = \"slip_torque_nm\"\ngoal = \"max\"\n",
        )
        .unwrap_err();
        assert!(e.to_string().contains("alpha is not a variable"), "{e}");
    }
}
