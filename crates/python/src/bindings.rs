//! The extension module `rmct._rmct`: one function per command, each calling the library
//! functions its `studies` command calls. Arguments arrive validated for type by PyO3 and in
//! the command line's units (degrees, seconds, volts); results leave as whole columns
//! (`(name, kind, data)`: `data` is the column's native-endian bytes for `f8`, `i8` and `b1`,
//! a list of `str | None` for `str`), which `rmct/_frames.py` turns into DataFrames.

use crate::columns::{self, Column, Columns};
use crate::errors::{argument, to_py};
use crate::interrupt;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};
use rmct_core::{CouplingKind, Named};
use rmct_study::commands::simulate::{simulate_loaded, SimulateRequest};
use rmct_study::model::models::{build_coupling, DynamicKind};
use rmct_study::spec::design_file::{describe, load_design, LoadedDesign};
use rmct_study::{find_study, Limits, LoadOptions, Metric, Observer, PointResult, Runner, Study};
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// A loaded, validated design file with its `--set` overrides applied.
#[pyclass(frozen, name = "Design", module = "rmct._rmct")]
pub struct PyDesign {
    loaded: LoadedDesign,
    overrides: Vec<String>,
}

#[pymethods]
impl PyDesign {
    /// The design's `name`.
    #[getter]
    fn name(&self) -> String {
        self.loaded.design.name.clone()
    }
    /// The design file.
    #[getter]
    fn path(&self) -> PathBuf {
        self.loaded.path.clone()
    }
    /// The file's text (before the overrides).
    #[getter]
    fn source(&self) -> String {
        self.loaded.source.clone()
    }
    /// The overrides, as `KEY=VALUE` (`studies --set`).
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.overrides.clone()
    }
    /// The resolved values in SI and the origin of each sourced one (`studies check`'s
    /// printout).
    fn describe(&self) -> String {
        describe(&self.loaded.design)
    }
    /// The resolved design as JSON (SI values).
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.loaded.design)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
    }
    /// `studies check`'s further checks: a `[coupling_table]` must form a grid.
    fn validate(&self, py: Python<'_>) -> PyResult<()> {
        if self.loaded.design.coupling_table.is_some() {
            rmct_study::model::models::build_table(&self.loaded.design)
                .map_err(|e| to_py(py, &e))?;
        }
        Ok(())
    }
    fn __repr__(&self) -> String {
        format!(
            "Design(name={:?}, path={:?}, overrides={:?})",
            self.loaded.design.name,
            self.loaded.path.display().to_string(),
            self.overrides
        )
    }
}

/// Reads and validates a design file, applying `KEY=VALUE` overrides.
#[pyfunction]
fn load(py: Python<'_>, path: PathBuf, overrides: Vec<String>) -> PyResult<PyDesign> {
    let loaded = load_design(&path, &overrides).map_err(|e| to_py(py, &e))?;
    Ok(PyDesign { loaded, overrides })
}

fn coupling_kind(py: Python<'_>, key: &str, s: &str) -> PyResult<CouplingKind> {
    CouplingKind::from_name(s).ok_or_else(|| {
        argument(
            py,
            key,
            format!(
                "unknown coupling `{s}` (expected {})",
                CouplingKind::expected()
            ),
        )
    })
}

/// Columns as `(name, kind, data)` tuples.
fn to_python<'py>(py: Python<'py>, cols: Columns) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for (name, col) in cols {
        let item = match col {
            Column::F64(v) => {
                let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_ne_bytes()).collect();
                (name, "f8", PyBytes::new(py, &bytes).into_any())
            }
            Column::I64(v) => {
                let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_ne_bytes()).collect();
                (name, "i8", PyBytes::new(py, &bytes).into_any())
            }
            Column::Bool(v) => {
                let bytes: Vec<u8> = v.iter().map(|&b| b as u8).collect();
                (name, "b1", PyBytes::new(py, &bytes).into_any())
            }
            Column::Str(v) => (name, "str", PyList::new(py, v)?.into_any()),
        };
        out.append(item)?;
    }
    Ok(out)
}

