//! SVG plots (plotters, SVG backend): each metric against each numeric swept parameter,
//! `plots/<metric>__vs__<parameter>.svg`. Built from the results table only, so a merged or
//! resumed run draws the same bytes.
//!
//! Axes are labelled with units (`stiffness [N·m/rad]`, [`super::labels`]). The points of one
//! value of the other swept parameters (those that are not a function of the plotted one: α in
//! `magnet_count`, not the limb span zipped with the pole count) share a colour and a line, named
//! in a legend to the right of the plot area, where it covers no curve.

use super::labels::{assignment, distinguishing_columns, is_function_of, label};
use super::table::ResultsTable;
use crate::error::Error;
use plotters::prelude::*;
use std::path::Path;

/// Most groups drawn in their own colour; beyond, one colour and no legend.
pub const MAX_GROUPS: usize = 12;

/// Points keyed by the other swept parameters' `name = value` cells.
type KeyedGroup = (Vec<String>, Vec<(f64, f64)>);

/// One group of points: legend label (empty: no legend) and points, by increasing x.
pub type Group = (String, Vec<(f64, f64)>);

/// Writes every plot into `dir` (created if needed): one per (numeric swept parameter, metric)
/// pair with at least two points at distinct parameter values.
pub fn write_plots(dir: &Path, t: &ResultsTable) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let named = distinguishing_columns(t);
    for &pc in &t.param_columns() {
        // the other swept parameters that vary at a fixed value of this one
        let others: Vec<usize> = named
            .iter()
            .copied()
            .filter(|&c| c != pc && !is_function_of(t, c, pc))
            .collect();
        for (mc, metric) in t.metric_columns() {
            let pts: Vec<(usize, f64, f64)> = (0..t.rows.len())
                .filter_map(|r| Some((r, t.number(r, pc)?, t.number(r, mc)?)))
                .collect();
            let distinct_x = pts.iter().any(|p| p.1 != pts[0].1);
            if pts.len() < 2 || !distinct_x {
                continue;
            }
            let key = |r: usize| -> Vec<String> {
                others
                    .iter()
                    .map(|&c| assignment(&t.headers[c], &t.rows[r][c]))
                    .collect()
            };
            let mut groups: Vec<KeyedGroup> = Vec::new();
            for &(r, x, y) in &pts {
                let k = key(r);
                match groups.iter_mut().find(|g| g.0 == k) {
                    Some(g) => g.1.push((x, y)),
                    None => groups.push((k, vec![(x, y)])),
                }
            }
            let groups: Vec<Group> = if groups.len() > MAX_GROUPS {
                vec![(String::new(), pts.iter().map(|p| (p.1, p.2)).collect())]
            } else {
                groups.into_iter().map(|(k, p)| (k.join(", "), p)).collect()
            };
            let groups: Vec<Group> = groups
                .into_iter()
                .map(|(l, mut p)| {
                    p.sort_by(|a, b| a.0.total_cmp(&b.0));
                    (l, p)
                })
                .collect();
            let name = format!("{}__vs__{}.svg", metric.name(), t.headers[pc]);
            let svg = scatter_svg(&groups, &label(&t.headers[pc]), &label(metric.name())).map_err(
                |m| Error::Output {
                    path: dir.join(&name),
                    message: m,
                },
            )?;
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

/// Width of the legend column right of the plot area [px] (none without labels).
const LEGEND_WIDTH: u32 = 230;

/// Draws a legend (a line in each group's colour and its label) into `area`.
pub fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    labels: &[(String, RGBAColor, bool)],
) -> Result<(), String> {
    for (i, (text, color, dashed)) in labels.iter().enumerate() {
        let y = 60 + 22 * i as i32;
        let style = color.stroke_width(2);
        if *dashed {
            for k in 0..3 {
                area.draw(&PathElement::new(
                    vec![(8 + 9 * k, y), (14 + 9 * k, y)],
                    style,
                ))
                .map_err(|e| e.to_string())?;
            }
        } else {
            area.draw(&PathElement::new(vec![(8, y), (32, y)], style))
                .map_err(|e| e.to_string())?;
        }
        area.draw(&Text::new(
            text.clone(),
            (40, y - 7),
            ("sans-serif", 13).into_font(),
        ))
        .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// One plot of point groups as SVG text: each group in its colour, points joined by a line,
/// the legend right of the plot area when a group has a label.
pub fn scatter_svg(groups: &[Group], x_label: &str, y_label: &str) -> Result<String, String> {
    let mut out = String::new();
    {
        let legend = groups.iter().any(|g| !g.0.is_empty());
        let width = 640 + if legend { LEGEND_WIDTH } else { 0 };
        let root = SVGBackend::with_string(&mut out, (width, 440)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (plot, side) = root.split_horizontally(640);
        let all = || groups.iter().flat_map(|g| g.1.iter());
        let (x0, x1) = range(all().map(|p| p.0));
        let (y0, y1) = range(all().map(|p| p.1));
        // an integer parameter (pole_count) gets integer ticks: at most one label per unit of
        // the span, so that plotters' 1-2-5 steps are whole numbers, printed without ".0"
        let integer_x = all().all(|p| p.0.fract() == 0.0);
        let x_labels = if integer_x {
            ((x1 - x0).floor() as usize).clamp(1, 10)
        } else {
            10
        };
        let mut chart = ChartBuilder::on(&plot)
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
        let mut labels = Vec::new();
        for (i, (text, pts)) in groups.iter().enumerate() {
            let color = if groups.len() == 1 {
                BLUE.to_rgba()
            } else {
                Palette99::pick(i).to_rgba()
            };
            if pts.len() > 1 && groups.len() > 1 {
                chart
                    .draw_series(LineSeries::new(pts.iter().copied(), color.stroke_width(1)))
                    .map_err(|e| e.to_string())?;
            }
            chart
                .draw_series(
                    pts.iter()
                        .map(|&(x, y)| Circle::new((x, y), 3, color.filled())),
                )
                .map_err(|e| e.to_string())?;
            if !text.is_empty() {
                labels.push((text.clone(), color, false));
            }
        }
        if legend {
            draw_legend(&side, &labels)?;
        }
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
        let svg = scatter_svg(&[(String::new(), pts)], "pole_count", "slip_torque [N·m]").unwrap();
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
        let l = labels(&scatter_svg(&[(String::new(), pts)], "x", "y").unwrap());
        assert!(l.iter().any(|t| t.starts_with("0.1")), "{l:?}");
    }
}
