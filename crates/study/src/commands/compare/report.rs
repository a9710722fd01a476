//! The outputs of `studies compare`: the per-pose CSV, the markdown summary, the SVG overlay.

use super::{out_deg, Comparison, Side};
use crate::output::plot::{draw_panels, Panel, Series};
use crate::Error;
use rmct_core::AngleState;
use std::io::Write;
use std::path::Path;

/// An (x, y) point of a plotted series.
type Point = (f64, f64);

fn opt(x: Option<f64>) -> String {
    x.map_or_else(String::new, |v| format!("{v}"))
}

/// One row per pose: the pose [°] and both sides' torques [N·m].
pub fn write_points_csv(w: &mut dyn Write, c: &Comparison) -> std::io::Result<()> {
    writeln!(
        w,
        "alpha_deg,theta_h_deg,twist_deg,reference_motor_torque_nm,candidate_motor_torque_nm,reference_propeller_torque_nm,candidate_propeller_torque_nm,reference_fork_torque_nm,candidate_fork_torque_nm"
    )?;
    for p in &c.points {
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{}",
            out_deg(p.pose.alpha_rad),
            out_deg(p.pose.theta_h_rad),
            out_deg(p.pose.twist_rad),
            p.reference.motor_nm,
            p.candidate.motor_nm,
            p.reference.propeller_nm,
            p.candidate.propeller_nm,
            opt(p.reference.fork_nm),
            opt(p.candidate.fork_nm),
        )?;
    }
    Ok(())
}

/// The summary as markdown: every metric of the module doc, reference against candidate.
pub fn to_markdown(c: &Comparison) -> String {
    let mut s = format!(
        "# Coupling comparison\n\nreference: {}\ncandidate: {}\nposes: {}\n\n",
        c.reference, c.candidate, c.pose_count
    );
    s.push_str(&format!(
        "RMS propeller-torque difference: {:.5} N.m = {:.2} % of the reference peak {:.5} N.m\n\n",
        c.rms_propeller_nm, c.rms_propeller_pct, c.reference_peak_nm
    ));
    s.push_str(
        "| quantity | alpha [deg] | reference | candidate | error |\n|---|---|---|---|---|\n",
    );
    for p in &c.peaks {
        s.push_str(&format!(
            "| peak propeller torque [N.m] | {} | {:.5} | {:.5} | {:+.2} % |\n| peak twist [deg] | {} | {:.2} | {:.2} | {:+.2} deg |\n",
            p.alpha_deg, p.reference_nm, p.candidate_nm, p.error_pct, p.alpha_deg,
            p.reference_twist_deg, p.candidate_twist_deg, p.twist_error_deg
        ));
    }
    for k in &c.stiffness {
        s.push_str(&format!(
            "| secant stiffness 0-5 deg [N.m/rad] | {} | {:.4} | {:.4} | {:+.2} % |\n",
            k.alpha_deg, k.reference_nm_per_rad, k.candidate_nm_per_rad, k.error_pct
        ));
    }
    if let Some(r) = &c.alpha_ratio {
        s.push_str(&format!(
            "| motor-torque peak ratio alpha/0 | {} | {:.4} | {:.4} | {:+.2} % |\n",
            r.alpha_deg,
            r.reference,
            r.candidate,
            100.0 * (r.candidate - r.reference) / r.reference
        ));
    }
    if !c.theta_h.is_empty() {
        s.push_str("\ntheta_h variation (propeller torque):\n\n| alpha [deg] | twist [deg] | theta_h [deg] | reference [N.m] | candidate [N.m] | difference [N.m] |\n|---|---|---|---|---|---|\n");
        for p in &c.theta_h {
            s.push_str(&format!(
                "| {} | {} | {} | {:.5} | {:.5} | {:+.5} |\n",
                p.alpha_deg,
                p.twist_deg,
                p.theta_h_deg,
                p.reference_nm,
                p.candidate_nm,
                p.difference_nm
            ));
        }
    }
    if !c.fork.is_empty() {
        s.push_str("\nfork torque at alpha != 0:\n\n| alpha [deg] | theta_h [deg] | twist [deg] | reference [N.m] | candidate [N.m] | error |\n|---|---|---|---|---|---|\n");
        for p in &c.fork {
            s.push_str(&format!(
                "| {} | {} | {} | {:.5} | {:.5} | {:+.1} % |\n",
                p.alpha_deg,
                p.theta_h_deg,
                p.twist_deg,
                p.reference_nm,
                p.candidate_nm,
                p.error_pct
            ));
        }
        let mut alphas: Vec<f64> = c.fork.iter().map(|f| f.alpha_deg).collect();
        alphas.sort_by(f64::total_cmp);
        alphas.dedup();
        for a in alphas {
            if let Some(w) = c.fork_worst_pct_at(a) {
                s.push_str(&format!(
                    "\nworst fork-torque error at alpha = {a} deg: {w:.1} %"
                ));
            }
        }
        s.push('\n');
    }
    s
}