/// `studies torque`: torque–twist curves of the design's coupling law.
#[pyfunction]
fn torque<'py>(
    py: Python<'py>,
    design: &PyDesign,
    coupling: &str,
    alpha_deg: Vec<f64>,
    theta_h_deg: Vec<f64>,
    step_deg: f64,
) -> PyResult<Bound<'py, PyList>> {
    let kind = coupling_kind(py, "--coupling", coupling)?;
    let design = &design.loaded.design;
    let rows = interrupt::run(py, None, || {
        let law = build_coupling(design, kind)?;
        rmct_study::commands::torque::torque_curves(
            law.as_ref(),
            &alpha_deg,
            &theta_h_deg,
            step_deg,
        )
    })?
    .map_err(|e| to_py(py, &e))?;
    to_python(py, columns::torque(&rows))
}

/// `studies simulate`: the time series of one scenario, and what the run found.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    design: &PyDesign,
    model: &str,
    coupling: &str,
    voltage_v: f64,
    alpha_deg: f64,
    alpha_to_deg: Option<f64>,
    alpha_move_at_s: f64,
    duration_s: f64,
    dt_s: Option<f64>,
    sample_interval_s: f64,
    load_torque_nm: f64,
    bushing_load_friction: bool,
    force: bool,
) -> PyResult<(Bound<'py, PyList>, Bound<'py, PyDict>)> {
    Limits { force }
        .simulation(duration_s, sample_interval_s, dt_s)
        .map_err(|(flag, m)| argument(py, flag, m))?;
    let model = DynamicKind::from_name(model).ok_or_else(|| {
        argument(
            py,
            "--model",
            format!(
                "unknown model `{model}` (expected {})",
                DynamicKind::expected()
            ),
        )
    })?;
    let request = SimulateRequest {
        model,
        coupling: coupling_kind(py, "--coupling", coupling)?,
        voltage_v,
        alpha_deg,
        alpha_to_deg,
        alpha_move_at_s,
        duration_s,
        dt_s,
        sample_interval_s,
        load_torque_nm,
        bushing_load_friction,
        // the reduced model's journal friction is a `studies simulate` option off by default
        reduced_bushing_friction: false,
    };
    let loaded = &design.loaded;
    let run = interrupt::run(py, None, || simulate_loaded(loaded, &request))?
        .map_err(|e| to_py(py, &e))?;
    let info = PyDict::new(py);
    info.set_item("slip_margin", run.slip_margin)?;
    info.set_item("slip", run.slip.as_ref().map(|s| s.line()))?;
    Ok((
        to_python(py, columns::timeseries(&run.series.samples))?,
        info,
    ))
}

/// Collects the rows the runner writes, in order.
struct Collect<'a>(&'a mut Vec<PointResult>);

impl Observer for Collect<'_> {
    fn row_written(&mut self, row: &PointResult, _done: usize, _total: usize) {
        self.0.push(row.clone());
    }
}

