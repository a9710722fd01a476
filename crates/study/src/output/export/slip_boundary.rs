//! The slip boundary of a propeller-diameter sweep: at each voltage and α, the largest swept
//! diameter whose run keeps synchronism (`slips` = 0, and every smaller diameter too), the
//! smallest that slips, and the diameter where `slip_margin` crosses 1, interpolated linearly
//! in (log D, log margin) between the two (the margin falls about as D⁻⁵ at bollard).
//! Written into `summary.md` and `plots/slip_boundary.svg` when the table has a
//! `propeller.hydro.diameter_mm` column and a `slips` metric.

use super::table::ResultsTable;
use crate::output::plot::{draw_panels, Panel, Series};
use crate::Error;
use std::path::Path;

/// Diameter column of the sweep.
pub const DIAMETER_COLUMN: &str = "propeller.hydro.diameter_mm";

/// One (voltage, α) group of the boundary.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryRow {
    /// Motor voltage [V] (`None`: not swept).
    pub voltage_v: Option<f64>,
    /// α [deg] (`None`: not in the table).
    pub alpha_deg: Option<f64>,
    /// Largest diameter that keeps synchronism, with every smaller one [mm].
    pub largest_kept_mm: Option<f64>,
    /// Smallest diameter that slips [mm].
    pub smallest_slipping_mm: Option<f64>,
    /// Diameter at `slip_margin` = 1, interpolated between the two [mm].
    pub margin_one_mm: Option<f64>,
}

/// The boundary rows, sorted by voltage then α; `None` if the table has no diameter sweep or
/// no `slips` column.
pub fn slip_boundary(t: &ResultsTable) -> Option<Vec<BoundaryRow>> {
    let dc = t.column(DIAMETER_COLUMN)?;
    let sc = t.column("slips")?;
    let mc = t.column("slip_margin");
    let vc = t.column("operating.voltage_v");
    let ac = t.column("operating.alpha_deg");
    let key = |r: usize| {
        (
            vc.and_then(|c| t.number(r, c)),
            ac.and_then(|c| t.number(r, c)),
        )
    };
    let mut groups: Vec<(Option<f64>, Option<f64>)> = Vec::new();
    for r in 0..t.rows.len() {
        let k = key(r);
        if !groups.contains(&k) {
            groups.push(k);
        }
    }
    let ord =
        |x: &Option<f64>, y: &Option<f64>| x.unwrap_or(f64::NAN).total_cmp(&y.unwrap_or(f64::NAN));
    groups.sort_by(|a, b| ord(&a.0, &b.0).then(ord(&a.1, &b.1)));
    let rows = groups
        .into_iter()
        .map(|(v, a)| {
            // (D, slips, margin) of the group, by diameter
            let mut pts: Vec<(f64, bool, Option<f64>)> = (0..t.rows.len())
                .filter(|&r| key(r) == (v, a))
                .filter_map(|r| {
                    Some((
                        t.number(r, dc)?,
                        t.number(r, sc)? > 0.5,
                        mc.and_then(|c| t.number(r, c)),
                    ))
                })
                .collect();
            pts.sort_by(|x, y| x.0.total_cmp(&y.0));
            let first_slip = pts.iter().position(|p| p.1);
            let kept = match first_slip {
                Some(0) => None,
                Some(i) => Some(pts[i - 1]),
                None => pts.last().copied(),
            };
            let slipping = first_slip.map(|i| pts[i]);
            let margin_one_mm = match (kept, slipping) {
                (Some((d0, _, Some(m0))), Some((d1, _, Some(m1))))
                    if m0 > 0.0 && m1 > 0.0 && m0 != m1 =>
                {
                    let f = m0.ln() / (m0.ln() - m1.ln());
                    Some((d0.ln() + f * (d1.ln() - d0.ln())).exp())
                }
                _ => None,
            };
            BoundaryRow {
                voltage_v: v,
                alpha_deg: a,
                largest_kept_mm: kept.map(|p| p.0),
                smallest_slipping_mm: slipping.map(|p| p.0),
                margin_one_mm,
            }
        })
        .collect();
    Some(rows)
}

fn cell(x: Option<f64>, digits: usize) -> String {
    x.map(|v| format!("{v:.digits$}"))
        .unwrap_or_else(|| "—".into())
}

/// The summary section (empty when there is no boundary).
pub fn boundary_markdown(t: &ResultsTable) -> String {
    let Some(rows) = slip_boundary(t) else {
        return String::new();
    };
    let mut s = String::from(
        "\n## Slip boundary\n\nThe largest propeller that keeps synchronism at each voltage and α (`slips` of the \
         dynamic runs over the swept diameters); the diameter where the closed-form `slip_margin` \
         crosses 1, interpolated in log–log between the two.\n\n\
         | voltage [V] | α [deg] | largest D kept [mm] | smallest D slipping [mm] | D at slip_margin = 1 [mm] |\n\
         |---|---|---|---|---|\n",
    );
    for r in &rows {
        let kept = match (r.largest_kept_mm, r.smallest_slipping_mm) {
            (None, Some(_)) => "none (all slip)".to_string(),
            // no slip up to the sweep's end: the boundary lies beyond it
            (k, None) => format!("{} (sweep's end)", cell(k, 1)),
            (k, _) => cell(k, 1),
        };
        let slipping = match r.smallest_slipping_mm {
            None => "none slips".to_string(),
            d => cell(d, 1),
        };
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} |\n",
            cell(r.voltage_v, 2),
            cell(r.alpha_deg, 0),
            kept,
            slipping,
            cell(r.margin_one_mm, 1)
        ));
    }
    s
}