/// Propeller torque (and fork torque at α ≠ 0) against twist, one curve per (α, θh) with at
/// least 3 poses: the reference dashed, the candidate solid; a law side is drawn at 0.5° steps
/// over the curve's twist range, a table side at its poses.
pub fn plot_overlay(
    path: &Path,
    c: &Comparison,
    reference: &Side,
    candidate: &Side,
) -> Result<(), Error> {
    let mut keys: Vec<(f64, f64)> = Vec::new();
    for p in &c.points {
        let k = (p.pose.alpha_rad, p.pose.theta_h_rad);
        if !keys
            .iter()
            .any(|q| (q.0 - k.0).abs() < 1e-9 && (q.1 - k.1).abs() < 1e-9)
        {
            keys.push(k);
        }
    }
    let mut torque = Vec::new();
    let mut fork = Vec::new();
    for (a, h) in keys {
        let mut pts: Vec<_> = c
            .points
            .iter()
            .filter(|p| {
                (p.pose.alpha_rad - a).abs() < 1e-9 && (p.pose.theta_h_rad - h).abs() < 1e-9
            })
            .collect();
        if pts.len() < 3 {
            continue;
        }
        pts.sort_by(|x, y| x.pose.twist_rad.total_cmp(&y.pose.twist_rad));
        let (t0, t1) = (pts[0].pose.twist_rad, pts[pts.len() - 1].pose.twist_rad);
        for (side, dashed) in [(reference, true), (candidate, false)] {
            let name = format!("{} α = {}°, θh = {}°", side.label(), out_deg(a), out_deg(h));
            let (tq, fk): (Vec<Point>, Vec<Point>) = match side {
                Side::Law { law, .. } => {
                    use rayon::prelude::*;
                    let n = ((t1 - t0).to_degrees() / 0.5).ceil().max(1.0) as usize;
                    // independent poses, in parallel, collected in order
                    let curve: Vec<(Point, Point)> = (0..=n)
                        .into_par_iter()
                        .map(|i| {
                            let t = t0 + (t1 - t0) * i as f64 / n as f64;
                            let v = law.torques(&AngleState::from_twist(t, h, a));
                            (
                                (t.to_degrees(), v.propeller_nm),
                                (t.to_degrees(), v.fork_nm),
                            )
                        })
                        .collect();
                    curve.into_iter().unzip()
                }
                Side::Table { .. } => pts
                    .iter()
                    .map(|p| {
                        let v = if dashed { p.reference } else { p.candidate };
                        let t = p.pose.twist_rad.to_degrees();
                        ((t, v.propeller_nm), (t, v.fork_nm.unwrap_or(f64::NAN)))
                    })
                    .unzip(),
            };
            torque.push(Series {
                label: name.clone(),
                points: tq,
                dashed,
            });
            if a.abs() > 1e-9 {
                fork.push(Series {
                    label: name,
                    points: fk,
                    dashed,
                });
            }
        }
    }
    let mut panels = vec![Panel {
        title: format!(
            "{} (dashed) vs {}: propeller torque",
            c.reference, c.candidate
        ),
        x_label: "twist θm − θh [°]".into(),
        y_label: "propeller torque [N·m]".into(),
        series: torque,
    }];
    if !fork.is_empty() {
        panels.push(Panel {
            title: "fork torque (α ≠ 0)".into(),
            x_label: "twist θm − θh [°]".into(),
            y_label: "fork torque [N·m]".into(),
            series: fork,
        });
    }
    draw_panels(path, &panels)
}