/// `studies run`: runs a study into `out` (a temporary directory when `None`); the rows of
/// `results.csv` as columns, and the run's summary.
#[pyfunction]
fn run_study<'py>(
    py: Python<'py>,
    study: &str,
    out: Option<PathBuf>,
    jobs: Option<usize>,
    resume: bool,
    overrides: Vec<String>,
    force: bool,
) -> PyResult<(Bound<'py, PyList>, Bound<'py, PyDict>)> {
    let path = find_study(study).map_err(|e| to_py(py, &e))?;
    let cpus = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let jobs = match jobs {
        None => cpus,
        Some(0) => return Err(argument(py, "--jobs", "must be at least 1")),
        Some(j) if j > 1024 => {
            return Err(argument(
                py,
                "--jobs",
                format!("{j} is above the limit of 1024 threads"),
            ))
        }
        Some(j) => j,
    };
    let options = LoadOptions {
        overrides,
        limits: Limits { force },
    };
    let study = Study::load_with(&path, &options).map_err(|e| to_py(py, &e))?;
    let temp = match out {
        Some(_) => None,
        None => Some(
            tempfile::tempdir()
                .map_err(|e| to_py(py, &rmct_study::Error::io(std::env::temp_dir(), e)))?,
        ),
    };
    let dir = match (&out, &temp) {
        (Some(d), _) => d.clone(),
        (None, Some(t)) => t.path().to_path_buf(),
        (None, None) => unreachable!("a temporary directory when no out"),
    };
    let stop = Arc::new(AtomicBool::new(false));
    let study_ref = &study;
    let (stop_run, dir_run) = (stop.clone(), dir.clone());
    let result = interrupt::run(py, Some(&stop), move || {
        let mut rows = Vec::new();
        let summary = Runner::new(study_ref, dir_run)
            .resume(resume)
            .stop_flag(stop_run)
            .jobs(jobs)
            .observer(Collect(&mut rows))
            .run();
        summary.map(|s| (s, rows))
    });
    // Ctrl-C: the run has stopped cleanly and its files keep every finished row
    let (summary, rows) = result?.map_err(|e| to_py(py, &e))?;
    let mut all = if summary.resumed > 0 {
        let csv = summary
            .out_dir
            .join(rmct_study::output::export::files::RESULTS_CSV);
        let table =
            rmct_study::output::export::ResultsTable::read(&csv).map_err(|e| to_py(py, &e))?;
        columns::kept_rows(&study, &table, summary.resumed, 0, 1).map_err(|e| to_py(py, &e))?
    } else {
        Vec::new()
    };
    all.extend(rows);
    let info = PyDict::new(py);
    info.set_item("study", &study.name)?;
    info.set_item("path", &path)?;
    info.set_item("out_dir", out.as_ref().map(|_| summary.out_dir.clone()))?;
    info.set_item("points", summary.points)?;
    info.set_item("resumed", summary.resumed)?;
    info.set_item("evaluated", summary.evaluated)?;
    info.set_item("failed", summary.failed)?;
    info.set_item("interrupted", summary.interrupted)?;
    let cols = to_python(py, columns::results(&study, &all))?;
    drop(temp);
    Ok((cols, info))
}

/// The names of every metric a study can compute (`metrics.compute`).
#[pyfunction]
fn metric_names() -> Vec<&'static str> {
    Metric::ALL.iter().map(|m| m.name()).collect()
}

/// One design point: the design at one α, through the runner's own row evaluation (a study of
/// one point). The metrics by name (`None`: not defined), and `error`.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn evaluate<'py>(
    py: Python<'py>,
    design: &PyDesign,
    metrics: Vec<String>,
    alpha_deg: f64,
    coupling: &str,
    dynamic: &str,
    voltage_v: f64,
    load_torque_nm: f64,
    duration_s: f64,
    window_s: f64,
) -> PyResult<Bound<'py, PyDict>> {
    coupling_kind(py, "coupling", coupling)?;
    for m in &metrics {
        if !Metric::ALL.iter().any(|k| k.name() == m) {
            return Err(argument(
                py,
                "metrics",
                format!(
                    "unknown metric `{m}` (expected one of {})",
                    metric_names().join(", ")
                ),
            ));
        }
    }
    if metrics.is_empty() {
        return Err(argument(py, "metrics", "empty list of metrics"));
    }
    let path = &design.loaded.path;
    let file = path
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    // a one-point study of this design: the same `evaluate` the runner calls for each row
    let mut text = format!(
        "name = \"evaluate\"\nbase_design = {}\n[models]\ncoupling = {}\ndynamic = {}\n[sweep]\n\"operating.alpha_deg\" = [{}]\n[metrics]\ncompute = [",
        toml::Value::String(file),
        toml::Value::String(coupling.into()),
        toml::Value::String(dynamic.into()),
        toml::Value::Float(alpha_deg)
    );
    text += &metrics
        .iter()
        .map(|m| toml::Value::String(m.clone()).to_string())
        .collect::<Vec<_>>()
        .join(", ");
    text += &format!(
        "]\nvoltage_v = {}\nload_torque_nm = {}\nduration_s = {}\nwindow_s = {}\n",
        toml::Value::Float(voltage_v),
        toml::Value::Float(load_torque_nm),
        toml::Value::Float(duration_s),
        toml::Value::Float(window_s)
    );
    let study_path = path
        .parent()
        .unwrap_or(std::path::Path::new(""))
        .join("(evaluate).toml");
    let options = LoadOptions {
        overrides: design.overrides.clone(),
        limits: Limits::default(),
    };
    let study = Study::from_source_with(&study_path, text, &options).map_err(|e| to_py(py, &e))?;
    let study_ref = &study;
    let row = interrupt::run(py, None, || {
        rmct_study::evaluate(study_ref, &study_ref.point(0))
    })?;
    let out = PyDict::new(py);
    for (m, v) in study.metrics.iter().zip(&row.metrics) {
        out.set_item(m.name(), *v)?;
    }
    out.set_item("error", row.error)?;
    Ok(out)
}

