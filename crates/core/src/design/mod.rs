//! The design file (`geometry/*.toml`): every parameter of one RMCT, SI units in the names.
//!
//! Reading is in two stages: TOML text → [`Design`] (serde, unknown keys rejected, errors with
//! line numbers) → [`Design::validate`] (physical ranges, errors naming the dotted key and line).
//! Overrides (`--set motor.resistance_ohm=1.2`, sweep parameters) are applied to the parsed
//! document before deserialization, so they go through the same checks.

mod coupling_table;
pub mod hydro;
pub mod magnetics;
mod param;
mod sections;

pub use crate::toml_lines::{line_of_key, line_of_offset};
pub use coupling_table::CouplingTableDesign;
pub use hydro::HydroDesign;
pub use magnetics::MagneticsDesign;
pub use param::Param;
pub use sections::*;

use crate::error::{Error, ErrorKind};
use serde::{Deserialize, Serialize};

/// One RMCT design: the paper's prototype is `geometry/chocron2014.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// Short name, used in outputs.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Parameters of the FEM-fit coupling law (eq. 15).
    pub fem_fit: FemFitDesign,
    /// DC motor and motor shaft + magnet carrier (body S1).
    pub motor: MotorDesign,
    /// Propeller + spherical inner rotor (body S3).
    pub propeller: PropellerDesign,
    /// The fork (body S2) about y0.
    pub fork: ForkDesign,
    /// The servomotor that sets α.
    pub servo: ServoDesign,
    /// The propeller bushing (radial-load friction, used by the rigid-body model).
    pub bushing: BushingDesign,
    /// Friction-law numerics shared by the dynamic models.
    #[serde(default)]
    pub friction: FrictionModelDesign,
    /// Magnetic geometry for the reluctance network (absent: only the FEM fit is available).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub magnetics: Option<MagneticsDesign>,
    /// A torque table used as the coupling law `table` (absent: no table coupling).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coupling_table: Option<CouplingTableDesign>,
}

impl Design {
    /// Parses and validates a design from TOML text (no overrides).
    pub fn from_toml_str(source: &str) -> Result<Self, Error> {
        Self::from_toml_str_with(source, &[])
    }

    /// Parses a design, applies `overrides` (dotted key → value), and validates it.
    pub fn from_toml_str_with(
        source: &str,
        overrides: &[(String, toml::Value)],
    ) -> Result<Self, Error> {
        let design: Design = toml::from_str(source).map_err(|e| parse_error(source, &e))?;
        let design = if overrides.is_empty() {
            design
        } else {
            let mut doc: toml::Table =
                toml::from_str(source).map_err(|e| parse_error(source, &e))?;
            for (key, value) in overrides {
                set_dotted(&mut doc, key, value.clone())?;
            }
            toml::Value::Table(doc)
                .try_into()
                .map_err(|e: toml::de::Error| {
                    let key = overrides
                        .iter()
                        .map(|(k, _)| k.as_str())
                        .collect::<Vec<_>>()
                        .join(", ");
                    Error::new(ErrorKind::Override {
                        key,
                        message: e.message().trim().to_string(),
                    })
                })?
        };
        design.validate().map_err(|e| {
            e.from_overrides(overrides.iter().map(|(k, _)| k.as_str()))
                .with_line_from(source)
        })?;
        Ok(design)
    }

    /// Checks every value's physical range; the error names the dotted key.
    pub fn validate(&self) -> Result<(), Error> {
        if self.name.trim().is_empty() {
            return Err(Error::invalid("name", "must not be empty"));
        }
        self.fem_fit.validate()?;
        self.motor.validate()?;
        self.propeller.validate()?;
        self.fork.validate()?;
        // I_y23 is the fork's own inertia plus the propeller's transverse inertia I_x3: the
        // fork body alone (I_y23 − I_x3, as the rigid model builds it) must have a positive one
        if self.fork.inertia_y_kg_m2.value <= self.propeller.inertia_x_kg_m2.value {
            return Err(Error::invalid(
                "fork.inertia_y_kg_m2",
                format!(
                    "{} kg·m² must exceed propeller.inertia_x_kg_m2 = {} kg·m²: I_y23 is the fork's own inertia plus the propeller's transverse inertia",
                    self.fork.inertia_y_kg_m2.value, self.propeller.inertia_x_kg_m2.value
                ),
            ));
        }
        self.servo.validate()?;
        self.bushing.validate()?;
        self.friction.validate()?;
        if let Some(m) = &self.magnetics {
            m.validate()?;
        }
        if let Some(t) = &self.coupling_table {
            t.validate()?;
        }
        Ok(())
    }

    /// The FEM-fit coupling law (eq. 15) of this design.
    pub fn fem_fit_law(&self) -> crate::FemFit {
        crate::FemFit {
            amplitude_nm: self.fem_fit.amplitude_nm.value,
            alpha_exponent: self.fem_fit.alpha_exponent.value,
            pole_count: self.fem_fit.pole_count,
            projection: self.fem_fit.projection,
        }
    }

    /// Every sourced value as (dotted key, value, source), in file order of sections.
    pub fn sources(&self) -> Vec<(String, f64, String)> {
        let mut out = Vec::new();
        if let Ok(toml::Value::Table(t)) = toml::Value::try_from(self) {
            collect_sources("", &t, &mut out);
        }
        out
    }
}

