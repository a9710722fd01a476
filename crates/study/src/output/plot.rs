//! SVG plots (plotters, SVG backend, no system fonts needed): line charts of labelled series.

use crate::Error;
use plotters::prelude::*;
use rmct_core::units::rad_per_s_to_rpm;
use rmct_core::TimeSeries;
use std::path::Path;

/// One labelled curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
    /// Drawn dashed (reference curves such as the FEM fit).
    pub dashed: bool,
}

/// One panel of a figure.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Title above the panel.
    pub title: String,
    /// x-axis label (with unit).
    pub x_label: String,
    /// y-axis label (with unit).
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
}

fn bounds(series: &[Series]) -> ((f64, f64), (f64, f64)) {
    let mut xb = (f64::INFINITY, f64::NEG_INFINITY);
    let mut yb = (f64::INFINITY, f64::NEG_INFINITY);
    for s in series {
        for &(x, y) in &s.points {
            if x.is_finite() && y.is_finite() {
                xb = (xb.0.min(x), xb.1.max(x));
                yb = (yb.0.min(y), yb.1.max(y));
            }
        }
    }
    let pad = |(lo, hi): (f64, f64), frac: f64| {
        if !lo.is_finite() {
            (0.0, 1.0)
        } else if hi - lo < 1e-12 {
            (lo - 0.5, hi + 0.5)
        } else {
            (lo - frac * (hi - lo), hi + frac * (hi - lo))
        }
    };
    (pad(xb, 0.0), pad(yb, 0.05))
}

/// Draws `panels` stacked vertically into the SVG file `path`.
pub fn draw_panels(path: &Path, panels: &[Panel]) -> Result<(), Error> {
    let err = |e: String| Error::Plot {
        path: path.to_path_buf(),
        message: e,
    };
    let height = 380 * panels.len().max(1) as u32;
    // the legends go in a column right of the plot areas, where they cover no curve
    let legend_width = 260;
    let root = SVGBackend::new(path, (900 + legend_width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let areas = root.split_evenly((panels.len().max(1), 1));
    for (panel, row) in panels.iter().zip(areas.iter()) {
        let (area, side) = row.split_horizontally(900);
        let mut labels = Vec::new();
        let ((x0, x1), (y0, y1)) = bounds(&panel.series);
        let mut chart = ChartBuilder::on(&area)
            .caption(&panel.title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| err(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc(panel.x_label.as_str())
            .y_desc(panel.y_label.as_str())
            .draw()
            .map_err(|e| err(e.to_string()))?;
        for (i, s) in panel.series.iter().enumerate() {
            let color = Palette99::pick(i).to_rgba();
            let style = ShapeStyle {
                color,
                filled: false,
                stroke_width: if s.dashed { 1 } else { 2 },
            };
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect();
            let drawn = if s.dashed {
                chart.draw_series(DashedLineSeries::new(pts, 6, 4, style))
            } else {
                chart.draw_series(LineSeries::new(pts, style))
            };
            drawn.map_err(|e| err(e.to_string()))?;
            labels.push((s.label.clone(), color, s.dashed));
        }
        crate::output::export::svg::draw_legend(&side, &labels).map_err(err)?;
    }
    root.present().map_err(|e| err(e.to_string()))
}

/// The step-response figure (paper Fig. 10): speeds in r/min, then current and α.
pub fn plot_timeseries(path: &Path, title: &str, ts: &TimeSeries) -> Result<(), Error> {
    let pick = |f: &dyn Fn(&rmct_core::Sample) -> f64| {
        ts.samples.iter().map(|s| (s.t_s, f(s))).collect::<Vec<_>>()
    };
    let speeds = Panel {
        title: format!("{title}: speeds"),
        x_label: "t [s]".into(),
        y_label: "speed [r/min]".into(),
        series: vec![
            Series {
                label: "motor ω_m".into(),
                points: pick(&|s| rad_per_s_to_rpm(s.omega_m_rad_per_s)),
                dashed: false,
            },
            Series {
                label: "propeller ω_h".into(),
                points: pick(&|s| rad_per_s_to_rpm(s.omega_h_rad_per_s)),
                dashed: false,
            },
        ],
    };
    let current = Panel {
        title: format!("{title}: motor current"),
        x_label: "t [s]".into(),
        y_label: "current [A]".into(),
        series: vec![Series {
            label: "I_m".into(),
            points: pick(&|s| s.current_a),
            dashed: false,
        }],
    };
    let torques = Panel {
        title: format!("{title}: torques"),
        x_label: "t [s]".into(),
        y_label: "torque [N·m]".into(),
        series: vec![
            Series {
                label: "coupling (on propeller)".into(),
                points: pick(&|s| s.propeller_coupling_torque_nm),
                dashed: false,
            },
            Series {
                label: "servo".into(),
                points: pick(&|s| s.servo_torque_nm),
                dashed: false,
            },
        ],
    };
    draw_panels(path, &[speeds, current, torques])
}

/// Torque–twist curves (paper Fig. 7), with optional dashed reference curves.
pub fn plot_torque_curves(
    path: &Path,
    title: &str,
    curves: Vec<Series>,
    reference: Vec<Series>,
) -> Result<(), Error> {
    let mut series = curves;
    series.extend(reference.into_iter().map(|s| Series { dashed: true, ..s }));
    draw_panels(
        path,
        &[Panel {
            title: title.to_string(),
            x_label: "twist θm − θh [°]".into(),
            y_label: "propeller torque [N·m]".into(),
            series,
        }],
    )
}