/// `studies compare A B` at the network fidelity: per-pose columns, the markdown report and
/// the summary numbers.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn compare<'py>(
    py: Python<'py>,
    a: PathBuf,
    b: PathBuf,
    coupling_a: &str,
    coupling_b: &str,
    alpha_deg: Vec<f64>,
    theta_h_deg: Vec<f64>,
    step_deg: f64,
) -> PyResult<(Bound<'py, PyList>, String, Bound<'py, PyDict>)> {
    use rmct_study::commands::compare::{compare, grid_poses, to_markdown, Side};
    let ka = coupling_kind(py, "--coupling-a", coupling_a)?;
    let kb = coupling_kind(py, "--coupling-b", coupling_b)?;
    let work = || -> Result<_, rmct_study::Error> {
        let is_table =
            |p: &std::path::Path| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv"));
        // the sides and poses as `studies compare` picks them (crates/cli/src/compare.rs)
        let side = |p: &std::path::Path, kind: CouplingKind| -> Result<Side, rmct_study::Error> {
            if is_table(p) {
                return Side::table(p);
            }
            let loaded = load_design(p, &[])?;
            Ok(Side::Law {
                label: format!("{} ({})", loaded.design.name, kind.as_str()),
                law: build_coupling(&loaded.design, kind)?,
            })
        };
        let reference = side(&a, ka)?;
        let candidate = side(&b, kb)?;
        let poses = match (reference.poses(), candidate.poses()) {
            (Some(p), _) | (None, Some(p)) => p,
            (None, None) => {
                let Side::Law { law, .. } = &reference else {
                    unreachable!("a side without poses is a law")
                };
                for &x in &alpha_deg {
                    for s in [&reference, &candidate] {
                        if let Side::Law { law, .. } = s {
                            rmct_study::model::models::check_alpha_range(
                                law.as_ref(),
                                x.to_radians(),
                                "--alpha-deg",
                            )?;
                        }
                    }
                }
                grid_poses(&alpha_deg, &theta_h_deg, step_deg, law.pole_count())?
            }
        };
        compare(&reference, &candidate, &poses)
    };
    let c = interrupt::run(py, None, work)?.map_err(|e| to_py(py, &e))?;
    let mut csv = Vec::new();
    rmct_study::commands::compare::write_points_csv(&mut csv, &c)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    let cols = csv_columns(py, &csv)?;
    let info = PyDict::new(py);
    info.set_item("reference", &c.reference)?;
    info.set_item("candidate", &c.candidate)?;
    info.set_item("pose_count", c.pose_count)?;
    info.set_item("reference_peak_nm", c.reference_peak_nm)?;
    info.set_item("rms_propeller_nm", c.rms_propeller_nm)?;
    info.set_item("rms_propeller_pct", c.rms_propeller_pct)?;
    Ok((cols, to_markdown(&c), info))
}

/// Numeric columns of a CSV this process just wrote in memory (numbers in shortest
/// round-trip form, so parsing gives the values back bit for bit; empty cells are NaN).
fn csv_columns<'py>(py: Python<'py>, csv: &[u8]) -> PyResult<Bound<'py, PyList>> {
    let text = String::from_utf8_lossy(csv);
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap_or_default()
        .split(',')
        .map(String::from)
        .collect();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
    for line in lines {
        for (c, cell) in cols.iter_mut().zip(line.split(',')) {
            c.push(cell.parse().unwrap_or(f64::NAN));
        }
    }
    to_python(
        py,
        header
            .into_iter()
            .zip(cols)
            .map(|(n, v)| (n, Column::F64(v)))
            .collect(),
    )
}

