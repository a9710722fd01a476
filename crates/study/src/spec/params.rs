//! Checking swept keys against the base design when a study is resolved.

use crate::error::Error;
use crate::model::models::CouplingKind;
use crate::number::as_f64;
use crate::spec::study_file::{DynamicChoice, OPERATING_KEYS};
use crate::spec::sweep::ParamSpec;
use rmct_core::{Design, ErrorKind};

/// Checks that a swept key names a parameter: `operating.*`, `models.*` or a design key
/// (probed by applying its first value to the base design; unknown keys and wrong types are
/// study errors, out-of-range values are left to the rows).
pub(crate) fn check_param(
    p: &crate::spec::sweep::SweepParam,
    base_source: &str,
    err: &dyn Fn(&str, String) -> Error,
) -> Result<(), Error> {
    let at = format!("sweep.{}", p.key);
    let first = match &p.spec {
        ParamSpec::List(v) => v[0].clone(),
        ParamSpec::Uniform {
            min, integer: true, ..
        } => toml::Value::Integer(*min as i64),
        ParamSpec::Uniform { min, .. } => toml::Value::Float(*min),
    };
    let all: Vec<toml::Value> = match &p.spec {
        ParamSpec::List(v) => v.clone(),
        ParamSpec::Uniform { .. } => vec![first.clone()],
    };
    if let Some(op) = p.key.strip_prefix("operating.") {
        if !OPERATING_KEYS.contains(&op) {
            return Err(err(
                &at,
                format!(
                    "unknown operating parameter `{op}` (expected one of {})",
                    OPERATING_KEYS.join(", ")
                ),
            ));
        }
        if let Some(v) = all.iter().find(|v| as_f64(v).is_none()) {
            return Err(err(&at, format!("expected numbers, got {v}")));
        }
        return Ok(());
    }
    if let Some(m) = p.key.strip_prefix("models.") {
        let ok = |s: &str| match m {
            "coupling" => s.parse::<CouplingKind>().is_ok(),
            "dynamic" => DynamicChoice::parse(s).is_some(),
            _ => false,
        };
        if m != "coupling" && m != "dynamic" {
            return Err(err(
                &at,
                format!("unknown model key `{m}` (expected coupling or dynamic)"),
            ));
        }
        if let Some(v) = all.iter().find(|v| !v.as_str().is_some_and(ok)) {
            return Err(err(&at, format!("not a {m} model: {v}")));
        }
        return Ok(());
    }
    match Design::from_toml_str_with(base_source, &[(p.key.clone(), first)]) {
        Ok(_) => Ok(()),
        Err(e) => match e.kind() {
            ErrorKind::Invalid { .. } => Ok(()),
            ErrorKind::Override { message, .. } => Err(err(
                &at,
                format!("not a parameter of the base design: {message}"),
            )),
            ErrorKind::Parse { message, .. } => Err(err(
                &at,
                format!("not a parameter of the base design: {message}"),
            )),
            _ => Err(err(&at, format!("not a parameter of the base design: {e}"))),
        },
    }
}
