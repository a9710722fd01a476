//! The resolved study: base design loaded, sweep expanded into design points, metrics chosen.
//!
//! Stage two of two: [`Study::load`] reads a study file ([`StudyFile`]), checks every key and
//! dotted parameter against the base design, and expands the sweep. Errors are one
//! [`Error::StudyFile`] naming file, line and key.

use crate::error::Error;
use crate::model::data_files::DataFiles;
use crate::model::metrics::{Metric, StaticOptions};
use crate::model::models::CouplingKind;
use crate::spec::limits::{self, Limits};
use crate::spec::study_file::{
    error_at, find_base_design, DynamicChoice, ModelsSection, StudyFile,
};
use crate::spec::sweep::{ParamSpec, Sweep};
use rmct_core::Design;
use serde::Serialize;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub use crate::number::as_f64;
pub use crate::spec::study_file::OPERATING_KEYS;

/// The column that carries α when it is not swept.
pub const ALPHA_COLUMN: &str = "operating.alpha_deg";
/// Largest |α| a study evaluates [deg]: twice the RMCT's reconfiguration range of ±30° (paper
/// section II). Beyond it the limb tips of a sphere tilted that far leave pole faces that wrap
/// ±40° of latitude (the prototype's carrier), and the propeller-axis torque of every law falls
/// as cos α towards 0 at 90°: metrics there look valid and mean nothing.
pub const MAX_ALPHA_DEG: f64 = 60.0;

/// Operating point defaults of the dynamic runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Operating {
    /// α values every design point is evaluated at [deg] (when α is not swept).
    pub alpha_deg: Vec<f64>,
    /// Motor voltage [V].
    pub voltage_v: f64,
    /// Load torque on the propeller [N·m].
    pub load_torque_nm: f64,
    /// Duration of each dynamic run [s].
    pub duration_s: f64,
    /// End window of the dynamic measurements [s].
    pub window_s: f64,
}

/// One design point: values aligned with [`Study::columns`].
#[derive(Debug, Clone, PartialEq)]
pub struct DesignPoint {
    /// Position in the study (0-based); rows are written in this order.
    pub index: usize,
    /// Parameter values.
    pub values: Vec<toml::Value>,
}

/// A resolved study, ready to run.
#[derive(Debug, Clone)]
pub struct Study {
    /// Study name.
    pub name: String,
    /// Free text.
    pub description: String,
    /// The study file.
    pub path: PathBuf,
    /// Its text.
    pub source: String,
    /// The base design file.
    pub base_design_path: PathBuf,
    /// Its text (overrides are applied to it for each point).
    pub base_source: String,
    /// The base design, validated.
    pub base_design: Design,
    /// Model choices (a sweep over `models.*` overrides them per point).
    pub models: ModelsSection,
    /// The sweep as parsed.
    pub sweep: Sweep,
    /// Metrics computed, in column order.
    pub metrics: Vec<Metric>,
    /// Operating point.
    pub operating: Operating,
    /// Static-metric sampling.
    pub static_options: StaticOptions,
    /// Densities and price of the mass metrics.
    pub mass_keys: crate::model::mass::MassKeys,
    /// Parameter columns: the swept keys in file order, then `operating.alpha_deg` if not swept.
    pub columns: Vec<String>,
    /// `run --set KEY=VALUE` overrides applied to the base design (before the sweep's).
    pub overrides: Vec<(String, toml::Value)>,
    /// `[verify]`: the best designs re-evaluated at the mesh level after the run.
    pub verify: Option<crate::spec::verify::Verify>,
    /// Number of design points.
    point_count: usize,
    /// α is not swept: each sweep point is evaluated at each `operating.alpha_deg`.
    add_alpha: bool,
    /// What each of [`Study::columns`] sets.
    column_kinds: Vec<Column>,
    /// The base design's text parsed once (the points' overrides are set on a copy).
    base_doc: toml::Table,
    /// The base design with the `--set` overrides, before its table path is resolved: the
    /// design of a point that overrides nothing.
    unresolved_base: Design,
    /// The data files the points' designs name, each read once ([`DataFiles`]).
    pub data: Arc<DataFiles>,
}

