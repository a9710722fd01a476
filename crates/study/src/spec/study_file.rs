//! The raw study file (`studies/*.toml`), as written: serde types, unknown keys rejected.
//!
//! This is stage one of two ([`crate::spec::study::Study`] is the resolved form). Every key is
//! documented in `docs/study-file.md`.

use crate::error::Error;
use crate::model::fidelity::{Fidelity, MeshLevel};
use crate::model::metrics::Metric;
use crate::model::models::{CouplingKind, DynamicKind};
use rmct_core::design::{line_of_key, line_of_offset};
use rmct_core::Named;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Operating-point keys that can be swept as `operating.<key>`.
pub const OPERATING_KEYS: [&str; 3] = ["alpha_deg", "voltage_v", "load_torque_nm"];

/// A study file exactly as written (after TOML parsing and key checks).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// Study name: names the default output directory `out/<name>/`.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Design file the sweep starts from: relative to the study file, or to `geometry/`.
    pub base_design: String,
    /// Model choices.
    #[serde(default)]
    pub models: ModelsSection,
    /// The sweep: `mode`, `seed`, `samples` and parameters by dotted key (see [`crate::spec::sweep`]).
    pub sweep: toml::Table,
    /// Metrics and their operating point.
    #[serde(default)]
    pub metrics: MetricsSection,
    /// Re-evaluation of the best designs at the mesh level ([`crate::spec::verify`]).
    #[serde(default)]
    pub verify: Option<VerifySection>,
}

/// `[models]`.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ModelsSection {
    /// Coupling-torque model (default `fem-fit`).
    #[serde(default = "default_coupling")]
    pub coupling: CouplingKind,
    /// Dynamic model for the dynamic metrics (default `none`).
    #[serde(default)]
    pub dynamic: DynamicChoice,
    /// Level of the reluctance coupling for the static metrics (default `network`); written to
    /// `study.json` only when not the default.
    #[serde(default, skip_serializing_if = "Fidelity::is_default")]
    pub fidelity: Fidelity,
    /// Resolution of the mesh level (default `medium`), for `fidelity = "mesh"`, `[verify]` and
    /// the designs only the mesh level represents; written to `study.json` only when not the
    /// default.
    #[serde(default, skip_serializing_if = "MeshLevel::is_default")]
    pub mesh: MeshLevel,
}

/// Which dynamic model gives the dynamic metrics.
#[derive(Debug, Clone, Copy, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum DynamicChoice {
    /// No dynamic simulation: dynamic metrics are not available.
    #[default]
    None,
    /// The paper's reduced state-space model (rmct-reduced).
    Reduced,
    /// The rigid-body model (rmct-rigid, Rapier).
    Rigid,
}

fn default_coupling() -> CouplingKind {
    CouplingKind::FemFit
}

impl Default for ModelsSection {
    fn default() -> Self {
        Self {
            coupling: CouplingKind::FemFit,
            dynamic: DynamicChoice::None,
            fidelity: Fidelity::Network,
            mesh: MeshLevel::Medium,
        }
    }
}

impl DynamicChoice {
    /// The dynamic model, if any.
    pub fn model(&self) -> Option<DynamicKind> {
        match self {
            DynamicChoice::None => None,
            DynamicChoice::Reduced => Some(DynamicKind::Reduced),
            DynamicChoice::Rigid => Some(DynamicKind::Rigid),
        }
    }

    /// Name as written in files ([`Named::name`]).
    pub fn as_str(&self) -> &'static str {
        self.name()
    }
    /// Parses a file name of the kind ([`Named::from_name`]).
    pub fn parse(s: &str) -> Option<Self> {
        Self::from_name(s)
    }
}

impl Named for DynamicChoice {
    const ALL: &'static [Self] = &[
        DynamicChoice::None,
        DynamicChoice::Reduced,
        DynamicChoice::Rigid,
    ];
}

