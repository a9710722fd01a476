//! `plots/torque_twist.svg`: propeller torque vs twist (θh = 0, at the row's α) of up to three
//! designs — the best by `slip_torque_nm` (one row per distinct value), else the first rows
//! without error.
//!
//! Each curve is named by the design's swept values (`pole_count = 6, alpha = 0 deg`: the
//! parameters that tell the rows apart, [`super::labels::distinguishing_columns`]), in a legend
//! right of the plot area.
//!
//! A run draws each row's law as its evaluation built it ([`CurveLaws::Study`]:
//! [`PointContext::static_coupling`] of the row's design point). A merge of shards, which has
//! no study, rebuilds the row's design from `study.json` ([`CurveLaws::StudyJson`]: the parsed
//! base design as a TOML table, the row's design cells set on it, validated) and builds the same
//! law. A row that cannot be drawn is an error naming it.

use super::table::ResultsTable;
use crate::error::Error;
use crate::evaluate::PointContext;
use crate::model::models::{build_coupling_static, CouplingKind};
use crate::spec::study::Study;
use plotters::prelude::*;
use rmct_core::{AngleState, CouplingLaw, Design};
use std::path::Path;
use std::sync::Arc;

/// Where the drawn rows' coupling laws come from.
#[derive(Debug, Clone, Copy)]
pub enum CurveLaws<'a> {
    /// The study that evaluated the rows: each row's law as its evaluation builds it.
    Study(&'a Study),
    /// The text of `study.json` alone (a merge of shards).
    StudyJson(&'a str),
}

/// Designs drawn.
pub const CURVES: usize = 3;
/// Samples over one twist period.
const SAMPLES: usize = 181;

/// One curve: label and (twist [deg], propeller torque [N·m]) samples.
type Curve = (String, Vec<(f64, f64)>);

/// Chooses the rows to draw (see the module doc).
fn chosen_rows(t: &ResultsTable) -> Vec<usize> {
    let err = t.column("error");
    let ok = |r: usize| err.is_none_or(|c| t.rows[r][c].is_empty());
    let mut rows: Vec<usize> = (0..t.rows.len()).filter(|&r| ok(r)).collect();
    if let Some(c) = t.column("slip_torque_nm") {
        rows.retain(|&r| t.number(r, c).is_some());
        rows.sort_by(|&a, &b| {
            t.number(b, c)
                .unwrap()
                .total_cmp(&t.number(a, c).unwrap())
                .then(a.cmp(&b))
        });
        // parameters that do not change the coupling (inertias…) give the same curve: keep one
        let mut seen = Vec::new();
        rows.retain(|&r| {
            let key = &t.rows[r][c];
            let new = !seen.contains(key);
            if new {
                seen.push(key.clone());
            }
            new
        });
    }
    rows.truncate(CURVES);
    rows
}

/// The error of a row that cannot be drawn.
fn curve_error(t: &ResultsTable, r: usize, why: impl std::fmt::Display) -> Error {
    Error::Plot {
        path: Path::new("torque_twist.svg").to_path_buf(),
        message: format!("design point {}: {why}", t.rows[r][0]),
    }
}

/// Row `r`'s coupling law at its α (and α [deg]), from the study that evaluated it.
fn law_from_study(
    study: &Study,
    t: &ResultsTable,
    r: usize,
) -> Result<(Arc<dyn CouplingLaw>, f64), Error> {
    let index: usize = t.rows[r][0]
        .parse()
        .map_err(|_| curve_error(t, r, "no point index"))?;
    if index >= study.point_count() {
        return Err(curve_error(t, r, "beyond the study's points"));
    }
    let inputs = study.point_inputs(&study.point(index))?;
    let alpha_deg = inputs.alpha_deg;
    let ctx = PointContext::new(study, inputs)?;
    Ok((ctx.static_coupling()?, alpha_deg))
}

/// Row `r`'s coupling law at its α (and α [deg]), from `study.json` and the row's cells.
fn law_from_json(
    study: &serde_json::Value,
    t: &ResultsTable,
    r: usize,
) -> Result<(Arc<dyn CouplingLaw>, f64), Error> {
    let bad = |why: String| curve_error(t, r, why);
    let base: Design = serde_json::from_value(study["base_design"]["design"].clone())
        .map_err(|e| bad(format!("study.json: base design: {e}")))?;
    let mut doc = toml::Table::try_from(&base).map_err(|e| bad(format!("base design: {e}")))?;
    let mut coupling: CouplingKind = serde_json::from_value(study["models"]["coupling"].clone())
        .map_err(|e| bad(format!("study.json: models.coupling: {e}")))?;
    let mut alpha_deg: f64 = 0.0;
    let mut keys = Vec::new();
    for c in t.param_columns() {
        let (key, cell) = (&t.headers[c], &t.rows[r][c]);
        match key.as_str() {
            "operating.alpha_deg" => {
                alpha_deg = cell
                    .parse()
                    .map_err(|_| bad(format!("{key} = `{cell}` is not a number")))?
            }
            "models.coupling" => coupling = cell.parse().map_err(|e: String| bad(e))?,
            k if k.starts_with("operating.") || k.starts_with("models.") => {}
            k => {
                let (key, value) = rmct_core::design::parse_override(&format!("{k}={cell}"))
                    .map_err(|e| bad(e.to_string()))?;
                rmct_core::design::set_dotted(&mut doc, &key, value)
                    .map_err(|e| bad(e.to_string()))?;
                keys.push(key);
            }
        }
    }
    let design: Design = toml::Value::Table(doc)
        .try_into()
        .map_err(|e: toml::de::Error| {
            bad(format!("{}: {}", keys.join(", "), e.message().trim()))
        })?;
    design.validate().map_err(|e| bad(e.to_string()))?;
    let law = build_coupling_static(&design, coupling, alpha_deg.to_radians())?;
    Ok((law, alpha_deg))
}

/// The torque–twist curve of row `r`.
fn curve_of(
    laws: &CurveLaws,
    study_json: &serde_json::Value,
    t: &ResultsTable,
    r: usize,
) -> Result<Curve, Error> {
    let (law, alpha_deg) = match laws {
        CurveLaws::Study(study) => law_from_study(study, t, r)?,
        CurveLaws::StudyJson(_) => law_from_json(study_json, t, r)?,
    };
    let alpha = alpha_deg.to_radians();
    let period = law.twist_period_rad();
    let pts = (0..SAMPLES)
        .map(|i| {
            let d = -0.5 * period + period * i as f64 / (SAMPLES - 1) as f64;
            (
                d.to_degrees(),
                law.torques(&AngleState::from_twist(d, 0.0, alpha))
                    .propeller_nm,
            )
        })
        .collect();
    let named = super::labels::distinguishing_columns(t);
    let mut label: Vec<String> = named
        .iter()
        .map(|&c| super::labels::assignment(&t.headers[c], &t.rows[r][c]))
        .collect();
    if t.column("operating.alpha_deg")
        .is_none_or(|c| !named.contains(&c))
    {
        label.push(format!("alpha = {alpha_deg} deg"));
    }
    if label.len() == 1 && named.is_empty() {
        label.insert(0, format!("point {}", t.rows[r][0]));
    }
    Ok((label.join(", "), pts))
}

/// Writes `plots/torque_twist.svg` into `plots_dir` (nothing if no row is without error); a
/// chosen row whose law cannot be built is an error.
pub fn write_torque_curves(
    plots_dir: &Path,
    laws: CurveLaws,
    t: &ResultsTable,
) -> Result<(), Error> {
    let rows = chosen_rows(t);
    if rows.is_empty() {
        return Ok(());
    }
    let study_json = match laws {
        CurveLaws::StudyJson(text) => {
            serde_json::from_str::<serde_json::Value>(text).map_err(|e| Error::Plot {
                path: plots_dir.join("torque_twist.svg"),
                message: format!("study.json: {e}"),
            })?
        }
        CurveLaws::Study(_) => serde_json::Value::Null,
    };
    let curves = rows
        .into_iter()
        .map(|r| curve_of(&laws, &study_json, t, r))
        .collect::<Result<Vec<Curve>, Error>>()?;
    let path = plots_dir.join("torque_twist.svg");
    let svg = draw(&curves).map_err(|m| Error::Plot {
        path: path.clone(),
        message: m,
    })?;
    std::fs::create_dir_all(plots_dir).map_err(|e| Error::io(plots_dir, e))?;
    std::fs::write(&path, svg).map_err(|e| Error::io(&path, e))
}

fn draw(curves: &[Curve]) -> Result<String, String> {
    let mut out = String::new();
    {
        let legend_width = 300;
        let root = SVGBackend::with_string(&mut out, (720 + legend_width, 460)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (plot, side) = root.split_horizontally(720);
        let all = curves.iter().flat_map(|c| c.1.iter());
        let (x0, x1) = all
            .clone()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.0), b.max(p.0))
            });
        let (y0, y1) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
        let pad = 0.05 * (y1 - y0).max(1e-9);
        let mut chart = ChartBuilder::on(&plot)
            .caption("propeller torque vs twist (θh = 0)", ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("twist [deg]")
            .y_desc("propeller torque [N·m]")
            .draw()
            .map_err(|e| e.to_string())?;
        let mut labels = Vec::new();
        for (i, (label, pts)) in curves.iter().enumerate() {
            let color = Palette99::pick(i).to_rgba();
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), color.stroke_width(2)))
                .map_err(|e| e.to_string())?;
            labels.push((label.clone(), color, false));
        }
        super::svg::draw_legend(&side, &labels)?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(out)
}