/// What a parameter column of a study sets for a design point.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Column {
    /// `operating.alpha_deg`.
    AlphaDeg,
    /// `operating.voltage_v`.
    VoltageV,
    /// `operating.load_torque_nm`.
    LoadTorqueNm,
    /// `models.coupling`.
    Coupling,
    /// `models.dynamic`.
    Dynamic,
    /// A dotted key of the design.
    Design(String),
}

impl Column {
    /// The column of key `key`.
    pub fn of(key: &str) -> Self {
        match key {
            ALPHA_COLUMN => Column::AlphaDeg,
            "operating.voltage_v" => Column::VoltageV,
            "operating.load_torque_nm" => Column::LoadTorqueNm,
            "models.coupling" => Column::Coupling,
            "models.dynamic" => Column::Dynamic,
            k => Column::Design(k.to_string()),
        }
    }
}

/// How a study is loaded: `--set` overrides of the base design, and `--force`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LoadOptions {
    /// `KEY=VALUE` overrides of the base design (`studies run --set`), applied to every point.
    pub overrides: Vec<String>,
    /// Size limits ([`crate::spec::limits`]).
    pub limits: Limits,
}

impl Study {
    /// Reads and resolves the study file at `path`.
    pub fn load(path: &Path) -> Result<Self, Error> {
        Self::load_with(path, &LoadOptions::default())
    }

    /// Reads and resolves the study file at `path` with `--set` overrides and limits.
    pub fn load_with(path: &Path, options: &LoadOptions) -> Result<Self, Error> {
        let source = crate::model::input_file::read_capped(
            path,
            crate::model::input_file::MAX_TOML_BYTES,
            "a study file",
        )?;
        Self::from_source_with(path, source, options)
    }

    /// Resolves study text (`path` locates the base design and names errors).
    pub fn from_source(path: &Path, source: String) -> Result<Self, Error> {
        Self::from_source_with(path, source, &LoadOptions::default())
    }

    /// Resolves study text with `--set` overrides and limits.
    pub fn from_source_with(
        path: &Path,
        source: String,
        options: &LoadOptions,
    ) -> Result<Self, Error> {
        let file = StudyFile::from_toml_str(&source, path)?;
        Self::from_study_file(path, source, file, options)
    }

