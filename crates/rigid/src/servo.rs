//! The servo that sets α: a position controller with the servo's torque and speed limits.
//!
//! The rigid model does not impose α: the fork is a free body about y0 driven by the torque of
//! this controller, so the servo torque "needed to move and hold α" is an output. The law is a
//! computed-torque PID on the fork axis,
//!
//! τ = sat_{±τmax}( I_y23·α̈_r + K_d·(α̇_r − α̇) + K_p·(α_r − α) + K_i·∫(α_r − α) dt ),
//!
//! with the reference (α_r, α̇_r, α̈_r) from the scenario's [`AlphaProfile`], α̇_r clamped to the
//! servo's no-load speed and the gains placing a triple closed-loop pole at ω_b = 2π·bandwidth:
//! K_p = 3·I·ω_b², K_d = 3·I·ω_b, K_i = I·ω_b³ (I = I_y23). The integral is frozen while the
//! output saturates (anti-windup). The servo does not know the fork friction nor the
//! gyroscopic and magnetic moments: the feedback rejects them.

use rmct_core::drive::ServoParams;
use rmct_core::scenario::{AlphaProfile, AlphaState};

/// The servo's position controller and its integrator state.
#[derive(Debug, Clone, PartialEq)]
pub struct ServoController {
    inertia_kg_m2: f64,
    kp: f64,
    kd: f64,
    ki: f64,
    max_torque_nm: f64,
    max_rate_rad_per_s: f64,
    integral_rad_s: f64,
}

impl ServoController {
    /// Controller of a servo with limits and bandwidth `servo` on the fork inertia
    /// `fork_inertia_kg_m2` (I_y23).
    pub fn new(servo: &ServoParams, fork_inertia_kg_m2: f64) -> Self {
        let i = fork_inertia_kg_m2;
        let wb = 2.0 * std::f64::consts::PI * servo.bandwidth_hz;
        Self {
            inertia_kg_m2: i,
            kp: 3.0 * i * wb * wb,
            kd: 3.0 * i * wb,
            ki: i * wb * wb * wb,
            max_torque_nm: servo.max_torque_nm,
            max_rate_rad_per_s: servo.max_speed_rad_per_s,
            integral_rad_s: 0.0,
        }
    }

    /// The reference at `t_s`, with α̇ clamped to the servo's speed limit.
    pub fn reference(&self, profile: &AlphaProfile, t_s: f64) -> AlphaState {
        let mut r = profile.at(t_s);
        r.rate_rad_per_s = r
            .rate_rad_per_s
            .clamp(-self.max_rate_rad_per_s, self.max_rate_rad_per_s);
        r
    }

    /// Servo torque about y0 [N·m] at measured α, α̇, and advances the integrator by `dt_s`.
    pub fn torque_nm(
        &mut self,
        r: &AlphaState,
        alpha_rad: f64,
        rate_rad_per_s: f64,
        dt_s: f64,
    ) -> f64 {
        let e = r.alpha_rad - alpha_rad;
        let raw = self.inertia_kg_m2 * r.accel_rad_per_s2
            + self.kd * (r.rate_rad_per_s - rate_rad_per_s)
            + self.kp * e
            + self.ki * self.integral_rad_s;
        let out = raw.clamp(-self.max_torque_nm, self.max_torque_nm);
        if out == raw {
            self.integral_rad_s += e * dt_s;
        }
        out
    }

    /// Torque limit [N·m].
    pub fn max_torque_nm(&self) -> f64 {
        self.max_torque_nm
    }
}

#[cfg(test)]
mod tests {
    //! On a bare inertia the loop tracks a servo move and saturates at the torque limit.
    use super::*;

    #[test]
    fn tracks_a_move_on_a_pure_inertia_and_respects_limits() {
        // the prototype's servo (Futaba S3003 at 6 V) and fork, written by hand
        let servo = ServoParams {
            max_torque_nm: 0.40,
            max_speed_rad_per_s: 316f64.to_radians(),
            bandwidth_hz: 10.0,
        };
        let i = 4.0e-5;
        let mut c = ServoController::new(&servo, i);
        let p = AlphaProfile::Move {
            from_rad: 0.0,
            to_rad: 0.5,
            start_s: 0.01,
            max_rate_rad_per_s: 5.0,
            max_accel_rad_per_s2: 300.0,
        };
        let (mut a, mut w, dt) = (0.0, 0.0, 1e-5);
        let mut worst: f64 = 0.0;
        for n in 0..50_000 {
            let t = n as f64 * dt;
            let r = c.reference(&p, t);
            let tau = c.torque_nm(&r, a, w, dt);
            assert!(tau.abs() <= servo.max_torque_nm);
            w += tau / i * dt;
            a += w * dt;
            worst = worst.max((r.alpha_rad - a).abs());
        }
        // the feedforward makes tracking exact up to the integration error of this test (O(dt))
        assert!(worst < 1e-3, "{worst}");
        assert!((a - 0.5).abs() < 1e-4);
    }
}
