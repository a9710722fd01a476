//! Evaluating one design point: its [`PointContext`] (design → coupling → static metrics,
//! each built once) → the metric groups the study asks for ([`groups`]).

pub mod context;
pub mod groups;

pub use context::PointContext;
pub use groups::Values;

use crate::error::Error;
use crate::model::metrics::Group;
use crate::spec::study::{DesignPoint, PointInputs, Study};

/// The result of one design point: one row of `results.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct PointResult {
    /// Design-point index.
    pub point: usize,
    /// Parameter values, aligned with [`Study::columns`].
    pub values: Vec<toml::Value>,
    /// Metric values, aligned with [`Study::metrics`] (`None`: not defined for this point).
    pub metrics: Vec<Option<f64>>,
    /// Why the point failed (then every metric is `None`).
    pub error: Option<String>,
    /// A remark on how the row was computed (`results.jsonl` only): the static metrics at the
    /// mesh level for a design the fast network cannot represent
    /// ([`crate::model::fidelity::row_level`]).
    pub note: Option<String>,
}

/// Evaluates design point `p` of `study`. Never panics on a bad design: errors (and panics of
/// a model) become the row's `error`.
pub fn evaluate(study: &Study, p: &DesignPoint) -> PointResult {
    evaluate_with(study, p, metrics_of)
}

/// The mark that begins the `error` of a row whose model panicked: a bug of the code, not a
/// failure of the design ([`PointResult::is_internal_error`]).
pub const INTERNAL_ERROR: &str = "internal error (a bug; please report it):";

/// [`evaluate`] with `metrics` computing the row's metrics (a model panic inside it becomes an
/// error row marked [`INTERNAL_ERROR`]).
fn evaluate_with(
    study: &Study,
    p: &DesignPoint,
    metrics: impl FnOnce(&Study, &PointInputs) -> Result<(Values, Option<String>), Error>,
) -> PointResult {
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        study
            .point_inputs(p)
            .and_then(|inputs| metrics(study, &inputs))
    }));
    let mut note = None;
    let (metrics, error) = match outcome {
        Ok(Ok((m, n))) => {
            note = n;
            (
                study
                    .metrics
                    .iter()
                    .map(|k| m.get(k).copied().flatten())
                    .collect(),
                None,
            )
        }
        Ok(Err(e)) => (vec![None; study.metrics.len()], Some(one_line(&e.report()))),
        Err(panic) => {
            let msg = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            (
                vec![None; study.metrics.len()],
                Some(one_line(&format!("{INTERNAL_ERROR} model panicked: {msg}"))),
            )
        }
    };
    PointResult {
        point: p.index,
        values: p.values.clone(),
        metrics,
        error,
        note,
    }
}

