//! A manoeuvre study file (`[manoeuvre]`, e.g. `studies/manoeuvre.toml`), run by `studies run`:
//! both manoeuvres of [`super::manoeuvre`] at each voltage, on each dynamic model, with each
//! backing ratio of the propeller, and its output directory (docs/study-file.md, "Manoeuvre
//! studies").

use super::manoeuvre::{run_manoeuvre, Manoeuvre, ManoeuvreKind, ManoeuvreMetrics};
use crate::model::models::{build_coupling, CouplingKind, DynamicKind};
use crate::spec::study_file::{error_at, find_base_design};
use crate::Error;
use rmct_core::design::Param;
use rmct_core::TimeSeries;
use serde::Deserialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The file, as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct ManoeuvreFile {
    name: String,
    #[serde(default)]
    description: String,
    base_design: String,
    manoeuvre: Section,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Section {
    #[serde(default)]
    set: Vec<String>,
    voltage_v: Vec<f64>,
    alpha_deg: f64,
    coupling: String,
    models: Vec<String>,
    settle_s: f64,
    duration_s: f64,
    backing_ratio: Vec<f64>,
    #[serde(default = "default_interval")]
    sample_interval_s: f64,
}

fn default_interval() -> f64 {
    1e-3
}

/// A loaded manoeuvre study.
#[derive(Debug, Clone)]
pub struct ManoeuvreStudy {
    /// The study's name (default output `out/<name>/`).
    pub name: String,
    /// One line on what it asks.
    pub description: String,
    /// The design file.
    pub design_path: PathBuf,
    /// The design (overrides applied).
    pub design: rmct_core::Design,
    /// Voltages U [V].
    pub voltages_v: Vec<f64>,
    /// Tilt amplitude α [rad].
    pub alpha_rad: f64,
    /// Coupling law.
    pub coupling: CouplingKind,
    /// Dynamic models (the first one's time series are written).
    pub models: Vec<DynamicKind>,
    /// Settling time before the manoeuvre [s].
    pub settle_s: f64,
    /// Time after the start [s].
    pub duration_s: f64,
    /// Backing ratios r = K_rev/K of the propeller (the first is the headline).
    pub backing_ratios: Vec<f64>,
    /// Sampling interval [s].
    pub sample_interval_s: f64,
}

/// Whether the TOML text is a manoeuvre study (it has a `[manoeuvre]` table).
pub fn is_manoeuvre_study(text: &str) -> bool {
    toml::from_str::<toml::Table>(text).is_ok_and(|t| t.contains_key("manoeuvre"))
}

impl ManoeuvreStudy {
    /// Reads and checks a manoeuvre study; errors name the file, line and key.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let text = crate::model::input_file::read_capped(
            path,
            crate::model::input_file::MAX_TOML_BYTES,
            "a manoeuvre study file",
        )?;
        let file: ManoeuvreFile = toml::from_str(&text).map_err(|e| {
            let line = e.span().map(|s| text[..s.start].lines().count().max(1));
            Error::StudyFile {
                path: path.to_path_buf(),
                line,
                key: None,
                message: e.message().to_string(),
            }
        })?;
        let at = |key: &str, msg: String| error_at(path, &text, key, msg);
        let s = &file.manoeuvre;
        let design_path = find_base_design(path, &file.base_design).ok_or_else(|| {
            at(
                "base_design",
                format!("no design file `{}`", file.base_design),
            )
        })?;
        let design = crate::spec::design_file::load_design(&design_path, &s.set)?.design;
        if design.propeller.hydro.is_none() {
            return Err(at(
                "base_design",
                "the design needs a [propeller.hydro] section: a manoeuvre reverses thrust".into(),
            ));
        }
        if s.voltage_v.is_empty()
            || s.voltage_v
                .iter()
                .any(|u| !(u.is_finite() && *u > 0.0 && *u <= 60.0))
        {
            return Err(at(
                "manoeuvre.voltage_v",
                "must list motor voltages in (0, 60] V (the reversal applies -U)".into(),
            ));
        }
        if !(s.alpha_deg.is_finite() && s.alpha_deg > 0.0 && s.alpha_deg <= 60.0) {
            return Err(at(
                "manoeuvre.alpha_deg",
                format!(
                    "must be in (0, 60] deg (the swing is +alpha to -alpha), got {}",
                    s.alpha_deg
                ),
            ));
        }
        let coupling: CouplingKind = s
            .coupling
            .parse()
            .map_err(|e: String| at("manoeuvre.coupling", e))?;
        let models = s
            .models
            .iter()
            .map(|m| m.parse::<DynamicKind>())
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| at("manoeuvre.models", e.to_string()))?;
        if models.is_empty() {
            return Err(at(
                "manoeuvre.models",
                "must name at least one dynamic model".into(),
            ));
        }
        for (key, v, hi) in [
            ("manoeuvre.settle_s", s.settle_s, 30.0),
            ("manoeuvre.duration_s", s.duration_s, 30.0),
        ] {
            if !(v.is_finite() && v >= 0.3 && v <= hi) {
                return Err(at(key, format!("must be in [0.3, {hi}] s, got {v}")));
            }
        }
        if !(s.sample_interval_s.is_finite()
            && s.sample_interval_s >= 1e-5
            && s.sample_interval_s <= 0.01)
        {
            return Err(at(
                "manoeuvre.sample_interval_s",
                format!("must be in [1e-5, 0.01] s, got {}", s.sample_interval_s),
            ));
        }
        if s.backing_ratio.is_empty() || s.backing_ratio.iter().any(|r| !(*r > 0.0 && *r <= 1.5)) {
            return Err(at(
                "manoeuvre.backing_ratio",
                "must list ratios K_rev/K in (0, 1.5] (a backing B-series gives 0.6-0.8)".into(),
            ));
        }
        Ok(Self {
            name: file.name,
            description: file.description,
            design_path,
            design,
            voltages_v: s.voltage_v.clone(),
            alpha_rad: s.alpha_deg.to_radians(),
            coupling,
            models,
            settle_s: s.settle_s,
            duration_s: s.duration_s,
            backing_ratios: s.backing_ratio.clone(),
            sample_interval_s: s.sample_interval_s,
        })
    }

    /// The design with the backing ratio r on K_T and K_Q.
    fn design_with(&self, r: f64) -> rmct_core::Design {
        let mut d = self.design.clone();
        if let Some(h) = d.propeller.hydro.as_mut() {
            let p = Param::sourced(r, "manoeuvre study: backing_ratio");
            h.reverse_thrust_ratio = Some(p.clone());
            h.reverse_torque_ratio = Some(p);
        }
        d
    }

    /// Runs every manoeuvre and writes `out`: `manoeuvres.csv`, the headline time series
    /// (`timeseries_{tilt,reverse}_<U>v.csv`), `manoeuvre.svg` and `summary.md`.
    pub fn run(&self, out: &Path) -> Result<Vec<ManoeuvreRow>, Error> {
        std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
        let mut rows = Vec::new();
        for &u in &self.voltages_v {
            for (ri, &r) in self.backing_ratios.iter().enumerate() {
                let design = self.design_with(r);
                let law = build_coupling(&design, self.coupling)?;
                let load = crate::model::hydro::propeller_load(&design, Some(&self.design_path))?;
                for (mi, &model) in self.models.iter().enumerate() {
                    for kind in [ManoeuvreKind::Tilt, ManoeuvreKind::Reverse] {
                        // the tilt never turns the propeller backwards: one backing ratio
                        if kind == ManoeuvreKind::Tilt && ri > 0 {
                            continue;
                        }
                        let m = Manoeuvre {
                            kind,
                            voltage_v: u,
                            alpha_rad: self.alpha_rad,
                            settle_s: self.settle_s,
                            duration_s: self.duration_s,
                            sample_interval_s: self.sample_interval_s,
                        };
                        let (metrics, series) =
                            run_manoeuvre(&design, law.as_ref(), load.clone(), model, &m)?;
                        // the headline (first backing ratio, first model) keeps its series
                        let headline = ri == 0 && mi == 0;
                        if headline {
                            let p = out.join(format!("timeseries_{}_{u}v.csv", kind.as_str()));
                            let f = std::fs::File::create(&p).map_err(|e| Error::io(&p, e))?;
                            crate::commands::csv_out::write_timeseries(
                                std::io::BufWriter::new(f),
                                &series,
                            )
                            .map_err(|e| Error::io(&p, e))?;
                        }
                        rows.push(ManoeuvreRow {
                            voltage_v: u,
                            backing_ratio: r,
                            model,
                            kind,
                            metrics,
                            series: headline.then_some(series),
                        });
                    }
                }
            }
        }
        write_csv(&out.join("manoeuvres.csv"), &rows)?;
        write_plot(&out.join("manoeuvre.svg"), &rows)?;
        let summary = out.join("summary.md");
        std::fs::write(&summary, self.summary(&rows)).map_err(|e| Error::io(&summary, e))?;
        Ok(rows)
    }

    fn summary(&self, rows: &[ManoeuvreRow]) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "# {}\n\n{}\n", self.name, self.description);
        let _ = writeln!(
            s,
            "Design `{}`, coupling `{}`, tilt ±{:.0}°. The thruster is held still (V_a = 0): the \
             vehicle's motion is not modelled. Reversal time: to 90 % of the reversed force \
             (lateral for the tilt, axial for the reversal).\n",
            self.design_path.display(),
            self.coupling.as_str(),
            self.alpha_rad.to_degrees()
        );
        let _ = writeln!(
            s,
            "| U [V] | model | manoeuvre | backing ratio | reversal [s] | force before → after [N] | peak servo [N·m] | slips | min slip margin | peak current [A] | energy to reversal [J] |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|");
        for r in rows {
            let m = &r.metrics;
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {:.3} | {:.3} → {:.3} | {:.4} | {} | {:.2} | {:.2} | {:.2} |",
                r.voltage_v,
                r.model.as_str(),
                r.kind.as_str(),
                if r.kind == ManoeuvreKind::Tilt { "—".to_string() } else { format!("{}", r.backing_ratio) },
                m.reversal_time_s,
                m.force_before_n,
                m.force_after_n,
                m.peak_servo_torque_nm,
                m.slips,
                m.min_slip_margin,
                m.peak_current_a,
                m.energy_to_reversal_j
            );
        }
        let _ = writeln!(s, "\n## Reversal-time ratio (reverse / tilt)\n");
        for &u in &self.voltages_v {
            for &model in &self.models {
                let t = |k: ManoeuvreKind, r: f64| {
                    rows.iter()
                        .find(|x| {
                            x.voltage_v == u
                                && x.model == model
                                && x.kind == k
                                && (k == ManoeuvreKind::Tilt || x.backing_ratio == r)
                        })
                        .map_or(f64::NAN, |x| x.metrics.reversal_time_s)
                };
                let tilt = t(ManoeuvreKind::Tilt, 0.0);
                let ratios: Vec<String> = self
                    .backing_ratios
                    .iter()
                    .map(|&r| format!("{:.2} (backing {r})", t(ManoeuvreKind::Reverse, r) / tilt))
                    .collect();
                let _ = writeln!(
                    s,
                    "- {u} V, {}: tilting reverses the force in {tilt:.3} s; reversing the motor \
                     takes {} times as long.",
                    model.as_str(),
                    ratios.join(", ")
                );
            }
        }
        s
    }
}

