//! The propeller bushing as a journal: a sleeve of length L_b and bore radius r_b centred at
//! s_A along the propeller axis z3, the shaft's only transverse support.
//!
//! **Loads.** The joint reaction on the propeller — its part across z3: a force F and a moment
//! M about the sphere's centre O — is carried by the sleeve. With two edge loads at the sleeve's
//! ends s₁,₂ = s_A ∓ L_b/2 (a rigid shaft tilting in its clearance touches the bore at the two
//! edges), force and moment balance,
//!
//!   F₁ + F₂ = F,  s₁·z3 × F₁ + s₂·z3 × F₂ = M,
//!
//! give, with G = M × z3 (the moment as a transverse vector) and the moment about the sleeve's
//! centre M_A = G − s_A·F,
//!
//!   F₁,₂ = F/2 ∓ M_A/L_b,
//!
//! the usual F/2 ± M/L_b of a short bearing. The contact load the friction acts on is
//! |F₁| + |F₂|; for a pure moment it is 2|M|/L_b.
//!
//! **Pressure option.** A linear pressure along the sleeve, p(u) = F/L_b + 12·M_A·u/L_b³
//! (u = s − s_A; an elastic liner under a rigid shaft) has the same resultant and moment; its
//! contact load ∫|p| du is computed in closed form. For a pure moment it is 3|M|/L_b, 1.5 times
//! the edge loads (the edge loads are the least contact load that balances a moment: they put it
//! on the largest arm).
//!
//! **Friction.** Γ_B = μ·r_b·N·tanh(ω_h/ω_ε), N the contact load, regularised like eqs. 8–9.

use crate::design::{BushingDesign, PressureChoice};

impl BushingDesign {
    /// The journal of the section, if it has a sleeve length (`length_m`, `position_m` and
    /// `shaft_length_m`; the design's validation checks that they come together).
    pub fn journal(&self) -> Option<JournalParams> {
        let (l, s) = (self.length_m.as_ref()?, self.position_m.as_ref()?);
        Some(JournalParams {
            bore_radius_m: self.radius_m.value,
            length_m: l.value,
            position_m: s.value,
            friction_coefficient: self.friction_coefficient.value,
            pressure: match self.pressure {
                PressureChoice::Edge => PressureModel::Edge,
                PressureChoice::Linear => PressureModel::Linear,
            },
        })
    }
}

/// How the sleeve's contact pressure is distributed along its length.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PressureModel {
    /// Two edge loads F₁,₂ = F/2 ∓ M_A/L_b at the sleeve's ends (the default).
    #[default]
    Edge,
    /// A linear pressure p(u) = F/L_b + 12·M_A·u/L_b³ along the sleeve.
    Linear,
}

/// The journal bushing at A: geometry and friction coefficient, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JournalParams {
    /// Bore radius r_b [m].
    pub bore_radius_m: f64,
    /// Sleeve length L_b [m].
    pub length_m: f64,
    /// Distance s_A from O to the sleeve's centre along z3 [m].
    pub position_m: f64,
    /// Coulomb friction coefficient μ [-].
    pub friction_coefficient: f64,
    /// Edge loads or a linear pressure.
    pub pressure: PressureModel,
}

/// The two edge loads on the shaft and the contact load of the sleeve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JournalLoads {
    /// Edge load at the inner end s₁ = s_A − L_b/2 (on the propeller) [N].
    pub inner_n: [f64; 3],
    /// Edge load at the outer end s₂ = s_A + L_b/2 [N].
    pub outer_n: [f64; 3],
    /// Contact load N the friction acts on: |F₁| + |F₂| (edge), ∫|p| du (linear) [N].
    pub contact_n: f64,
}

impl JournalParams {
    /// Axial positions of the sleeve's ends (s₁, s₂) [m].
    pub fn ends_m(&self) -> (f64, f64) {
        (
            self.position_m - 0.5 * self.length_m,
            self.position_m + 0.5 * self.length_m,
        )
    }

    /// The sleeve's loads for the joint reaction across `z3` (unit): `force_n` and `moment_nm`
    /// about O (their components along z3 are dropped: the thrust collar and the friction carry
    /// them). See the module doc.
    pub fn loads(&self, force_n: [f64; 3], moment_nm: [f64; 3], z3: [f64; 3]) -> JournalLoads {
        let f = across(force_n, z3);
        let g = cross(across(moment_nm, z3), z3);
        let l = self.length_m;
        let m_a = sub(g, scale(f, self.position_m));
        let inner = sub(scale(f, 0.5), scale(m_a, 1.0 / l));
        let outer = add(scale(f, 0.5), scale(m_a, 1.0 / l));
        let contact_n = match self.pressure {
            PressureModel::Edge => norm(inner) + norm(outer),
            PressureModel::Linear => {
                linear_contact_n(scale(f, 1.0 / l), scale(m_a, 12.0 / (l * l * l)), 0.5 * l)
            }
        };
        JournalLoads {
            inner_n: inner,
            outer_n: outer,
            contact_n,
        }
    }

