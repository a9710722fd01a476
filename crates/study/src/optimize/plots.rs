//! The optimisation's SVGs: the hypervolume per generation, and the front drawn over every
//! evaluation (2-D; pairwise panels for three objectives or more), in the metrics' own units
//! and senses.

use crate::error::Error;
use crate::optimize::batch::metric_value;
use crate::optimize::record::Record;
use crate::optimize::record::{metric_column, ConvergenceRow};
use crate::optimize::spec::OptimizeStudy;
use crate::output::plot::{draw_panels, Panel, Series};
use plotters::prelude::*;
use std::path::Path;

/// `convergence.svg`: normalised hypervolume against generation.
pub fn convergence_svg(path: &Path, conv: &[ConvergenceRow]) -> Result<(), Error> {
    draw_panels(
        path,
        &[Panel {
            title: "Hypervolume of the feasible evaluations so far".into(),
            x_label: "generation".into(),
            y_label: "hypervolume (normalised by the final front)".into(),
            series: vec![Series {
                label: "hypervolume".into(),
                points: conv
                    .iter()
                    .map(|r| (r.generation as f64, r.hypervolume))
                    .collect(),
                dashed: false,
            }],
        }],
    )
}

/// `pareto.svg`: every evaluation (grey: feasible, light red: infeasible) and the front (blue),
/// for each pair of objectives.
pub fn pareto_svg(
    path: &Path,
    os: &OptimizeStudy,
    records: &[Record],
    front: &[usize],
) -> Result<(), Error> {
    let err = |e: String| Error::Plot {
        path: path.to_path_buf(),
        message: e,
    };
    let m = os.objectives.len();
    let pairs: Vec<(usize, usize)> = if m == 1 {
        vec![(0, 0)]
    } else {
        (0..m)
            .flat_map(|i| (i + 1..m).map(move |j| (i, j)))
            .collect()
    };
    let value = |r: &Record, k: usize| {
        let o = &os.objectives[k];
        metric_value(os, &r.rows, o.metric, o.alpha_deg)
    };
    let root = SVGBackend::new(path, (900, 600 * pairs.len() as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let areas = root.split_evenly((pairs.len(), 1));
    for (&(i, j), area) in pairs.iter().zip(areas.iter()) {
        let pts: Vec<(f64, f64, bool)> = records
            .iter()
            .filter_map(|r| Some((value(r, i)?, value(r, j)?, r.eval.is_feasible())))
            .collect();
        let bound = |f: &dyn Fn(&(f64, f64, bool)) -> f64| {
            let (lo, hi) = pts
                .iter()
                .map(f)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(v), b.max(v))
                });
            if !lo.is_finite() {
                (0.0, 1.0)
            } else if hi - lo < 1e-12 * lo.abs().max(1e-300) {
                (lo - 0.5 * lo.abs().max(1.0), hi + 0.5 * hi.abs().max(1.0))
            } else {
                (lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo))
            }
        };
        let (x0, x1) = bound(&|p| p.0);
        let (y0, y1) = bound(&|p| p.1);
        let label = |k: usize| {
            let o = &os.objectives[k];
            format!(
                "{} ({})",
                metric_column(o.metric.name(), o.alpha_deg),
                if o.maximize { "max" } else { "min" }
            )
        };
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("Front over {} evaluations", records.len()),
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| err(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc(label(i))
            .y_desc(label(j))
            .draw()
            .map_err(|e| err(e.to_string()))?;
        let grey = RGBColor(170, 170, 170).filled();
        let pink = RGBColor(240, 160, 160).filled();
        chart
            .draw_series(
                pts.iter()
                    .filter(|p| !p.2)
                    .map(|p| Circle::new((p.0, p.1), 2, pink)),
            )
            .map_err(|e| err(e.to_string()))?
            .label("infeasible")
            .legend(move |(x, y)| Circle::new((x + 10, y), 3, pink));
        chart
            .draw_series(
                pts.iter()
                    .filter(|p| p.2)
                    .map(|p| Circle::new((p.0, p.1), 2, grey)),
            )
            .map_err(|e| err(e.to_string()))?
            .label("feasible")
            .legend(move |(x, y)| Circle::new((x + 10, y), 3, grey));
        let mut fp: Vec<(f64, f64)> = front
            .iter()
            .filter_map(|&k| Some((value(&records[k], i)?, value(&records[k], j)?)))
            .collect();
        fp.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        let blue = BLUE.filled();
        chart
            .draw_series(fp.iter().map(|p| Circle::new(*p, 4, blue)))
            .map_err(|e| err(e.to_string()))?
            .label("front")
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, blue));
        if m == 2 {
            chart
                .draw_series(LineSeries::new(fp.clone(), BLUE.stroke_width(1)))
                .map_err(|e| err(e.to_string()))?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| err(e.to_string()))?;
    }
    root.present().map_err(|e| err(e.to_string()))
}