/// One manoeuvre's result.
#[derive(Debug, Clone)]
pub struct ManoeuvreRow {
    /// Voltage U [V].
    pub voltage_v: f64,
    /// Backing ratio of the propeller.
    pub backing_ratio: f64,
    /// Dynamic model.
    pub model: DynamicKind,
    /// Tilt or reverse.
    pub kind: ManoeuvreKind,
    /// Its metrics.
    pub metrics: ManoeuvreMetrics,
    /// The time series (headline rows only).
    pub series: Option<TimeSeries>,
}

fn write_csv(path: &Path, rows: &[ManoeuvreRow]) -> Result<(), Error> {
    let mut s = String::from(
        "voltage_v,model,manoeuvre,backing_ratio,reversal_time_s,force_before_n,force_after_n,peak_servo_torque_nm,slips,min_slip_margin,peak_current_a,energy_to_reversal_j\n",
    );
    for r in rows {
        let m = &r.metrics;
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{}",
            r.voltage_v,
            r.model.as_str(),
            r.kind.as_str(),
            r.backing_ratio,
            m.reversal_time_s,
            m.force_before_n,
            m.force_after_n,
            m.peak_servo_torque_nm,
            m.slips,
            m.min_slip_margin,
            m.peak_current_a,
            m.energy_to_reversal_j
        );
    }
    std::fs::write(path, s).map_err(|e| Error::io(path, e))
}