    /// Contact load for a pure moment of magnitude `moment_nm` across the axis [N]:
    /// 2|M|/L_b (edge) or 3|M|/L_b (linear).
    pub fn contact_for_moment_n(&self, moment_nm: f64) -> f64 {
        let k = match self.pressure {
            PressureModel::Edge => 2.0,
            PressureModel::Linear => 3.0,
        };
        k * moment_nm.abs() / self.length_m
    }

    /// Friction torque Γ_B = μ·r_b·N·tanh(ω_h/ω_ε) [N·m] for contact load `contact_n`.
    pub fn friction_nm(
        &self,
        contact_n: f64,
        omega_h_rad_per_s: f64,
        velocity_scale_rad_per_s: f64,
    ) -> f64 {
        crate::drive::friction_torque_nm(
            omega_h_rad_per_s,
            self.friction_coefficient * self.bore_radius_m * contact_n,
            0.0,
            0.0,
            velocity_scale_rad_per_s,
        )
    }
}

/// The quasi-static joint reaction on the propeller across z3, in the fork frame (x2, y2)
/// [N·m], for the reduced model (the fork follows its profile exactly):
///
///   M = (I_z3·ω_h·α̇ − c, I_x3·α̈ − T_α),
///
/// dH/dt of the propeller in the fork frame (docs/models.md, finding (a)) minus the field's
/// transverse torque: c = (T_m + T_h·cos α)/sin α along x2 (the field's torque on motor and
/// propeller has no component along z0 other than the motor's reaction; 0 at α = 0) and T_α
/// about y2.
pub fn quasi_static_moment_nm(
    torques: &crate::CouplingTorques,
    alpha: &crate::scenario::AlphaState,
    omega_h_rad_per_s: f64,
    propeller: &crate::drive::PropellerParams,
) -> [f64; 3] {
    let (s, c) = alpha.alpha_rad.sin_cos();
    let transverse = if s.abs() < 1e-9 {
        0.0
    } else {
        (torques.motor_nm + torques.propeller_nm * c) / s
    };
    [
        propeller.inertia_z_kg_m2 * omega_h_rad_per_s * alpha.rate_rad_per_s - transverse,
        propeller.inertia_x_kg_m2 * alpha.accel_rad_per_s2 - torques.fork_nm,
        0.0,
    ]
}

/// ∫|a + b·u| du over u ∈ [−h, h] for transverse vectors a, b [N]: the norm is
/// √(A u² + B u + C), A = |b|², B = 2a·b, C = |a|²; with u = v − B/(2A) and k² = C/A − (B/2A)²
/// ≥ 0 the antiderivative is √A·½[v√(v² + k²) + k²·asinh(v/k)].
fn linear_contact_n(a: [f64; 3], b: [f64; 3], h: f64) -> f64 {
    let aa = dot(b, b);
    let cc = dot(a, a);
    if aa <= 1e-300 || aa * h * h <= 1e-24 * cc {
        return 2.0 * h * cc.sqrt();
    }
    let shift = dot(a, b) / aa;
    let k2 = (cc / aa - shift * shift).max(0.0);
    let k = k2.sqrt();
    let prim = |v: f64| {
        let asinh = if k > 0.0 { (v / k).asinh() } else { 0.0 };
        0.5 * (v * (v * v + k2).sqrt() + k2 * asinh)
    };
    aa.sqrt() * (prim(h + shift) - prim(-h + shift))
}