    /// Resolves an already parsed study file (`source` is the text errors are located in: the
    /// study file, or an optimisation file that holds the same sections).
    pub fn from_study_file(
        path: &Path,
        source: String,
        file: StudyFile,
        options: &LoadOptions,
    ) -> Result<Self, Error> {
        let limits = options.limits;
        let err = |key: &str, m: String| error_at(path, &source, key, m);
        if file.name.trim().is_empty()
            || file.name.contains(['/', '\\'])
            || file.name.starts_with('.')
        {
            return Err(err(
                "name",
                format!(
                    "must be a plain non-empty name (it names out/<name>/), got {:?}",
                    file.name
                ),
            ));
        }
        let base_design_path = find_base_design(path, &file.base_design).ok_or_else(|| {
            err(
                "base_design",
                format!(
                    "design file `{}` not found next to the study file nor in geometry/",
                    file.base_design
                ),
            )
        })?;
        let base_source = crate::model::input_file::read_capped(
            &base_design_path,
            crate::model::input_file::MAX_TOML_BYTES,
            "a design file",
        )?;
        let overrides = options
            .overrides
            .iter()
            .map(|o| rmct_core::design::parse_override(o))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| Error::argument("--set", e.to_string()))?;
        // a swept key cannot be set: said before the base design (with the value) is checked
        let sweep = Sweep::parse_with(&file.sweep, &source, path, limits)?;
        if let Some((k, _)) = overrides
            .iter()
            .find(|(k, _)| sweep.params.iter().any(|p| &p.key == k))
        {
            return Err(Error::argument(
                "--set",
                format!("`{k}` is swept by the study: set it there, or sweep another key"),
            ));
        }
        let unresolved_base =
            Design::from_toml_str_with(&base_source, &overrides).map_err(|e| Error::Design {
                path: base_design_path.clone(),
                error: e,
            })?;
        // parses: the design above did
        let base_doc: toml::Table = toml::from_str(&base_source).map_err(|e| Error::Design {
            path: base_design_path.clone(),
            error: rmct_core::Error::new(rmct_core::ErrorKind::Parse {
                line: None,
                key: None,
                message: e.to_string(),
            }),
        })?;
        let mut base_design = unresolved_base.clone();
        crate::model::table_file::resolve_table_path(&mut base_design, &base_design_path);
        for p in &sweep.params {
            crate::spec::params::check_param(p, &base_source, &|k, m| err(k, m))?;
        }
        let m = &file.metrics;
        let swept = |k: &str| sweep.params.iter().any(|p| p.key == k);
        let alpha_deg = m.alpha_deg.to_vec();
        if alpha_deg.is_empty() {
            return Err(err("metrics.alpha_deg", "empty list".into()));
        }
        if let Some(a) = alpha_deg
            .iter()
            .find(|a| !a.is_finite() || a.abs() > MAX_ALPHA_DEG)
        {
            return Err(err(
                "metrics.alpha_deg",
                format!("|alpha| must be at most {MAX_ALPHA_DEG} deg (twice the paper's reconfiguration range of 30 deg), got {a}"),
            ));
        }
        if swept(ALPHA_COLUMN) && alpha_deg.len() > 1 {
            return Err(err(
                "metrics.alpha_deg",
                "alpha is swept as operating.alpha_deg: give one value here or none".into(),
            ));
        }
        if !(m.duration_s.is_finite() && m.duration_s > 0.0) {
            return Err(err(
                "metrics.duration_s",
                format!("must be > 0, got {}", m.duration_s),
            ));
        }
        if !(m.window_s > 0.0 && m.window_s <= m.duration_s) {
            return Err(err(
                "metrics.window_s",
                format!(
                    "must be in (0, duration_s = {}], got {}",
                    m.duration_s, m.window_s
                ),
            ));
        }
        if m.theta_h_steps < 4 || m.twist_steps < 8 {
            return Err(err(
                "metrics",
                "theta_h_steps must be >= 4 and twist_steps >= 8".into(),
            ));
        }
        for (key, n, soft) in [
            (
                "metrics.theta_h_steps",
                m.theta_h_steps,
                limits::MAX_THETA_H_STEPS,
            ),
            (
                "metrics.twist_steps",
                m.twist_steps,
                limits::MAX_TWIST_STEPS,
            ),
        ] {
            limits
                .count("steps", n as u64, soft, Some(limits::HARD_MAX_STATIC_STEPS))
                .map_err(|msg| err(key, msg))?;
        }
        for (key, v, max) in [
            (
                "metrics.magnet_density_kg_per_m3",
                m.magnet_density_kg_per_m3,
                30_000.0,
            ),
            (
                "metrics.steel_density_kg_per_m3",
                m.steel_density_kg_per_m3,
                30_000.0,
            ),
            (
                "metrics.magnet_cost_usd_per_kg",
                m.magnet_cost_usd_per_kg,
                1e6,
            ),
        ] {
            // densities: the densest element (osmium) is 22 600 kg/m³
            let ok =
                v.is_finite() && v <= max && (v > 0.0 || (v == 0.0 && key.ends_with("per_kg")));
            if !ok {
                return Err(err(key, format!("must be in (0, {max}], got {v}")));
            }
        }
        limits
            .amount("a simulated time [s]", m.duration_s, limits::MAX_DURATION_S)
            .map_err(|msg| err("metrics.duration_s", msg))?;
        let dynamic_possible =
            file.models.dynamic != DynamicChoice::None || swept("models.dynamic");
        let metrics: Vec<Metric> = match &m.compute {
            Some(list) => {
                if list.is_empty() {
                    return Err(err("metrics.compute", "empty list of metrics".into()));
                }
                if let Some(d) = list.iter().find(|x| x.is_dynamic()) {
                    if !dynamic_possible {
                        return Err(err(
                            "metrics.compute",
                            format!(
                                "`{}` needs models.dynamic = \"reduced\" or \"rigid\"",
                                d.name()
                            ),
                        ));
                    }
                }
                Metric::ALL
                    .into_iter()
                    .filter(|x| list.contains(x))
                    .collect()
            }
            None => Metric::ALL
                .into_iter()
                .filter(|x| !x.is_dynamic() || dynamic_possible)
                .filter(|x| !x.is_mass())
                .filter(|x| !x.is_hydro() || base_design.propeller.hydro.is_some())
                .collect(),
        };
        let verify = crate::spec::verify::resolve(&file, &metrics, &swept, &err)?;
        let mut columns: Vec<String> = sweep.params.iter().map(|p| p.key.clone()).collect();
        let add_alpha = !swept(ALPHA_COLUMN);
        if add_alpha {
            columns.push(ALPHA_COLUMN.to_string());
        }
        let sweep_points = sweep.count().unwrap_or(u64::MAX);
        let alphas = if add_alpha { alpha_deg.len() as u64 } else { 1 };
        let point_count = sweep_points.saturating_mul(alphas);
        limits
            .count(
                "design points",
                point_count,
                limits::MAX_POINTS,
                Some(limits::HARD_MAX_POINTS),
            )
            .map_err(|msg| err("metrics.alpha_deg", format!("with these angles, {msg}")))?;
        let column_kinds = columns.iter().map(|c| Column::of(c)).collect();
        Ok(Study {
            column_kinds,
            base_doc,
            unresolved_base,
            data: Arc::default(),
            name: file.name.clone(),
            description: file.description.clone(),
            path: path.to_path_buf(),
            base_design_path,
            base_design,
            models: file.models.clone(),
            sweep,
            metrics,
            operating: Operating {
                alpha_deg,
                voltage_v: m.voltage_v,
                load_torque_nm: m.load_torque_nm,
                duration_s: m.duration_s,
                window_s: m.window_s,
            },
            static_options: StaticOptions {
                theta_h_steps: m.theta_h_steps,
                twist_steps: m.twist_steps,
            },
            mass_keys: crate::model::mass::MassKeys {
                magnet_density_kg_per_m3: m.magnet_density_kg_per_m3,
                steel_density_kg_per_m3: m.steel_density_kg_per_m3,
                magnet_cost_usd_per_kg: m.magnet_cost_usd_per_kg,
            },
            columns,
            overrides,
            verify,
            point_count: point_count as usize,
            add_alpha,
            source,
            base_source,
        })
    }

    /// Number of design points.
    pub fn point_count(&self) -> usize {
        self.point_count
    }

    /// Design point `i` (< [`Study::point_count`]), computed from its index.
    pub fn point(&self, i: usize) -> DesignPoint {
        let mut values;
        if self.add_alpha {
            let n = self.operating.alpha_deg.len();
            values = self.sweep.point(i / n);
            values.push(toml::Value::Float(self.operating.alpha_deg[i % n]));
        } else {
            values = self.sweep.point(i);
        }
        DesignPoint { index: i, values }
    }

    /// Every design point, in order, computed one at a time.
    pub fn points(&self) -> impl ExactSizeIterator<Item = DesignPoint> + '_ {
        (0..self.point_count).map(|i| self.point(i))
    }

    /// SHA-256 (hex) of the study text followed by the base design text (and, when the base
    /// design has a `[coupling_table]`, the table file's bytes: a changed table is a new study).
    pub fn input_sha256(&self) -> String {
        let mut h = Sha256::new()
            .chain_update(&self.source)
            .chain_update(&self.base_source);
        if let Some(t) = &self.base_design.coupling_table {
            if let Ok(bytes) = std::fs::read(&t.file) {
                h.update(&bytes);
            }
        }
        hex(&h.finalize())
    }

    /// A human-readable account of the resolved study (for `studies check`).
    pub fn describe(&self) -> String {
        use crate::number::fmt_value;
        let mut s = format!("study `{}`: {}\n", self.name, self.description);
        s.push_str(&format!(
            "base design: {} (`{}`)\n",
            self.base_design_path.display(),
            self.base_design.name
        ));
        s.push_str(&format!(
            "models: coupling = {}, dynamic = {}\n",
            self.models.coupling.as_str(),
            self.models.dynamic.as_str()
        ));
        s.push_str(&crate::spec::verify::describe(
            &self.models,
            self.verify.as_ref(),
        ));
        s.push_str(&format!(
            "sweep: {}, {} design points\n",
            self.sweep.mode.as_str(),
            self.point_count
        ));
        for p in &self.sweep.params {
            let vals = match &p.spec {
                ParamSpec::List(v) => v.iter().map(fmt_value).collect::<Vec<_>>().join(", "),
                ParamSpec::Uniform { min, max, integer } => format!(
                    "uniform [{min}, {max}]{}",
                    if *integer { " integers" } else { "" }
                ),
            };
            s.push_str(&format!("  {} = [{vals}]\n", p.key));
        }
        s.push_str(&format!("columns: point, {}\n", self.columns.join(", ")));
        s.push_str(&format!(
            "metrics: {}\n",
            self.metrics
                .iter()
                .map(|m| m.name())
                .collect::<Vec<_>>()
                .join(", ")
        ));
        let o = &self.operating;
        s.push_str(&format!(
            "operating: alpha_deg = {:?}, voltage_v = {}, load_torque_nm = {}, duration_s = {}, window_s = {}\n",
            o.alpha_deg, o.voltage_v, o.load_torque_nm, o.duration_s, o.window_s
        ));
        s
    }

    /// The default output directory `out/<name>/`.
    pub fn default_out_dir(&self) -> PathBuf {
        Path::new("out").join(&self.name)
    }

    /// The resolved inputs of design point `p`: design overrides, operating point and models.
    /// A value of the wrong type for its column (the sweep's checks refuse them when the study
    /// is loaded) is an error naming the column.
    pub fn point_inputs(&self, p: &DesignPoint) -> Result<PointInputs, Error> {
        let mut inputs = PointInputs {
            overrides: self.overrides.clone(),
            alpha_deg: self.operating.alpha_deg[0],
            voltage_v: self.operating.voltage_v,
            load_torque_nm: self.operating.load_torque_nm,
            coupling: self.models.coupling,
            dynamic: self.models.dynamic,
        };
        for ((column, key), v) in self.column_kinds.iter().zip(&self.columns).zip(&p.values) {
            let number = || {
                as_f64(v).ok_or_else(|| Error::argument(key, format!("expected a number, got {v}")))
            };
            let name = || {
                v.as_str()
                    .ok_or_else(|| Error::argument(key, format!("expected a model name, got {v}")))
            };
            match column {
                Column::AlphaDeg => inputs.alpha_deg = number()?,
                Column::VoltageV => inputs.voltage_v = number()?,
                Column::LoadTorqueNm => inputs.load_torque_nm = number()?,
                Column::Coupling => {
                    inputs.coupling = name()?
                        .parse()
                        .map_err(|e: String| Error::argument(key, e))?
                }
                Column::Dynamic => {
                    let n = name()?;
                    inputs.dynamic = DynamicChoice::parse(n).ok_or_else(|| {
                        Error::argument(key, format!("unknown dynamic model `{n}`"))
                    })?
                }
                Column::Design(k) => inputs.overrides.push((k.clone(), v.clone())),
            }
        }
        Ok(inputs)
    }

    /// The validated design of a point with design overrides `overrides` (the `--set` ones
    /// first, [`PointInputs::overrides`]), its table path resolved: the base design's text is
    /// parsed once per study, each point sets its values on a copy
    /// (`rmct_core::Design::from_toml_str_with` on the parsed table, with the same errors).
    pub fn point_design(
        &self,
        overrides: &[(String, toml::Value)],
    ) -> Result<Design, rmct_core::Error> {
        let mut design = if overrides.is_empty() {
            self.unresolved_base.clone()
        } else {
            let mut doc = self.base_doc.clone();
            for (key, value) in overrides {
                rmct_core::design::set_dotted(&mut doc, key, value.clone())?;
            }
            let design: Design =
                toml::Value::Table(doc)
                    .try_into()
                    .map_err(|e: toml::de::Error| {
                        let key = overrides
                            .iter()
                            .map(|(k, _)| k.as_str())
                            .collect::<Vec<_>>()
                            .join(", ");
                        rmct_core::Error::new(rmct_core::ErrorKind::Override {
                            key,
                            message: e.message().trim().to_string(),
                        })
                    })?;
            design.validate().map_err(|e| {
                e.from_overrides(overrides.iter().map(|(k, _)| k.as_str()))
                    .with_line_from(&self.base_source)
            })?;
            design
        };
        crate::model::table_file::resolve_table_path(&mut design, &self.base_design_path);
        Ok(design)
    }
}

/// What one design point runs with.
#[derive(Debug, Clone, PartialEq)]
pub struct PointInputs {
    /// Dotted design overrides applied to the base design.
    pub overrides: Vec<(String, toml::Value)>,
    /// α [deg].
    pub alpha_deg: f64,
    /// Motor voltage [V].
    pub voltage_v: f64,
    /// Load torque [N·m].
    pub load_torque_nm: f64,
    /// Coupling model.
    pub coupling: CouplingKind,
    /// Dynamic model.
    pub dynamic: DynamicChoice,
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}