/// A CSV file the engine wrote, as whole columns: a column of empty cells is `str` (`None`), a
/// column whose every cell parses as an integer `i8`, as a number (an empty cell NaN) `f8`, else
/// `str` (`None` for an empty cell). The engine writes each number in its shortest round-trip
/// form, so the parse gives back its bits.
fn file_columns(py: Python<'_>, path: &std::path::Path) -> PyResult<Columns> {
    let table = rmct_study::output::export::ResultsTable::read(path).map_err(|e| to_py(py, &e))?;
    let mut out: Columns = Vec::with_capacity(table.headers.len());
    for (i, name) in table.headers.iter().enumerate() {
        let cells: Vec<&str> = table
            .rows
            .iter()
            .map(|r| r.get(i).map_or("", String::as_str))
            .collect();
        let text = || {
            Column::Str(
                cells
                    .iter()
                    .map(|c| (!c.is_empty()).then(|| c.to_string()))
                    .collect(),
            )
        };
        let col = if cells.iter().all(|c| c.is_empty()) {
            text()
        } else if let Some(v) = cells
            .iter()
            .map(|c| c.parse::<i64>().ok())
            .collect::<Option<Vec<_>>>()
        {
            Column::I64(v)
        } else if let Some(v) = cells
            .iter()
            .map(|c| {
                if c.is_empty() {
                    Some(f64::NAN)
                } else {
                    c.parse::<f64>().ok()
                }
            })
            .collect::<Option<Vec<_>>>()
        {
            Column::F64(v)
        } else {
            text()
        };
        out.push((name.clone(), col));
    }
    Ok(out)
}

/// `studies optimize`: runs an optimisation file into `out` (its default `out/<name>/` when
/// `None`); `front.csv` and `history.csv` as columns, and the run's summary.
#[pyfunction]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn optimize<'py>(
    py: Python<'py>,
    file: &str,
    out: Option<PathBuf>,
    jobs: Option<usize>,
    resume: bool,
    export_designs: bool,
    overrides: Vec<String>,
    force: bool,
) -> PyResult<(Bound<'py, PyList>, Bound<'py, PyList>, Bound<'py, PyDict>)> {
    use rmct_study::optimize::{optimize as run_optimize, OptimizeOptions, OptimizeStudy};
    struct Quiet;
    impl rmct_study::optimize::OptimizeObserver for Quiet {}
    let path = find_study(file).map_err(|e| to_py(py, &e))?;
    let jobs = match jobs {
        None => std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1),
        Some(0) => return Err(argument(py, "--jobs", "must be at least 1")),
        Some(j) if j > 1024 => {
            return Err(argument(
                py,
                "--jobs",
                format!("{j} is above the limit of 1024 threads"),
            ))
        }
        Some(j) => j,
    };
    let os = OptimizeStudy::load(
        &path,
        &LoadOptions {
            overrides,
            limits: Limits { force },
        },
    )
    .map_err(|e| to_py(py, &e))?;
    let dir = out.unwrap_or_else(|| os.default_out_dir());
    let stop = Arc::new(AtomicBool::new(false));
    let options = OptimizeOptions {
        jobs,
        resume,
        export_designs,
        stop: stop.clone(),
    };
    let (os_ref, dir_ref) = (&os, &dir);
    let summary = interrupt::run(py, Some(&stop), move || {
        run_optimize(os_ref, dir_ref, &options, &mut Quiet)
    })?
    .map_err(|e| to_py(py, &e))?;
    let front = to_python(py, file_columns(py, &summary.out_dir.join("front.csv"))?)?;
    let history = to_python(py, file_columns(py, &summary.out_dir.join("history.csv"))?)?;
    let info = PyDict::new(py);
    info.set_item("path", &path)?;
    info.set_item("out_dir", &summary.out_dir)?;
    info.set_item("evaluations", summary.evaluations)?;
    info.set_item("resumed_generations", summary.resumed_generations)?;
    info.set_item("feasible", summary.feasible)?;
    info.set_item("front_size", summary.front_size)?;
    info.set_item("interrupted", summary.interrupted)?;
    Ok((front, history, info))
}

/// `find_study`: the study file `studies run NAME` runs.
#[pyfunction]
fn resolve_study(py: Python<'_>, name: &str) -> PyResult<PathBuf> {
    find_study(name).map_err(|e| to_py(py, &e))
}

/// The engine's extension module; the API is the `rmct` package around it.
#[pymodule(name = "_rmct")]
pub mod rmct_ext {
    #[pymodule_export]
    use super::{
        compare, evaluate, load, metric_names, optimize, resolve_study, run_study, simulate,
        torque, PyDesign,
    };
}
