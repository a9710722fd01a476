//! The propeller in water at the edge: the `[propeller.hydro]` table file, the
//! [`PropellerLoad`] of a design, the slip check of a dynamic run and the hydro metrics.
//!
//! Metrics (definitions in `docs/metrics.md`), at the operating point of the row (voltage U,
//! constant α, extra load Γ_load), with P(α) = `slip_torque_nm` (the law's pull-out torque at
//! the worst propeller angle) and the closed-form steady state of rmct-hydro's `operating`:
//! - `slip_margin` = P(α) / T_h, T_h = Γ_Fh(ω) + Q(ω) + Γ_load the steady propeller-axis load;
//! - `slips` = 1 if the row's dynamic run loses synchronism (`rmct_core::slip`), else 0; without
//!   a dynamic model, 1 if `slip_margin` < 1;
//! - `max_speed_before_slip_rpm`: the speed where Γ_Fh + Q + Γ_load = P(α);
//! - `thrust_n`, `thrust_axial_n` (T·cos α), `thrust_lateral_n` (T·sin α), `hydro_torque_nm`:
//!   at the steady state.

use crate::error::{Error, Unavailable};
use crate::model::data_files::DataFiles;
use crate::model::metrics::LawStatics;
use rmct_core::slip::{detect_slip, SlipEvent};
use rmct_core::{CouplingLaw, Design, PropellerLoad, Scenario, TimeSeries};
use rmct_hydro::{OpenWaterPropeller, OpenWaterTable};
use std::path::Path;
use std::sync::Arc;

/// Reads a K_T/K_Q table: CSV rows `J,K_T,K_Q`; `#` comments, blank lines and one header line
/// (a first row that is not numbers) are skipped. Errors name the file and the line.
pub fn read_table(path: &Path) -> Result<OpenWaterTable, Error> {
    let text = crate::model::input_file::read_capped(
        path,
        crate::model::input_file::MAX_TABLE_BYTES,
        "a K_T/K_Q table",
    )?;
    parse_table(&text, path)
}

/// [`read_table`] on text (`path` for messages), read with the csv crate (fields trimmed,
/// quoted fields allowed); a `#` ends the row's data (a comment to the end of the line).
pub fn parse_table(text: &str, path: &Path) -> Result<OpenWaterTable, Error> {
    let err = |line: usize, message: String| Error::DataFile {
        path: path.to_path_buf(),
        line: Some(line),
        message,
    };
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .terminator(csv::Terminator::Any(b'\n'))
        .from_reader(text.as_bytes());
    let mut rows = Vec::new();
    let mut lines = Vec::new();
    let mut header_seen = false;
    // the 1-based line where a record starts (the reader counts neither the blank lines it
    // skips nor, in its position, the line breaks before the record)
    let line_at = |p: Option<&csv::Position>| {
        let bytes = text.as_bytes();
        let mut byte = p.map_or(0, |p| p.byte() as usize).min(bytes.len());
        while byte < bytes.len() && matches!(bytes[byte], b'\n' | b'\r') {
            byte += 1;
        }
        1 + bytes[..byte].iter().filter(|&&b| b == b'\n').count()
    };
    for record in reader.records() {
        let record = record.map_err(|e| err(line_at(e.position()), format!("not CSV: {e}")))?;
        let line = line_at(record.position());
        // the fields before a `#` (a comment after the data)
        let mut fields: Vec<&str> = Vec::new();
        for f in record.iter() {
            match f.split_once('#') {
                Some((data, _)) => {
                    fields.push(data.trim());
                    break;
                }
                None => fields.push(f),
            }
        }
        if fields.len() == 1 && fields[0].is_empty() {
            continue;
        }
        let nums: Result<Vec<f64>, _> = fields.iter().map(|f| f.parse::<f64>()).collect();
        match nums {
            Ok(v) if v.len() == 3 => {
                rows.push((v[0], v[1], v[2]));
                lines.push(line);
            }
            Ok(v) => {
                return Err(err(
                    line,
                    format!("expected 3 columns (J, K_T, K_Q), got {}", v.len()),
                ))
            }
            Err(_) if rows.is_empty() && !header_seen => header_seen = true,
            Err(_) => {
                return Err(err(
                    line,
                    format!("not three numbers: `{}`", fields.join(",")),
                ))
            }
        }
    }
    OpenWaterTable::new(&rows).map_err(|e| match e {
        rmct_hydro::Error::Table { row, message } => {
            let line = lines.get(row).copied().or(lines.last().copied());
            Error::DataFile {
                path: path.to_path_buf(),
                line,
                message,
            }
        }
        other => Error::Hydro(other),
    })
}