fn across(v: [f64; 3], z: [f64; 3]) -> [f64; 3] {
    sub(v, scale(z, dot(v, z)))
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn scale(a: [f64; 3], k: f64) -> [f64; 3] {
    [a[0] * k, a[1] * k, a[2] * k]
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn journal(pressure: PressureModel) -> JournalParams {
        JournalParams {
            bore_radius_m: 3e-3,
            length_m: 0.012,
            position_m: 0.027,
            friction_coefficient: 0.3,
            pressure,
        }
    }

    #[test]
    fn edge_loads_balance_force_and_moment() {
        let j = journal(PressureModel::Edge);
        let z3 = [0.5f64.sin(), 0.0, 0.5f64.cos()];
        let (f, m) = ([0.3, -1.2, 0.7], [0.02, 0.05, -0.4]);
        let l = j.loads(f, m, z3);
        let (s1, s2) = j.ends_m();
        let sum = add(l.inner_n, l.outer_n);
        let mom = add(
            cross(scale(z3, s1), l.inner_n),
            cross(scale(z3, s2), l.outer_n),
        );
        let (f_t, m_t) = (across(f, z3), across(m, z3));
        for i in 0..3 {
            assert!((sum[i] - f_t[i]).abs() < 1e-12, "{sum:?} {f_t:?}");
            assert!((mom[i] - m_t[i]).abs() < 1e-12, "{mom:?} {m_t:?}");
        }
        assert!(dot(l.inner_n, z3).abs() < 1e-15 && dot(l.outer_n, z3).abs() < 1e-15);
    }

    #[test]
    fn pure_moment_gives_two_and_three_moments_over_the_length() {
        let z3 = [0.0, 0.0, 1.0];
        for (p, k) in [(PressureModel::Edge, 2.0), (PressureModel::Linear, 3.0)] {
            let j = journal(p);
            let l = j.loads([0.0; 3], [0.0, 0.1, 0.0], z3);
            assert!((l.contact_n - k * 0.1 / 0.012).abs() < 1e-9, "{p:?} {l:?}");
            assert!((j.contact_for_moment_n(0.1) - l.contact_n).abs() < 1e-9);
            // friction μ·r·N at speed, odd in ω
            let t = j.friction_nm(l.contact_n, 100.0, 0.05);
            assert!((t - 0.3 * 3e-3 * k * 0.1 / 0.012).abs() < 1e-12);
            assert_eq!(j.friction_nm(l.contact_n, -100.0, 0.05), -t);
        }
    }

    #[test]
    fn linear_pressure_matches_quadrature_and_a_pure_force() {
        let j = journal(PressureModel::Linear);
        let z3 = [0.0, 0.0, 1.0];
        // a pure force through the sleeve's centre: uniform pressure, contact |F|
        let f = [1.0, 2.0, 0.0];
        let m = cross(z3, scale(f, j.position_m)); // moment of F applied at s_A
        let l = j.loads(f, m, z3);
        assert!((l.contact_n - 5f64.sqrt()).abs() < 1e-12, "{l:?}");
        // a general case against a 20 000-point midpoint rule
        let (a, b, h) = ([0.4, -0.3, 0.0], [30.0, 55.0, 0.0], 0.006);
        let n = 20_000;
        let quad: f64 = (0..n)
            .map(|i| {
                let u = -h + (i as f64 + 0.5) * 2.0 * h / n as f64;
                norm(add(a, scale(b, u))) * 2.0 * h / n as f64
            })
            .sum();
        let exact = linear_contact_n(a, b, h);
        assert!((exact - quad).abs() < 1e-7 * quad, "{exact} {quad}");
        // collinear a, b with a sign change inside the sleeve (k = 0)
        let exact = linear_contact_n([1.0, 0.0, 0.0], [400.0, 0.0, 0.0], h);
        let lin = |u: f64| (1.0 + 400.0 * u).abs();
        let quad: f64 = (0..n)
            .map(|i| lin(-h + (i as f64 + 0.5) * 2.0 * h / n as f64) * 2.0 * h / n as f64)
            .sum();
        assert!((exact - quad).abs() < 1e-7 * quad, "{exact} {quad}");
    }

    #[test]
    fn quasi_static_moment_has_the_paper_projection_transverse_part() {
        use crate::drive::{Friction, PropellerParams};
        use crate::scenario::AlphaState;
        let p = PropellerParams {
            inertia_z_kg_m2: 2e-5,
            inertia_x_kg_m2: 1.6e-5,
            friction: Friction {
                dry_nm: 0.0,
                viscous_nm_s_per_rad: 0.0,
                quadratic_nm_s2_per_rad2: 0.0,
                velocity_scale_rad_per_s: 0.05,
            },
        };
        // paper projection T_h = −T_m cos α: c = T_m sin α; no fork motion
        let (tm, a) = (-0.04, 0.5f64);
        let t = crate::CouplingTorques {
            motor_nm: tm,
            propeller_nm: -tm * a.cos(),
            fork_nm: -0.02,
            rotor_force_n: [0.0; 3],
        };
        let still = AlphaState {
            alpha_rad: a,
            ..Default::default()
        };
        let m = quasi_static_moment_nm(&t, &still, 90.0, &p);
        assert!((m[0] + tm * a.sin()).abs() < 1e-15);
        assert!((m[1] - 0.02).abs() < 1e-15);
        // α = 0 while the fork turns: only the gyroscopic moment I_z3·ω_h·α̇ about x2
        let t0 = crate::CouplingTorques {
            propeller_nm: -tm,
            fork_nm: 0.0,
            ..t
        };
        let turning = AlphaState {
            alpha_rad: 0.0,
            rate_rad_per_s: 5.0,
            accel_rad_per_s2: 0.0,
        };
        let m = quasi_static_moment_nm(&t0, &turning, 90.0, &p);
        assert!((m[0] - 2e-5 * 90.0 * 5.0).abs() < 1e-15 && m[1] == 0.0);
    }
}
