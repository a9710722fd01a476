//! The magnetic angle (paper §III-A, eqs. 1–3) and nonhomokinetics.
//!
//! The magnetic angle of a limb is the angle between its pole axis and the limb's radial axis
//! brought into the magnetic-effects plane (O, x0, y0). Two projections exist and differ by
//! several degrees per limb at α = 30°:
//! - **along z3** (the paper's eq. 2): the limb axis slides along the propeller axis until it meets
//!   the plane, θhp = arctan(tan θh · cos α). This is what eq. 15 and every model here use.
//! - **orthogonal** onto the plane: θhp = arctan(tan θh / cos α). Provided for comparison only.

use crate::frames;
use nalgebra::{Rotation3, Vector3};

/// Projected limb angle along z3, eq. 2: θhp = arctan(tan θh · cos α), written with atan2 so
/// it is continuous through θh = ±π/2 and valid for every θh (eq. 2 holds for α ∈ [−π/2, π/2]).
pub fn projected_limb_angle(theta_h_rad: f64, alpha_rad: f64) -> f64 {
    (theta_h_rad.sin() * alpha_rad.cos()).atan2(theta_h_rad.cos())
}

/// Derivative of [`projected_limb_angle`] with respect to θh:
/// dθhp/dθh = cos α / (cos²θh + cos²α·sin²θh). Its mean over one revolution is 1.
pub fn projected_limb_angle_rate(theta_h_rad: f64, alpha_rad: f64) -> f64 {
    let (s, c) = theta_h_rad.sin_cos();
    let ca = alpha_rad.cos();
    ca / (c * c + ca * ca * s * s)
}

/// Orthogonal projection of the limb axis onto the magnetic-effects plane:
/// arctan(tan θh / cos α). Not the paper's definition (see the module doc).
pub fn orthogonal_projected_limb_angle(theta_h_rad: f64, alpha_rad: f64) -> f64 {
    theta_h_rad.sin().atan2(theta_h_rad.cos() * alpha_rad.cos())
}

/// Magnetic angle of limb 0, eq. 3: θ = θm − arctan(tan θh · cos α) (not wrapped).
pub fn magnetic_angle(theta_m_rad: f64, theta_h_rad: f64, alpha_rad: f64) -> f64 {
    theta_m_rad - projected_limb_angle(theta_h_rad, alpha_rad)
}

/// Magnetic angle of the limb at angle `limb_rad` in R3 against the pole at the same angle in R1:
/// θ_k = (θm + φk) − arctan(tan(θh + φk)·cos α). For four poles, φ = 0 gives eq. 15's θ− and
/// φ = π/2 its θ+.
pub fn limb_magnetic_angle(
    theta_m_rad: f64,
    theta_h_rad: f64,
    alpha_rad: f64,
    limb_rad: f64,
) -> f64 {
    theta_m_rad + limb_rad - projected_limb_angle(theta_h_rad + limb_rad, alpha_rad)
}

/// Nonhomokinetic deviation of limb 0 at equal shaft angles: θh − arctan(tan θh · cos α).
pub fn nonhomokinetic_deviation(theta_h_rad: f64, alpha_rad: f64) -> f64 {
    crate::units::wrap_pi(theta_h_rad - projected_limb_angle(theta_h_rad, alpha_rad))
}

/// Exact maximum of the nonhomokinetic deviation and the propeller angle where it occurs:
/// at tan θh = 1/√cos α the deviation is θh − arctan(√cos α) (4.12° at α = 30°; paper: 4.11°).
pub fn max_nonhomokinetic_deviation(alpha_rad: f64) -> (f64, f64) {
    let c = alpha_rad.cos().abs();
    let theta_h = (1.0 / c.sqrt()).atan();
    (theta_h - c.sqrt().atan(), theta_h)
}

/// Magnetic angle of a limb computed from general 3-D orientations: the limb axis
/// d = R3·(cos φ, sin φ, 0) is moved along the propeller axis a = R3·z until it meets the
/// magnet-carrier plane n·p = 0 with n = R1·z (the projection of eq. 2, for any orientation),
/// p = d − (n·d)/(n·a)·a; the result is the angle from p to the pole at φ in R1.
///
/// With R1 = Rot(z0, θm) and R3 = Rot(y0, α)·Rot(z2, θh) it equals [`limb_magnetic_angle`]
/// modulo 2π. Used by the rigid-body model on real body orientations.
pub fn limb_magnetic_angle_3d(r1: &Rotation3<f64>, r3: &Rotation3<f64>, limb_rad: f64) -> f64 {
    let d = r3 * Vector3::new(limb_rad.cos(), limb_rad.sin(), 0.0);
    let a = r3 * Vector3::z();
    let n = r1 * Vector3::z();
    let p = d - a * (n.dot(&d) / n.dot(&a));
    let p1 = r1.inverse() * p;
    crate::units::wrap_pi(limb_rad - p1.y.atan2(p1.x))
}