/// The hydrodynamic load of `design` (`None` without `[propeller.hydro]`). A `table` is read
/// relative to the directory of `design_path`; without a path, a table design is an error.
pub fn propeller_load(
    design: &Design,
    design_path: Option<&Path>,
) -> Result<Option<Arc<dyn PropellerLoad>>, Error> {
    propeller_load_with(design, design_path, &DataFiles::default())
}

/// [`propeller_load`], the table file read through `data` (once per study).
pub fn propeller_load_with(
    design: &Design,
    design_path: Option<&Path>,
    data: &DataFiles,
) -> Result<Option<Arc<dyn PropellerLoad>>, Error> {
    let Some(h) = &design.propeller.hydro else {
        return Ok(None);
    };
    let table = match (&h.table, design_path) {
        (Some(name), Some(p)) => {
            let dir = p.parent().unwrap_or(Path::new("."));
            Some(OpenWaterTable::clone(
                &*data.open_water_table(&dir.join(name), read_table)?,
            ))
        }
        (Some(name), None) => {
            return Err(Error::Unavailable(Unavailable::TableWithoutDesignPath {
                name: name.clone(),
            }))
        }
        (None, _) => None,
    };
    let p = OpenWaterPropeller::from_design(h, table)?;
    Ok(Some(Arc::new(p)))
}

/// The law's pull-out twist as a function of α over the range of `scenario`'s α profile: the
/// static pull-out search at 5 angles across the range, the nearest one used.
pub fn pull_out_twist_fn(
    law: &dyn CouplingLaw,
    scenario: &Scenario,
) -> impl Fn(f64) -> f64 + use<> {
    pull_out_twist_fn_with(law, scenario, &LawStatics::default())
}

/// [`pull_out_twist_fn`] with the run's static sampling and known static metrics
/// ([`LawStatics::at`]).
pub fn pull_out_twist_fn_with(
    law: &dyn CouplingLaw,
    scenario: &Scenario,
    statics: &LawStatics,
) -> impl Fn(f64) -> f64 + use<> {
    let a0 = scenario.alpha.at(0.0).alpha_rad;
    let a1 = scenario.alpha.at(scenario.duration_s).alpha_rad;
    let (lo, hi) = (a0.min(a1), a0.max(a1));
    let n = if hi > lo { 5 } else { 1 };
    let table: Vec<(f64, f64)> = (0..n)
        .map(|k| {
            let a = if n == 1 {
                lo
            } else {
                lo + (hi - lo) * k as f64 / (n - 1) as f64
            };
            let s = statics.at(law, a);
            (a, s.pullout_twist_deg.abs().to_radians())
        })
        .collect();
    move |alpha: f64| {
        table
            .iter()
            .min_by(|x, y| (x.0 - alpha).abs().total_cmp(&(y.0 - alpha).abs()))
            .map(|x| x.1)
            .unwrap_or(f64::INFINITY)
    }
}

/// The first loss of synchronism of a run of `scenario` with `law` (see `rmct_core::slip`).
pub fn slip_of_run(
    law: &dyn CouplingLaw,
    scenario: &Scenario,
    ts: &TimeSeries,
) -> Option<SlipEvent> {
    let po = pull_out_twist_fn(law, scenario);
    detect_slip(ts, law.pole_count(), &po)
}

/// The closed-form hydro metrics of one row (module doc); `None` where undefined (no steady
/// state: the motor cannot turn the load).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HydroMetrics {
    /// P(α) / T_h [-].
    pub slip_margin: Option<f64>,
    /// [r/min]
    pub max_speed_before_slip_rpm: Option<f64>,
    /// [N]
    pub thrust_n: Option<f64>,
    /// [N]
    pub thrust_axial_n: Option<f64>,
    /// [N]
    pub thrust_lateral_n: Option<f64>,
    /// [N·m]
    pub hydro_torque_nm: Option<f64>,
}

/// The hydro metrics at voltage `voltage_v`, constant α, extra load `extra_load_nm`, with the
/// law's pull-out torque `pull_out_nm` at α (module doc).
pub fn hydro_metrics(
    design: &Design,
    load: Option<&dyn PropellerLoad>,
    law: &dyn CouplingLaw,
    alpha_rad: f64,
    voltage_v: f64,
    extra_load_nm: f64,
    pull_out_nm: f64,
) -> HydroMetrics {
    use rmct_hydro::operating::{max_speed_before_slip, steady_state};
    let projection = if law.energy_consistent() {
        rmct_core::Projection::Energy
    } else {
        rmct_core::Projection::Paper
    };
    let ss = steady_state(
        design,
        load,
        extra_load_nm,
        projection,
        alpha_rad,
        voltage_v,
    );
    let w_max = max_speed_before_slip(design, load, extra_load_nm, pull_out_nm);
    let (axial, lateral) = match ss {
        Some(s) => {
            let (a, l) =
                rmct_core::propeller_load::thrust_components_n(s.hydro.thrust_n, alpha_rad);
            (Some(a), Some(l))
        }
        None => (None, None),
    };
    HydroMetrics {
        slip_margin: ss
            .filter(|s| s.coupling_torque_nm > 0.0)
            .map(|s| pull_out_nm / s.coupling_torque_nm),
        max_speed_before_slip_rpm: w_max.map(rmct_core::units::rad_per_s_to_rpm),
        thrust_n: ss.map(|s| s.hydro.thrust_n),
        thrust_axial_n: axial,
        thrust_lateral_n: lateral,
        hydro_torque_nm: ss.map(|s| s.hydro.torque_nm),
    }
}

