//! `studies torque`: static torque–twist curves of a coupling law (paper Fig. 7).

use crate::Error;
use rmct_core::units::{deg_to_rad, rad_to_deg};
use rmct_core::{AngleState, CouplingLaw};

/// One point of a torque–twist curve (file units: degrees).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueRow {
    /// α [°].
    pub alpha_deg: f64,
    /// Propeller angle θh [°].
    pub theta_h_deg: f64,
    /// Twist θm − θh [°] (0 = stable no-load equilibrium at α = 0).
    pub twist_deg: f64,
    /// Coupling torque on the motor about z1 [N·m].
    pub motor_torque_nm: f64,
    /// Coupling torque on the propeller about z3 [N·m].
    pub propeller_torque_nm: f64,
    /// Torque of the field on the inner rotor about the fork axis y0, T_α = ∂W′/∂α [N·m]
    /// (negative at α > 0: the servo's holding load; zero for a law without one).
    pub fork_torque_nm: f64,
}

impl TorqueRow {
    /// The row in the order of [`crate::commands::csv_out::TORQUE_COLUMNS`].
    pub fn values(&self) -> [f64; 6] {
        [
            self.alpha_deg,
            self.theta_h_deg,
            self.twist_deg,
            self.motor_torque_nm,
            self.propeller_torque_nm,
            self.fork_torque_nm,
        ]
    }
}

/// Summary of one (α, θh) curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveSummary {
    /// α [°].
    pub alpha_deg: f64,
    /// θh [°].
    pub theta_h_deg: f64,
    /// Largest propeller torque on the curve [N·m].
    pub peak_propeller_torque_nm: f64,
    /// Twist where it occurs [°].
    pub peak_twist_deg: f64,
    /// Largest |motor torque| on the curve [N·m].
    pub peak_motor_torque_nm: f64,
    /// dT_h/dδ at twist 0 [N·m/rad].
    pub stiffness_nm_per_rad: f64,
}

/// Twist grid: from −P/2 to +P/2 (one period P = 360°/N) in steps of `step_deg`, both ends included.
pub fn twist_grid_deg(pole_count: u32, step_deg: f64) -> Result<Vec<f64>, Error> {
    if !(step_deg.is_finite() && step_deg > 0.0) {
        return Err(Error::argument(
            "--step-deg",
            format!("must be a finite number > 0, got {step_deg}"),
        ));
    }
    let half = 180.0 / pole_count as f64;
    let n = (2.0 * half / step_deg).round() as i64;
    if n > 1_000_000 {
        return Err(Error::argument(
            "--step-deg",
            "too small (more than 10^6 points per curve)",
        ));
    }
    Ok((0..=n)
        .map(|i| -half + i as f64 * step_deg)
        .filter(|t| *t <= half + 1e-9)
        .collect())
}

/// Torque–twist curves of `law` at every (α, θh) pair, twist on [`twist_grid_deg`].
pub fn torque_curves(
    law: &dyn CouplingLaw,
    alphas_deg: &[f64],
    thetas_h_deg: &[f64],
    step_deg: f64,
) -> Result<Vec<TorqueRow>, Error> {
    for &a in alphas_deg {
        if !(a.is_finite() && a.abs() < 90.0) {
            return Err(Error::argument(
                "--alpha-deg",
                format!("|alpha| must be below 90 deg, got {a}"),
            ));
        }
    }
    if let Some(t) = thetas_h_deg.iter().find(|t| !t.is_finite()) {
        return Err(Error::argument(
            "--theta-h-deg",
            format!("must be finite, got {t}"),
        ));
    }
    for &a in alphas_deg {
        crate::model::models::check_alpha_range(law, deg_to_rad(a), "--alpha-deg")?;
    }
    let grid = twist_grid_deg(law.pole_count(), step_deg)?;
    let mut poses = Vec::with_capacity(alphas_deg.len() * thetas_h_deg.len() * grid.len());
    for &alpha_deg in alphas_deg {
        for &theta_h_deg in thetas_h_deg {
            for &twist_deg in &grid {
                poses.push((alpha_deg, theta_h_deg, twist_deg));
            }
        }
    }
    // poses in parallel (a mesh-level law costs seconds per pose), collected in order
    use rayon::prelude::*;
    Ok(poses
        .par_iter()
        .map(|&(alpha_deg, theta_h_deg, twist_deg)| {
            let s = AngleState::from_twist(
                deg_to_rad(twist_deg),
                deg_to_rad(theta_h_deg),
                deg_to_rad(alpha_deg),
            );
            let t = law.torques(&s);
            TorqueRow {
                alpha_deg,
                theta_h_deg,
                twist_deg,
                motor_torque_nm: t.motor_nm,
                propeller_torque_nm: t.propeller_nm,
                fork_torque_nm: t.fork_nm,
            }
        })
        .collect())
}

/// Peak torques and stiffness of each curve in `rows` (in order of appearance).
pub fn summarize(law: &dyn CouplingLaw, rows: &[TorqueRow]) -> Vec<CurveSummary> {
    let mut out: Vec<CurveSummary> = Vec::new();
    for r in rows {
        let same = |c: &CurveSummary| c.alpha_deg == r.alpha_deg && c.theta_h_deg == r.theta_h_deg;
        let c = match out.iter_mut().find(|c| same(c)) {
            Some(c) => c,
            None => {
                let s =
                    AngleState::from_twist(0.0, deg_to_rad(r.theta_h_deg), deg_to_rad(r.alpha_deg));
                out.push(CurveSummary {
                    alpha_deg: r.alpha_deg,
                    theta_h_deg: r.theta_h_deg,
                    peak_propeller_torque_nm: f64::NEG_INFINITY,
                    peak_twist_deg: f64::NAN,
                    peak_motor_torque_nm: 0.0,
                    stiffness_nm_per_rad: law.stiffness_nm_per_rad(&s),
                });
                out.last_mut().expect("just pushed")
            }
        };
        if r.propeller_torque_nm > c.peak_propeller_torque_nm {
            c.peak_propeller_torque_nm = r.propeller_torque_nm;
            c.peak_twist_deg = r.twist_deg;
        }
        c.peak_motor_torque_nm = c.peak_motor_torque_nm.max(r.motor_torque_nm.abs());
    }
    out
}

/// Twist in degrees of a state (for writers).
pub fn twist_deg(s: &AngleState) -> f64 {
    rad_to_deg(s.twist_rad())
}

#[cfg(test)]
mod tests {
    //! The FEM fit's curves: peak A·N/2 = 0.23 N·m at 22.5°, stiffness 0.92 N·m/rad at α = 0.
    use super::*;

    #[test]
    fn fem_fit_peak_and_stiffness() {
        let law = rmct_core::FemFit::default();
        let rows = torque_curves(&law, &[0.0, 30.0], &[0.0], 0.5).unwrap();
        let s = summarize(&law, &rows);
        assert_eq!(s.len(), 2);
        assert!((s[0].peak_propeller_torque_nm - 0.23).abs() < 1e-12);
        assert!((s[0].peak_twist_deg - 22.5).abs() < 1e-9);
        assert!((s[0].stiffness_nm_per_rad - 0.92).abs() < 1e-6);
        assert!(torque_curves(&law, &[95.0], &[0.0], 0.5).is_err());
        assert!(torque_curves(&law, &[0.0], &[0.0], 0.0).is_err());
    }
}