/// Writes `plots/slip_boundary.svg`: the largest diameter kept where a larger one slips (and the
/// interpolated margin = 1 diameter, dashed) against voltage, one curve per α; where no swept
/// diameter slips, the sweep's end is not a boundary: those voltages are a separate dotted
/// series "no slip up to the sweep's end". Nothing when there is no boundary or no voltage
/// sweep.
pub fn write_boundary_plot(dir: &Path, t: &ResultsTable) -> Result<(), Error> {
    let Some(rows) = slip_boundary(t) else {
        return Ok(());
    };
    if rows.iter().all(|r| r.voltage_v.is_none()) {
        return Ok(());
    }
    let mut alphas: Vec<Option<f64>> = Vec::new();
    for r in &rows {
        if !alphas.contains(&r.alpha_deg) {
            alphas.push(r.alpha_deg);
        }
    }
    let mut series = Vec::new();
    for a in &alphas {
        let label = a.map(|a| format!("α = {a} deg")).unwrap_or_default();
        let pick = |f: fn(&BoundaryRow) -> Option<f64>| -> Vec<(f64, f64)> {
            rows.iter()
                .filter(|r| r.alpha_deg == *a)
                .filter_map(|r| Some((r.voltage_v?, f(r)?)))
                .collect()
        };
        series.push(Series {
            label: format!("{label}: largest D kept"),
            points: pick(|r| r.smallest_slipping_mm.and(r.largest_kept_mm)),
            dashed: false,
        });
        let open = pick(|r| {
            if r.smallest_slipping_mm.is_none() {
                r.largest_kept_mm
            } else {
                None
            }
        });
        if !open.is_empty() {
            series.push(Series {
                label: format!("{label}: no slip up to the sweep's end"),
                points: open,
                dashed: true,
            });
        }
        series.push(Series {
            label: format!("{label}: D at slip_margin = 1"),
            points: pick(|r| r.margin_one_mm),
            dashed: true,
        });
    }
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    draw_panels(
        &dir.join("slip_boundary.svg"),
        &[Panel {
            title: "Slip boundary: largest propeller diameter that keeps synchronism".into(),
            x_label: "motor voltage [V]".into(),
            y_label: "propeller diameter [mm]".into(),
            series,
        }],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boundary_of_a_small_table() {
        let csv = "point,propeller.hydro.diameter_mm,operating.voltage_v,slips,slip_margin,error\n\
                   0,80,9,0,2.0,\n1,100,9,0,1.25,\n2,120,9,1,0.8,\n3,80,12,1,0.9,\n";
        let t = ResultsTable::parse(csv, Path::new("r.csv")).unwrap();
        let b = slip_boundary(&t).unwrap();
        assert_eq!(b.len(), 2);
        assert_eq!(b[0].largest_kept_mm, Some(100.0));
        assert_eq!(b[0].smallest_slipping_mm, Some(120.0));
        // margin ∝ D^-k through (100, 1.25) and (120, 0.8): 1 at D = 100·(1.25)^(1/k)
        let k = (1.25f64 / 0.8).ln() / 1.2f64.ln();
        let expect = 100.0 * 1.25f64.powf(1.0 / k);
        assert!((b[0].margin_one_mm.unwrap() - expect).abs() < 1e-9);
        assert_eq!(b[1].largest_kept_mm, None);
        assert!(boundary_markdown(&t).contains("| 12.00 | — | none (all slip) | 80.0 |"));
    }

    /// A voltage at which no swept diameter slips has no boundary inside the sweep: the summary
    /// and the plot say "no slip up to the sweep's end" instead of drawing the sweep's last
    /// diameter as the boundary.
    #[test]
    fn no_slip_up_to_the_sweep_end_is_marked_not_drawn_as_a_boundary() {
        let csv = "point,propeller.hydro.diameter_mm,operating.voltage_v,slips,slip_margin,error\n\
                   0,80,6,0,3.0,\n1,120,6,0,1.6,\n2,80,9,0,2.0,\n3,120,9,1,0.8,\n\
                   4,80,12,1,0.9,\n5,120,12,1,0.5,\n";
        let t = ResultsTable::parse(csv, Path::new("r.csv")).unwrap();
        assert!(
            boundary_markdown(&t).contains("| 6.00 | — | 120.0 (sweep's end) | none slips |"),
            "{}",
            boundary_markdown(&t)
        );
        let dir = tempfile::tempdir().unwrap();
        write_boundary_plot(dir.path(), &t).unwrap();
        let svg = std::fs::read_to_string(dir.path().join("slip_boundary.svg")).unwrap();
        assert!(
            svg.contains("no slip up to the sweep&apos;s end")
                || svg.contains("no slip up to the sweep's end"),
            "{svg}"
        );
        assert!(svg.contains("motor voltage [V]") && svg.contains("propeller diameter [mm]"));
    }
}