/// `slip_margin` over a scenario's α range: the minimum of P(α)/T_h(α) at 5 angles evenly
/// spread from the smallest to the largest α the profile reaches (one angle for constant α),
/// each with its own closed-form steady state at `voltage_v` and pull-out torque P(α).
/// `None` where no steady state exists at some angle.
pub fn min_slip_margin_over(
    design: &Design,
    load: Option<&dyn PropellerLoad>,
    law: &dyn CouplingLaw,
    scenario: &Scenario,
    voltage_v: f64,
) -> Option<f64> {
    let statics = LawStatics::default();
    min_slip_margin_over_with(design, load, law, scenario, voltage_v, &statics)
}

/// [`min_slip_margin_over`] with the run's static sampling and known static metrics
/// ([`LawStatics::at`]).
pub fn min_slip_margin_over_with(
    design: &Design,
    load: Option<&dyn PropellerLoad>,
    law: &dyn CouplingLaw,
    scenario: &Scenario,
    voltage_v: f64,
    statics: &LawStatics,
) -> Option<f64> {
    let a0 = scenario.alpha.at(0.0).alpha_rad;
    let a1 = scenario.alpha.at(scenario.duration_s).alpha_rad;
    let (lo, hi) = (a0.min(a1), a0.max(a1));
    let n = if hi > lo { 5 } else { 1 };
    let mut worst: Option<f64> = None;
    for k in 0..n {
        let a = if n == 1 {
            lo
        } else {
            lo + (hi - lo) * k as f64 / (n - 1) as f64
        };
        let p = statics.at(law, a).slip_torque_nm;
        let m = hydro_metrics(design, load, law, a, voltage_v, scenario.load_torque_nm, p)
            .slip_margin?;
        worst = Some(worst.map_or(m, |w: f64| w.min(m)));
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_margin_over_a_move_is_its_worst_angle() {
        let d = Design::from_toml_str(include_str!(
            "../../../../geometry/chocron2014_underwater.toml"
        ))
        .unwrap();
        let law = d.fem_fit_law();
        let load = propeller_load(&d, None).unwrap().unwrap();
        let at = |deg: f64| {
            let sc = Scenario::step(9.0, deg.to_radians(), 1.0);
            min_slip_margin_over(&d, Some(load.as_ref()), &law, &sc, 9.0).unwrap()
        };
        let mut mv = Scenario::step(9.0, 0.0, 2.0);
        mv.alpha = rmct_core::AlphaProfile::Ramp {
            from_rad: 0.0,
            to_rad: 30f64.to_radians(),
            start_s: 0.5,
            end_s: 1.0,
        };
        let over = min_slip_margin_over(&d, Some(load.as_ref()), &law, &mv, 9.0).unwrap();
        // the FEM fit's pull-out falls with α (cos^0.5 and the paper's cos projection)
        assert!(at(30.0) < at(15.0) && at(15.0) < at(0.0));
        assert_eq!(over, at(30.0));
    }

    #[test]
    fn table_lines_are_reported() {
        let e = parse_table("J,KT,KQ\n0,0.4,0.06\n\n0.5,0.2\n", Path::new("t.csv")).unwrap_err();
        assert!(e.to_string().starts_with("t.csv:4:"), "{e}");
        let t = parse_table("0,0.4,0.06 # bollard\n1,0.0,0.02\n", Path::new("t.csv")).unwrap();
        assert_eq!(t.coefficients(0.5), (0.2, 0.04));
        // comments, blank lines, spaces and a quoted field; lines counted as in the file
        let t = parse_table(
            "# B4-70\n\nJ, K_T, K_Q\n  0 ,\"0.4\", 0.06\n# mid\n1,0.0,0.02 # end\n",
            Path::new("t.csv"),
        )
        .unwrap();
        assert_eq!(t.coefficients(0.5), (0.2, 0.04));
        let e = parse_table("J,KT,KQ\n0,0.4,0.06\n\n1,x,0.02\n", Path::new("t.csv")).unwrap_err();
        assert_eq!(e.to_string(), "t.csv:4: not three numbers: `1,x,0.02`");
    }
}
