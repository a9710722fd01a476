//! Reference frames of the RMCT (paper §II, Figs. 4–5). All frames share the origin O.
//!
//! - R0: thruster body (fixed); z0 is the motor axis, the magnetic-effects plane is (O, x0, y0).
//! - R1 = Rot(z0, θm): motor shaft and magnet carrier; x1 is the axis of pole 0.
//! - R2 = Rot(y0, α): the fork (reconfiguration angle α).
//! - R3 = R2·Rot(z2, θh): propeller and spherical inner rotor; x3 is the axis of limb 0.

use nalgebra::{Rotation3, Vector3};

/// Orientation of the motor shaft R1 in R0: rotation by θm about z0.
pub fn motor_rotation(theta_m_rad: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::z_axis(), theta_m_rad)
}

/// Orientation of the fork R2 in R0: rotation by α about y0.
pub fn fork_rotation(alpha_rad: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::y_axis(), alpha_rad)
}

/// Orientation of the propeller R3 in R0: R2 followed by θh about z2.
pub fn propeller_rotation(theta_h_rad: f64, alpha_rad: f64) -> Rotation3<f64> {
    fork_rotation(alpha_rad) * Rotation3::from_axis_angle(&Vector3::z_axis(), theta_h_rad)
}

/// The generalized angles (θm, θh, α) recovered from actual body orientations R1 and R3
/// (as a rigid-body simulation produces them, with small joint drift).
///
/// θm = atan2(x1·y0, x1·x0); α = atan2(z3·x0, z3·z0) (the tilt of the propeller axis about y0);
/// θh is the rotation of R3 relative to R2 = Rot(y0, α) about z2.
pub fn angles_from_orientations(r1: &Rotation3<f64>, r3: &Rotation3<f64>) -> (f64, f64, f64) {
    let x1 = r1 * Vector3::x();
    let theta_m = x1.y.atan2(x1.x);
    let z3 = r3 * Vector3::z();
    let alpha = z3.x.atan2(z3.z);
    let rel = fork_rotation(alpha).inverse() * r3;
    let x3_in_r2 = rel * Vector3::x();
    let theta_h = x3_in_r2.y.atan2(x3_in_r2.x);
    (theta_m, theta_h, alpha)
}

#[cfg(test)]
mod tests {
    //! Frames compose as the paper's Fig. 4 describes, and angles survive a round trip.
    use super::*;

    #[test]
    fn propeller_axis_tilts_by_alpha_about_y0() {
        let a = 0.4_f64;
        let z3 = propeller_rotation(1.0, a) * Vector3::z();
        assert!((z3 - Vector3::new(a.sin(), 0.0, a.cos())).norm() < 1e-14);
    }

    #[test]
    fn angles_round_trip() {
        for &(tm, th, a) in &[(0.3, -1.2, 0.5), (2.9, 3.0, -0.52), (-3.0, 0.1, 0.0)] {
            let (m, h, al) =
                angles_from_orientations(&motor_rotation(tm), &propeller_rotation(th, a));
            assert!((m - tm).abs() < 1e-12 && (h - th).abs() < 1e-12 && (al - a).abs() < 1e-12);
        }
    }
}
