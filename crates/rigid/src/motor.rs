//! The DC motor's electrical equation (eq. 10), integrated alongside each Rapier step.

use rmct_core::drive::MotorParams;

/// Armature state: current I_m [A].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotorCircuit {
    /// Armature current I_m [A].
    pub current_a: f64,
    /// Open terminals: no current flows whatever the voltage (used by energy tests).
    pub open: bool,
}

impl MotorCircuit {
    /// Electromagnetic torque τm = λ·I_m (eq. 10) [N·m].
    pub fn torque_nm(&self, m: &MotorParams) -> f64 {
        m.torque_nm(self.current_a)
    }

    /// One step of eq. 10, L·dI/dt = U − R·I − λ·ω_m, by linearly implicit Euler in I with the
    /// shaft speed ω_m at the end of the step:
    /// I ← I + dt·f(I)/(1 + dt·R/L), f = [`MotorParams::current_rate`].
    ///
    /// Exact for the steady state and unconditionally stable in the electrical time constant L/R
    /// (0.65 ms for the prototype, 6.5 steps of 1e-4 s).
    pub fn advance(&mut self, voltage_v: f64, omega_m_rad_per_s: f64, dt_s: f64, m: &MotorParams) {
        if self.open {
            self.current_a = 0.0;
            return;
        }
        let rate = m.current_rate(voltage_v, self.current_a, omega_m_rad_per_s);
        let stiff = dt_s * m.resistance_ohm / m.inductance_h;
        self.current_a += dt_s * rate / (1.0 + stiff);
    }
}

#[cfg(test)]
mod tests {
    //! Eq. 10 at a locked rotor: I(t) = (U/R)(1 − e^{−tR/L}), and the steady state (U − λω)/R.
    use super::*;
    use rmct_core::drive::Friction;

    /// A motor like the prototype's (geometry/chocron2014.toml, rounded), written by hand.
    fn motor() -> MotorParams {
        MotorParams {
            resistance_ohm: 1.53,
            inductance_h: 1.0e-3,
            torque_constant_nm_per_a: 0.06,
            inertia_kg_m2: 8.7e-4,
            friction: Friction {
                dry_nm: 0.0,
                viscous_nm_s_per_rad: 0.0,
                quadratic_nm_s2_per_rad2: 0.0,
                velocity_scale_rad_per_s: 0.05,
            },
        }
    }

    #[test]
    fn locked_rotor_current_rises_with_l_over_r() {
        let d = motor();
        let (r, l) = (d.resistance_ohm, d.inductance_h);
        let mut m = MotorCircuit::default();
        let dt = 1e-5;
        let t_end = l / r;
        for _ in 0..(t_end / dt).round() as usize {
            m.advance(6.44, 0.0, dt, &d);
        }
        let exact = 6.44 / r * (1.0 - (-1.0f64).exp());
        // first-order method: error O(dt·R/L) ≈ 1.5 % of the transient at this step
        assert!(
            (m.current_a - exact).abs() / exact < 0.02,
            "{} {exact}",
            m.current_a
        );
        for _ in 0..10_000 {
            m.advance(6.44, 90.0, 1e-4, &d);
        }
        let steady = (6.44 - d.torque_constant_nm_per_a * 90.0) / r;
        assert!((m.current_a - steady).abs() < 1e-12);
    }

    #[test]
    fn open_circuit_carries_no_current() {
        let d = motor();
        let mut m = MotorCircuit {
            current_a: 0.3,
            open: true,
        };
        m.advance(6.44, 10.0, 1e-4, &d);
        assert_eq!(m.current_a, 0.0);
    }
}
