//! SVG plots (plotters, SVG backend): each metric against each numeric swept parameter,
//! `plots/<metric>__vs__<parameter>.svg`. Built from the results table only, so a merged or
//! resumed run draws the same bytes.

use super::table::ResultsTable;
use crate::error::Error;
use plotters::prelude::*;
use std::path::Path;

/// Writes every plot into `dir` (created if needed): one per (numeric swept parameter, metric)
/// pair with at least two points at distinct parameter values.
pub fn write_plots(dir: &Path, t: &ResultsTable) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    for &pc in &t.param_columns() {
        for (mc, metric) in t.metric_columns() {
            let pts: Vec<(f64, f64)> = (0..t.rows.len())
                .filter_map(|r| Some((t.number(r, pc)?, t.number(r, mc)?)))
                .collect();
            let distinct_x = pts.iter().any(|p| p.0 != pts[0].0);
            if pts.len() < 2 || !distinct_x {
                continue;
            }
            let name = format!("{}__vs__{}.svg", metric.name(), t.headers[pc]);
            let svg =
                scatter_svg(&pts, &t.headers[pc], metric.name()).map_err(|m| Error::Output {
                    path: dir.join(&name),
                    message: m,
                })?;
            let p = dir.join(name);
            std::fs::write(&p, svg).map_err(|e| Error::io(&p, e))?;
        }
    }
    Ok(())
}

fn range(v: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let lo = v.clone().fold(f64::INFINITY, f64::min);
    let hi = v.fold(f64::NEG_INFINITY, f64::max);
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        lo.abs().max(1.0) * 0.05
    };
    (lo - pad, hi + pad)
}

/// One scatter plot as SVG text.
pub fn scatter_svg(pts: &[(f64, f64)], x_label: &str, y_label: &str) -> Result<String, String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (640, 440)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (x0, x1) = range(pts.iter().map(|p| p.0));
        let (y0, y1) = range(pts.iter().map(|p| p.1));
        // an integer parameter (pole_count) gets integer ticks: at most one label per unit of
        // the span, so that plotters' 1-2-5 steps are whole numbers, printed without ".0"
        let integer_x = pts.iter().all(|p| p.0.fract() == 0.0);
        let x_labels = if integer_x {
            ((x1 - x0).floor() as usize).clamp(1, 10)
        } else {
            10
        };
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("{y_label} vs {x_label}"), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        let int_fmt = |x: &f64| format!("{x:.0}");
        let mut mesh = chart.configure_mesh();
        mesh.x_desc(x_label).y_desc(y_label).x_labels(x_labels);
        if integer_x {
            mesh.x_label_formatter(&int_fmt);
        }
        mesh.draw().map_err(|e| e.to_string())?;
        chart
            .draw_series(
                pts.iter()
                    .map(|&(x, y)| Circle::new((x, y), 3, BLUE.filled())),
            )
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The text of the tick labels of an SVG (plotters writes each as `<text …>LABEL</text>`).
    fn labels(svg: &str) -> Vec<String> {
        svg.split("</text>")
            .filter_map(|t| t.rsplit('>').next())
            .map(|t| t.trim().to_string())
            .collect()
    }

    #[test]
    fn integer_parameters_get_integer_ticks() {
        let pts: Vec<(f64, f64)> = [2.0, 4.0, 6.0, 8.0, 10.0, 12.0]
            .iter()
            .map(|&n| (n, 1.0 / n))
            .collect();
        let svg = scatter_svg(&pts, "magnetics.pole_count", "slip_torque_nm").unwrap();
        let l = labels(&svg);
        assert!(
            l.iter().any(|t| t == "4") && l.iter().any(|t| t == "10"),
            "{l:?}"
        );
        let x_ticks: Vec<&String> = l
            .iter()
            .filter(|t| t.parse::<f64>().is_ok_and(|x| x >= 1.0))
            .collect();
        assert!(
            x_ticks.iter().all(|t| !t.contains('.')),
            "integer ticks only: {x_ticks:?}"
        );
        // a real-valued parameter keeps decimal ticks
        let pts: Vec<(f64, f64)> = (0..5).map(|i| (0.1 + 0.01 * i as f64, 1.0)).collect();
        let l = labels(&scatter_svg(&pts, "x", "y").unwrap());
        assert!(l.iter().any(|t| t.starts_with("0.1")), "{l:?}");
    }
}