/// Convenience: [`limb_magnetic_angle_3d`] at the frames of (θm, θh, α).
pub fn limb_magnetic_angle_from_frames(
    theta_m_rad: f64,
    theta_h_rad: f64,
    alpha_rad: f64,
    limb_rad: f64,
) -> f64 {
    limb_magnetic_angle_3d(
        &frames::motor_rotation(theta_m_rad),
        &frames::propeller_rotation(theta_h_rad, alpha_rad),
        limb_rad,
    )
}

#[cfg(test)]
mod tests {
    //! Eq. 2–3 against the 3-D construction, the paper's 4.11° and the α = 0 limit (eq. 1).
    use super::*;
    use crate::units::{deg_to_rad, rad_to_deg, wrap_pi};
    use proptest::prelude::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn max_deviation_at_30_deg_is_4_12_deg() {
        let a = deg_to_rad(30.0);
        let (dev, th) = max_nonhomokinetic_deviation(a);
        assert!(
            (rad_to_deg(dev) - 4.12).abs() < 0.005,
            "{}",
            rad_to_deg(dev)
        );
        assert!((th.tan() - 1.0 / a.cos().sqrt()).abs() < 1e-12);
        // a brute-force scan over one revolution finds the same maximum (paper: 4.11°)
        let scan = (0..36000)
            .map(|i| nonhomokinetic_deviation(i as f64 * 1e-2_f64.to_radians(), a))
            .fold(f64::MIN, f64::max);
        assert!((scan - dev).abs() < 1e-6);
    }

    #[test]
    fn deviation_vanishes_at_alpha_zero_and_at_quarter_turns() {
        for i in 0..720 {
            let th = deg_to_rad(i as f64 * 0.5);
            assert!(nonhomokinetic_deviation(th, 0.0).abs() < 1e-12);
            assert!(
                (wrap_pi(magnetic_angle(th + 0.1, th, 0.0)) - 0.1).abs() < 1e-12,
                "eq. 1"
            );
        }
        for k in 0..4 {
            assert!(nonhomokinetic_deviation(k as f64 * FRAC_PI_2, 0.5).abs() < 1e-12);
        }
    }

    #[test]
    fn orthogonal_projection_differs_by_degrees_at_30() {
        let a = deg_to_rad(30.0);
        let th = deg_to_rad(45.0);
        let d = rad_to_deg(orthogonal_projected_limb_angle(th, a) - projected_limb_angle(th, a));
        assert!(d > 8.0, "{d}");
    }

    #[test]
    fn rate_matches_finite_difference_and_averages_to_one() {
        let a = 0.5;
        let mut sum = 0.0;
        let n = 4000;
        for i in 0..n {
            let th = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
            let h = 1e-6;
            let fd = wrap_pi(projected_limb_angle(th + h, a) - projected_limb_angle(th - h, a))
                / (2.0 * h);
            if (th - FRAC_PI_2).abs() > 1e-3 && (th - 3.0 * FRAC_PI_2).abs() > 1e-3 {
                assert!((fd - projected_limb_angle_rate(th, a)).abs() < 1e-6);
            }
            sum += projected_limb_angle_rate(th, a);
        }
        assert!((sum / n as f64 - 1.0).abs() < 1e-9);
    }

    proptest! {
        #[test]
        fn three_d_matches_eq3(tm in -10.0..10.0f64, th in -10.0..10.0f64, a in -1.2..1.2f64, k in 0u32..8) {
            let phi = k as f64 * std::f64::consts::PI / 4.0;
            let e = wrap_pi(limb_magnetic_angle(tm, th, a, phi));
            let g = limb_magnetic_angle_from_frames(tm, th, a, phi);
            prop_assert!(wrap_pi(e - g).abs() < 1e-9, "eq3 {} vs 3d {}", e, g);
        }
    }
}
