//! The DC motor's electrical equation (eq. 10), integrated alongside each Rapier step.

use rmct_core::drive::motor_current_rate;
use rmct_core::Design;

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
    pub fn torque_nm(&self, d: &Design) -> f64 {
        rmct_core::drive::motor_torque_nm(self.current_a, d)
    }

    /// One step of eq. 10, L·dI/dt = U − R·I − λ·ω_m, by linearly implicit Euler in I with the
    /// shaft speed ω_m at the end of the step:
    /// I ← I + dt·f(I)/(1 + dt·R/L), f = [`motor_current_rate`].
    ///
    /// Exact for the steady state and unconditionally stable in the electrical time constant L/R
    /// (0.65 ms for the prototype, 6.5 steps of 1e-4 s).
    pub fn advance(&mut self, voltage_v: f64, omega_m_rad_per_s: f64, dt_s: f64, d: &Design) {
        if self.open {
            self.current_a = 0.0;
            return;
        }
        let rate = motor_current_rate(voltage_v, self.current_a, omega_m_rad_per_s, d);
        let stiff = dt_s * d.motor.resistance_ohm.value / d.motor.inductance_h.value;
        self.current_a += dt_s * rate / (1.0 + stiff);
    }
}

#[cfg(test)]
mod tests {
    //! Eq. 10 at a locked rotor: I(t) = (U/R)(1 − e^{−tR/L}), and the steady state (U − λω)/R.
    use super::*;

    fn design() -> Design {
        Design::from_toml_str(include_str!("../../../geometry/chocron2014.toml")).unwrap()
    }

    #[test]
    fn locked_rotor_current_rises_with_l_over_r() {
        let d = design();
        let (r, l) = (d.motor.resistance_ohm.value, d.motor.inductance_h.value);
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
        let steady = (6.44 - d.motor.torque_constant_nm_per_a.value * 90.0) / r;
        assert!((m.current_a - steady).abs() < 1e-12);
    }

    #[test]
    fn open_circuit_carries_no_current() {
        let d = design();
        let mut m = MotorCircuit {
            current_a: 0.3,
            open: true,
        };
        m.advance(6.44, 10.0, 1e-4, &d);
        assert_eq!(m.current_a, 0.0);
    }
}