fn write_plot(path: &Path, rows: &[ManoeuvreRow]) -> Result<(), Error> {
    use crate::output::plot::{draw_panels, Panel, Series};
    let headline: Vec<&ManoeuvreRow> = rows.iter().filter(|r| r.series.is_some()).collect();
    let curve = |f: &dyn Fn(&rmct_core::Sample) -> f64, r: &ManoeuvreRow| Series {
        label: format!("{} {} V", r.kind.as_str(), r.voltage_v),
        points: r
            .series
            .as_ref()
            .map(|ts| ts.samples.iter().map(|s| (s.t_s, f(s))).collect())
            .unwrap_or_default(),
        dashed: r.kind == ManoeuvreKind::Reverse,
    };
    let panel = |title: &str, y: &str, series: Vec<Series>| Panel {
        title: title.to_string(),
        x_label: "time from the manoeuvre's start [s]".to_string(),
        y_label: y.to_string(),
        series,
    };
    let of = |f: &dyn Fn(&rmct_core::Sample) -> f64| -> Vec<Series> {
        headline.iter().map(|r| curve(f, r)).collect()
    };
    let panels = [
        // each manoeuvre's own reversed force
        panel(
            "lateral thrust (tilt, solid) and axial thrust (reverse, dashed)",
            "force [N]",
            headline
                .iter()
                .map(|r| curve(&|s| r.kind.reversed_force_n(s), r))
                .collect(),
        ),
        panel(
            "axial thrust",
            "thrust_axial [N]",
            of(&|s| s.thrust_axial_n),
        ),
        panel(
            "propeller speed",
            "omega_h [r/min]",
            of(&|s| rmct_core::units::rad_per_s_to_rpm(s.omega_h_rad_per_s)),
        ),
        panel("motor current", "current [A]", of(&|s| s.current_a)),
        panel(
            "servo torque",
            "servo torque [N·m]",
            of(&|s| s.servo_torque_nm),
        ),
        panel(
            "coupling twist",
            "twist [deg]",
            of(&|s| s.twist_rad().to_degrees()),
        ),
    ];
    draw_panels(path, &panels)
}