/// `[metrics]`: what to compute and at which operating point.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MetricsSection {
    /// Metrics to compute (default: every static metric, plus the dynamic ones when
    /// `models.dynamic` is not `none`).
    #[serde(default)]
    pub compute: Option<Vec<Metric>>,
    /// Reconfiguration angles α [deg]: each design point is evaluated at each (default `[0]`).
    #[serde(default = "default_alpha")]
    pub alpha_deg: OneOrMany,
    /// Motor voltage of the dynamic runs [V] (default 6.44, Fig. 10).
    #[serde(default = "default_voltage")]
    pub voltage_v: f64,
    /// Constant load torque on the propeller in the dynamic runs [N·m] (default 0).
    #[serde(default)]
    pub load_torque_nm: f64,
    /// Simulated time of each dynamic run, a voltage step from rest [s] (default 6).
    #[serde(default = "default_duration")]
    pub duration_s: f64,
    /// Averaging window at the end of each dynamic run, after the ring-down [s] (default 1).
    #[serde(default = "default_window")]
    pub window_s: f64,
    /// Propeller-angle samples over one revolution for the static metrics (default 72).
    #[serde(default = "default_theta_h_steps")]
    pub theta_h_steps: usize,
    /// Twist samples over one twist period for the pull-out search (default 64).
    #[serde(default = "default_twist_steps")]
    pub twist_steps: usize,
    /// Magnet density of the mass metrics [kg/m³] (default 7500, sintered NdFeB).
    #[serde(default = "default_magnet_density")]
    pub magnet_density_kg_per_m3: f64,
    /// Steel density of the mass metrics [kg/m³] (default 7700, AISI 430).
    #[serde(default = "default_steel_density")]
    pub steel_density_kg_per_m3: f64,
    /// Magnet price of `magnet_cost_usd` [USD/kg] (default 80, estimated).
    #[serde(default = "default_magnet_cost")]
    pub magnet_cost_usd_per_kg: f64,
}

impl Default for MetricsSection {
    fn default() -> Self {
        toml::from_str("").expect("defaults")
    }
}

/// A number or a list of numbers.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(untagged)]
pub enum OneOrMany {
    /// One value.
    One(f64),
    /// A list.
    Many(Vec<f64>),
}

impl OneOrMany {
    /// The values as a list.
    pub fn to_vec(&self) -> Vec<f64> {
        match self {
            OneOrMany::One(x) => vec![*x],
            OneOrMany::Many(v) => v.clone(),
        }
    }
}

fn default_alpha() -> OneOrMany {
    OneOrMany::Many(vec![0.0])
}
fn default_voltage() -> f64 {
    6.44
}
fn default_duration() -> f64 {
    6.0
}
fn default_window() -> f64 {
    1.0
}
fn default_theta_h_steps() -> usize {
    72
}
fn default_twist_steps() -> usize {
    64
}
fn default_magnet_density() -> f64 {
    crate::model::mass::NDFEB_DENSITY_KG_PER_M3
}
fn default_steel_density() -> f64 {
    crate::model::mass::AISI430_DENSITY_KG_PER_M3
}
fn default_magnet_cost() -> f64 {
    crate::model::mass::NDFEB_COST_USD_PER_KG
}

impl StudyFile {
    /// Parses study text; `path` is only used in error messages.
    pub fn from_toml_str(source: &str, path: &Path) -> Result<Self, Error> {
        toml::from_str(source).map_err(|e| {
            let line = e.span().map(|s| line_of_offset(source, s.start));
            Error::StudyFile {
                path: path.to_path_buf(),
                line,
                key: line.and_then(|l| key_at_line(source, l)),
                message: if e.message().contains("unknown field `optimize`") {
                    format!(
                        "{}: this is an optimisation file, run it with `studies optimize`",
                        e.message().trim()
                    )
                } else {
                    e.message().trim().to_string()
                },
            }
        })
    }
}

/// A study-file error at `key` (its line located in `source`).
pub(crate) fn error_at(path: &Path, source: &str, key: &str, message: impl Into<String>) -> Error {
    Error::StudyFile {
        path: path.to_path_buf(),
        line: line_of_key(source, key),
        key: Some(key.to_string()),
        message: message.into(),
    }
}

/// Dotted key assigned (or table opened) on `line` of TOML text, e.g. `metrics.alpha_deg`.
pub fn key_at_line(source: &str, line: usize) -> Option<String> {
    let mut table = String::new();
    for (i, raw) in source.lines().enumerate() {
        let l = raw.trim();
        if l.starts_with('[') {
            table = l
                .trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or("")
                .trim()
                .to_string();
            if i + 1 == line {
                return Some(table);
            }
        } else if i + 1 == line {
            let lhs = l.split_once('=')?.0.trim().trim_matches('"');
            return Some(if table.is_empty() {
                lhs.to_string()
            } else {
                format!("{table}.{lhs}")
            });
        }
    }
    None
}

