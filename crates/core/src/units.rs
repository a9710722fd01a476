//! Unit conversions used only at the file / CLI edge (everything inside is SI).

use std::f64::consts::PI;

/// Degrees to radians.
pub fn deg_to_rad(deg: f64) -> f64 {
    deg * PI / 180.0
}

/// Radians to degrees.
pub fn rad_to_deg(rad: f64) -> f64 {
    rad * 180.0 / PI
}

/// Revolutions per minute to rad/s: ω = 2π·n/60.
pub fn rpm_to_rad_per_s(rpm: f64) -> f64 {
    rpm * PI / 30.0
}

/// rad/s to revolutions per minute.
pub fn rad_per_s_to_rpm(rad_per_s: f64) -> f64 {
    rad_per_s * 30.0 / PI
}

/// Wraps an angle to (−π, π].
pub fn wrap_pi(rad: f64) -> f64 {
    let two_pi = 2.0 * PI;
    let mut a = rad.rem_euclid(two_pi);
    if a > PI {
        a -= two_pi;
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips() {
        assert!((rad_to_deg(deg_to_rad(30.0)) - 30.0).abs() < 1e-12);
        assert!((rpm_to_rad_per_s(885.0) - 92.677).abs() < 1e-3);
        assert!((rad_per_s_to_rpm(rpm_to_rad_per_s(123.4)) - 123.4).abs() < 1e-12);
    }

    #[test]
    fn wrap_is_in_range() {
        for k in -20..20 {
            let a = wrap_pi(0.3 + k as f64 * PI);
            assert!(a > -PI && a <= PI);
            assert!(((a - 0.3) / PI).round() * PI - (a - 0.3) < 1e-9);
        }
        assert!((wrap_pi(PI) - PI).abs() < 1e-15);
    }
}