impl PointResult {
    /// The row failed because a model panicked (a bug), not because its design is infeasible
    /// or invalid: its `error` begins with [`INTERNAL_ERROR`].
    pub fn is_internal_error(&self) -> bool {
        self.error
            .as_deref()
            .is_some_and(|e| e.starts_with(INTERNAL_ERROR))
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Computes the requested metrics for one point: its [`PointContext`], then each wanted
/// group of the metric table in turn ([`groups`]); and the row's note
/// ([`PointContext::note`]).
pub fn metrics_of(study: &Study, inp: &PointInputs) -> Result<(Values, Option<String>), Error> {
    let ctx = PointContext::new(study, inp.clone())?;
    let coupling = ctx.coupling()?;
    crate::model::models::check_alpha_range(coupling, ctx.alpha_rad(), "operating.alpha_deg")?;
    let mut out = Values::new();
    if ctx.needs_statics() {
        groups::statics(&ctx, &mut out)?;
    }
    if ctx.wants_group(Group::Mass) {
        groups::mass(&ctx, &mut out)?;
    }
    if ctx.wants_group(Group::Health) {
        groups::health(&ctx, &mut out)?;
    }
    // a design's K_T/K_Q table is read (and refused) whatever the metrics
    ctx.load()?;
    if ctx.needs_dynamic() {
        let kind = ctx.dynamic_kind()?;
        groups::dynamic(&ctx, kind, &mut out)?;
        if ctx.wants_group(Group::Servo) {
            groups::servo(&ctx, kind, &mut out)?;
        }
    }
    if ctx.wants_group(Group::Hydro) {
        groups::hydro(&ctx, &mut out)?;
    }
    Ok((out, ctx.note().map(str::to_string)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::metrics::Metric;

    fn study() -> Study {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies");
        Study::load(&dir.join("fem_fit_demo.toml")).unwrap()
    }

    #[test]
    fn a_model_panic_is_an_internal_error_row_and_a_design_failure_is_not() {
        let s = study();
        let p = s.point(0);
        let panicked = evaluate_with(&s, &p, |_, _| panic!("index out of bounds"));
        assert!(panicked.is_internal_error(), "{panicked:?}");
        let e = panicked.error.as_deref().unwrap();
        assert!(e.ends_with("model panicked: index out of bounds"), "{e}");
        assert!(panicked.metrics.iter().all(Option::is_none));
        let failed = evaluate_with(&s, &p, |_, _| {
            Err(Error::argument("operating.alpha_deg", "out of range"))
        });
        assert!(
            failed.error.is_some() && !failed.is_internal_error(),
            "{failed:?}"
        );
        let ok = evaluate(&s, &p);
        assert!(ok.error.is_none() && !ok.is_internal_error(), "{ok:?}");
    }

    /// A study of `metrics` on the underwater design (FEM fit, no dynamic model).
    fn underwater_study(metrics: &[Metric]) -> Study {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies");
        let list: Vec<String> = metrics
            .iter()
            .map(|m| format!("\"{}\"", m.name()))
            .collect();
        let text = format!(
            "name = \"groups\"\nbase_design = \"chocron2014_underwater.toml\"\n\
             [models]\ncoupling = \"fem-fit\"\ndynamic = \"none\"\n\
             [sweep]\nmode = \"grid\"\n\"operating.voltage_v\" = [9.0]\n\
             [metrics]\ncompute = [{}]\nalpha_deg = [15]\n",
            list.join(", ")
        );
        Study::from_source(&dir.join("groups.toml"), text).unwrap()
    }

    #[test]
    fn each_group_computes_the_metrics_the_table_gives_it() {
        use crate::model::metrics::METRICS;
        let of = |g: Group| -> Vec<Metric> {
            METRICS
                .iter()
                .filter(|i| i.group == g)
                .map(|i| i.metric)
                .collect()
        };
        type GroupFn = fn(&PointContext, &mut Values) -> Result<(), Error>;
        let cases: [(Group, GroupFn); 3] = [
            (Group::Statics, groups::statics),
            (Group::Hydro, groups::hydro),
            (Group::Health, groups::health),
        ];
        for (g, run) in cases {
            let s = underwater_study(&of(g));
            let ctx = PointContext::new(&s, s.point_inputs(&s.point(0)).unwrap()).unwrap();
            let mut out = Values::new();
            run(&ctx, &mut out).unwrap();
            let got: Vec<Metric> = out.keys().copied().collect();
            assert_eq!(got, of(g), "{g:?}");
        }
        // the table is in variant order, and its names are the files' (serde) names
        for (i, info) in METRICS.iter().enumerate() {
            assert_eq!(info.metric as usize, i);
            assert_eq!(Metric::ALL[i], info.metric);
            assert_eq!(rmct_core::names::variant_name(&info.metric), info.name);
        }
    }

    #[test]
    fn a_point_builds_its_statics_once_and_shares_them_with_its_runs() {
        let s = underwater_study(&[Metric::SlipTorqueNm, Metric::SlipMargin]);
        let ctx = PointContext::new(&s, s.point_inputs(&s.point(0)).unwrap()).unwrap();
        assert!(ctx.dynamic_options().statics.known.is_none());
        let a = ctx.statics().unwrap();
        let law = ctx.law_statics().unwrap();
        // the law's statics at the row's α are handed to its dynamic runs
        let known = ctx.dynamic_options().statics.known.unwrap();
        assert_eq!((known.alpha_rad, known.metrics), (ctx.alpha_rad(), law));
        let direct = crate::model::metrics::static_metrics(
            ctx.coupling().unwrap(),
            ctx.alpha_rad(),
            &s.static_options,
        );
        assert_eq!(law, direct);
        assert_eq!(ctx.statics().unwrap(), a);
        // the coupling law is built once
        assert!(std::ptr::addr_eq(
            ctx.coupling().unwrap(),
            ctx.coupling().unwrap()
        ));
    }
}