/// Finds a study: an existing path as given, else `studies/NAME` or `studies/NAME.toml`.
pub fn find_study(name: &str) -> Result<PathBuf, Error> {
    let p = PathBuf::from(name);
    if p.is_file() {
        return Ok(p);
    }
    if p.is_dir() {
        return Err(Error::io(
            p,
            std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "is a directory, not a study file (give the study's .toml file or its name)",
            ),
        ));
    }
    let bare = p.components().count() == 1;
    if bare {
        for c in [
            Path::new("studies").join(name),
            Path::new("studies").join(format!("{name}.toml")),
        ] {
            if c.is_file() {
                return Ok(c);
            }
        }
    }
    Err(Error::io(
        p,
        std::io::Error::new(
            std::io::ErrorKind::NotFound,
            if bare {
                "no such study file (also looked in studies/)"
            } else {
                "no such study file"
            },
        ),
    ))
}

/// Finds the base design: relative to the study file's directory, then `geometry/` next to
/// `studies/` (the repository layout), then `geometry/` in the working directory.
pub fn find_base_design(study_path: &Path, base: &str) -> Option<PathBuf> {
    let dir = study_path.parent().unwrap_or(Path::new(""));
    let candidates = [
        dir.join(base),
        dir.join("..").join("geometry").join(base),
        Path::new("geometry").join(base),
    ];
    candidates.into_iter().find(|c| c.is_file())
}

/// Whether a TOML file is a study (a top-level `base_design` or `[sweep]`, which no design
/// has) rather than a design; a file that does not parse is a study when it lies in a
/// `studies/` directory.
pub fn looks_like_study(path: &Path) -> bool {
    let Ok(text) = crate::model::input_file::read_capped(
        path,
        crate::model::input_file::MAX_TOML_BYTES,
        "a study file",
    ) else {
        return false;
    };
    match toml::from_str::<toml::Table>(&text) {
        Ok(t) => t.contains_key("base_design") || t.contains_key("sweep"),
        Err(_) => path
            .parent()
            .and_then(|d| d.file_name())
            .is_some_and(|d| d == "studies"),
    }
}

/// `[verify]` as written.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct VerifySection {
    /// How many of the best designs per metric to re-evaluate.
    pub top: usize,
    /// Which metrics (default: the study's metrics among [`crate::spec::verify::VERIFIABLE`]).
    #[serde(default)]
    pub metrics: Option<Vec<crate::model::metrics::Metric>>,
}

#[cfg(test)]
mod tests {
    //! Every enum a study file, a results file or the command line spells has one name table,
    //! its serde names: each name reads back to its variant.
    use super::*;
    use crate::spec::sweep::SweepMode;
    use rmct_core::names::assert_names_round_trip;

    #[test]
    fn every_named_enum_of_the_study_round_trips_through_serde() {
        assert_names_round_trip::<Metric>();
        assert_names_round_trip::<CouplingKind>();
        assert_names_round_trip::<DynamicKind>();
        assert_names_round_trip::<DynamicChoice>();
        assert_names_round_trip::<SweepMode>();
        assert_names_round_trip::<Fidelity>();
        assert_names_round_trip::<MeshLevel>();
        // and through the file formats the names appear in
        for m in Metric::ALL {
            assert_eq!(
                serde_json::to_string(&m).unwrap(),
                format!("\"{}\"", m.name())
            );
            let t: toml::Table = toml::from_str(&format!("m = \"{}\"", m.name())).unwrap();
            assert_eq!(t["m"].clone().try_into::<Metric>().unwrap(), m);
        }
        assert_eq!(Metric::MagnetMinBT.name(), "magnet_min_b_t");
        assert_eq!(SweepMode::LatinHypercube.as_str(), "latin-hypercube");
        assert_eq!(DynamicChoice::parse("none"), Some(DynamicChoice::None));
        assert_eq!(
            "stiff".parse::<DynamicKind>().unwrap_err(),
            "unknown model `stiff` (expected reduced or rigid)"
        );
    }
}