fn collect_sources(prefix: &str, t: &toml::Table, out: &mut Vec<(String, f64, String)>) {
    for (k, v) in t {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        if let toml::Value::Table(inner) = v {
            match (inner.get("value"), inner.get("source")) {
                (Some(val), Some(toml::Value::String(s))) => {
                    let x = val
                        .as_float()
                        .or_else(|| val.as_integer().map(|i| i as f64))
                        .unwrap_or(f64::NAN);
                    out.push((key, x, s.clone()));
                }
                _ => collect_sources(&key, inner, out),
            }
        }
    }
}

/// Converts a TOML error into an [`Error`] carrying the line and, when it names one, the key.
pub fn parse_error(source: &str, e: &toml::de::Error) -> Error {
    let line = e.span().map(|s| line_of_offset(source, s.start));
    let message = e.message().trim().to_string();
    Error::new(ErrorKind::Parse {
        line,
        key: None,
        message,
    })
}

/// Parses `KEY=VALUE` (VALUE as a TOML value: number, string, boolean; bare words as strings).
pub fn parse_override(text: &str) -> Result<(String, toml::Value), Error> {
    let (key, value) = text.split_once('=').ok_or_else(|| {
        Error::new(ErrorKind::Override {
            key: text.to_string(),
            message: "expected KEY=VALUE".into(),
        })
    })?;
    let key = key.trim().to_string();
    if key.is_empty() {
        return Err(Error::new(ErrorKind::Override {
            key,
            message: "empty key".into(),
        }));
    }
    let value = value.trim();
    let parsed = toml::from_str::<toml::Table>(&format!("v = {value}"))
        .ok()
        .and_then(|mut t| t.remove("v"));
    // a number TOML cannot hold (1e400) is refused as a number, not read as a string
    if parsed.is_none() && value.parse::<f64>().is_ok() {
        return Err(Error::new(ErrorKind::Override {
            key,
            message: format!("`{value}` is not a finite number"),
        }));
    }
    let parsed = parsed.unwrap_or_else(|| toml::Value::String(value.to_string()));
    Ok((key, parsed))
}

/// Sets a dotted key in a TOML document. A number replaces the `value` of a sourced table.
/// Intermediate tables must exist; the last part may be new (serde then rejects unknown keys).
pub fn set_dotted(doc: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), Error> {
    let err = |m: &str| {
        Error::new(ErrorKind::Override {
            key: key.to_string(),
            message: m.to_string(),
        })
    };
    let parts: Vec<&str> = key.split('.').collect();
    let (last, path) = parts.split_last().ok_or_else(|| err("empty key"))?;
    let mut table = doc;
    for p in path {
        table = match table.get_mut(*p) {
            Some(toml::Value::Table(t)) => t,
            Some(_) => return Err(err(&format!("`{p}` is not a table"))),
            None => {
                return Err(err(&format!(
                    "unknown parameter (no table `{p}` in the design)"
                )))
            }
        };
    }
    match table.get_mut(*last) {
        Some(toml::Value::Table(t)) if t.contains_key("value") && !value.is_table() => {
            t.insert("value".into(), value);
        }
        _ => {
            table.insert(last.to_string(), value);
        }
    }
    Ok(())
}

pub(crate) fn check(
    key: &str,
    p: &Param,
    ok: impl Fn(f64) -> bool,
    what: &str,
) -> Result<(), Error> {
    if !p.value.is_finite() {
        return Err(Error::invalid(
            key,
            format!("must be a finite number, got {}", p.value),
        ));
    }
    if !ok(p.value) {
        return Err(Error::invalid(
            key,
            format!("must be {what}, got {}", shown(p.value)),
        ));
    }
    Ok(())
}

/// Checks that a value is finite and > 0.
pub(crate) fn positive(key: &str, p: &Param) -> Result<(), Error> {
    check(key, p, |v| v > 0.0, "> 0")
}

/// Checks `lo <= value <= hi` (finite); `why` says where the bounds come from. A value of the
/// wrong sign for a positive (non-negative) range is reported as "must be > 0" (">= 0").
pub(crate) fn within(key: &str, p: &Param, lo: f64, hi: f64, why: &str) -> Result<(), Error> {
    if lo > 0.0 {
        positive(key, p)?;
    } else if lo == 0.0 {
        check(key, p, |v| v >= 0.0, ">= 0")?;
    }
    check(
        key,
        p,
        |v| (lo..=hi).contains(&v),
        &format!("in [{}, {}] ({why})", num(lo), num(hi)),
    )
}

/// Checks `0 < value <= hi` (finite); `why` says where the bound comes from.
pub(crate) fn positive_up_to(key: &str, p: &Param, hi: f64, why: &str) -> Result<(), Error> {
    positive(key, p)?;
    check(
        key,
        p,
        |v| v > 0.0 && v <= hi,
        &format!("in (0, {}] ({why})", num(hi)),
    )
}

/// A value as written in messages: as given, except huge or tiny magnitudes in `1e308` style.
pub(crate) fn shown(v: f64) -> String {
    if v == 0.0 || (1e-6..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// A bound as written in messages: plain for moderate magnitudes, `1e-9` style otherwise.
pub(crate) fn num(v: f64) -> String {
    if v == 0.0 || (1e-3..1e5).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Checks `0 <= value <= hi` (finite); `why` says where the bound comes from.
pub(crate) fn non_negative_up_to(key: &str, p: &Param, hi: f64, why: &str) -> Result<(), Error> {
    within(key, p, 0.0, hi, why)
}

#[cfg(test)]
mod tests;
