//! The paper's FEM-fit coupling law, eq. 15, with a restoring sign.
//!
//! Eq. 15: Γ_C0 = A·cos(α)^0.5·[sin 4θ− + sin 4θ+], A = 0.115 N·m,
//! θ− = θm − arctan(tan θh cos α), θ+ = θm + π/2 − arctan(tan(θh + π/2) cos α).
//!
//! **Sign.** Taken literally with eq. 12–14 the law is anti-restoring at θ = 0 (its stable
//! equilibrium is at θ = π/4). We keep the magnitude and flip the sign: the torque on the motor
//! is T_m = −Γ_C0, so the limbs' stable position is aligned with their poles (θ = 0, as the paper's
//! §III-A describes) and twist 0 is the no-load equilibrium. |T_m| equals eq. 15 at every state.
//!
//! **Generalisation to N poles** (an extrapolation; the fit was made for N = 4):
//! Γ = A·cos(α)^e·Σ_{k<N/2} sin(N·θ_k), θ_k = θm + kp − arctan(tan(θh + kp)·cos α), p = 2π/N.
//! The limbs k and k + N/2 are opposite and give identical terms, so eq. 15 sums N/2 of them.
//!
//! **Propeller torque**: [`Projection::Paper`] gives eq. 13 (T_h = Γ·cos α);
//! [`Projection::Energy`] gives T_h = −∂U/∂θh = A·cos(α)^e·Σ sin(Nθ_k)·ψ'(θh + kp) with
//! U = −(A·cos(α)^e/N)·Σ cos(Nθ_k) and ψ' = dθhp/dθh.
//!
//! **Fork torque** (the fit's own, not the paper's: eq. 15 was fitted to motor torques only):
//! T_α = −∂U/∂α = −(A/N)·[e·cos(α)^(e−1)·sin α·Σ cos Nθ_k + N·cos(α)^e·Σ sin Nθ_k·∂θ_k/∂α],
//! ∂θ_k/∂α = sin ψ_k cos ψ_k sin α / (cos²ψ_k + sin²ψ_k cos²α), ψ_k = θh + kp. The fit's energy
//! has no α-dependent term at alignment, so this underestimates the real pull toward α = 0
//! (about −0.015 N·m at α = 30° against −0.10 to −0.15 N·m in a 3-D FEM; docs/models.md).

use crate::coupling::{AngleState, CouplingLaw, CouplingTorques, Projection};
use crate::magnetic_angle::limb_magnetic_angle;
use crate::names::Named;
use crate::trig::sin_cos;
use std::f64::consts::PI;

/// Eq. 15 as a [`CouplingLaw`].
#[derive(Debug, Clone, PartialEq)]
pub struct FemFit {
    /// Amplitude A of each term [N·m] (paper: 0.115; peak at α = 0 is A·N/2 = 0.23).
    pub amplitude_nm: f64,
    /// Exponent e of cos α (paper: 0.5).
    pub alpha_exponent: f64,
    /// Number of poles N (paper: 4).
    pub pole_count: u32,
    /// How the propeller torque is obtained.
    pub projection: Projection,
}

impl Default for FemFit {
    /// The paper's law: A = 0.115 N·m, e = 0.5, N = 4, paper projection.
    fn default() -> Self {
        Self {
            amplitude_nm: 0.115,
            alpha_exponent: 0.5,
            pole_count: 4,
            projection: Projection::Paper,
        }
    }
}

impl FemFit {
    /// Eq. 15 exactly as printed: Γ_C0 (the anti-restoring sign of the paper).
    pub fn paper_gamma_c0_nm(&self, s: &AngleState) -> f64 {
        let sums = self.sums(s, s.alpha_rad.cos(), 0.0, false);
        self.scale(s.alpha_rad) * sums.plain
    }

    /// Peak torque at α = 0: A·N/2 [N·m] (0.23 N·m for the paper).
    pub fn peak_torque_nm(&self) -> f64 {
        self.amplitude_nm * self.pole_count as f64 / 2.0
    }

    /// Stiffness at α = 0 and twist 0: dT/dδ = A·N²/2 [N·m/rad] (0.92 N·m/rad for the paper).
    pub fn stiffness_at_alignment_nm_per_rad(&self) -> f64 {
        self.amplitude_nm * (self.pole_count as f64).powi(2) / 2.0
    }

    fn scale(&self, alpha_rad: f64) -> f64 {
        self.scale_from_cos(alpha_rad.cos())
    }

    /// A·|cos α|^e from cos α (the paper's e = 0.5 through `sqrt`, the hot path of the
    /// dynamic models).
    fn scale_from_cos(&self, cos_alpha: f64) -> f64 {
        let c = cos_alpha.abs();
        let f = if self.alpha_exponent == 0.5 {
            c.sqrt()
        } else {
            c.powf(self.alpha_exponent)
        };
        self.amplitude_nm * f
    }

    /// The per-limb sums of one state over the N/2 distinct limbs, in one pass: Σ sin Nθ_k,
    /// Σ sin Nθ_k·ψ'_k (energy projection only), Σ cos Nθ_k and Σ sin Nθ_k·∂θ_k/∂α (fork
    /// torque, module doc), with θ_k = θm + kp − arctan(tan(θh + kp)·cos α) as in
    /// [`limb_magnetic_angle`].
    ///
    /// Evaluated on unit complex numbers, without atan2 and without the sine of Nθ_k:
    /// e^{iθ_k} = e^{i(θm + kp)}·(cos ψ_k − i·sin ψ_k·cos α)/√D_k with ψ_k = θh + kp and
    /// D_k = cos²ψ_k + cos²α·sin²ψ_k (the projected limb angle arctan(tan ψ_k·cos α) is the
    /// argument of cos ψ_k + i·sin ψ_k·cos α), and e^{iNθ_k} = (e^{iθ_k})^N by repeated
    /// squaring. Three sin/cos per state (θm, θh, one per limb past the first) instead of three
    /// transcendental calls per limb; and Nθ_k, a large angle after 20 s of rotation, is never
    /// rounded before its sine is taken. The sin/cos are [`crate::trig::sin_cos`] (≤ 1 ulp, a
    /// third of the C library's instructions).
    fn sums(&self, s: &AngleState, cos_alpha: f64, sin_alpha: f64, fork: bool) -> LimbSums {
        let pitch = 2.0 * PI / self.pole_count as f64;
        let energy = self.projection == Projection::Energy;
        let mut out = LimbSums::default();
        let c2 = cos_alpha * cos_alpha;
        let (sm0, cm0) = sin_cos(s.theta_m_rad);
        let (sh0, ch0) = sin_cos(s.theta_h_rad);
        for k in 0..self.pole_count / 2 {
            // sin/cos of θm + kp and ψ_k = θh + kp by the angle-sum formulas
            let (sm, cm, sh, ch) = if k == 0 {
                (sm0, cm0, sh0, ch0)
            } else {
                // a quarter turn (N = 4, k = 1) exactly; other limb offsets by sin_cos
                let (sp, cp) = if 4 * k == self.pole_count {
                    (1.0, 0.0)
                } else {
                    sin_cos(k as f64 * pitch)
                };
                (
                    sm0 * cp + cm0 * sp,
                    cm0 * cp - sm0 * sp,
                    sh0 * cp + ch0 * sp,
                    ch0 * cp - sh0 * sp,
                )
            };
            let denominator = ch * ch + c2 * sh * sh;
            let r = denominator.sqrt();
            let (wr, wi) = if r > 0.0 {
                let inv = 1.0 / r;
                (ch * inv, sh * cos_alpha * inv)
            } else {
                (1.0, 0.0)
            };
            // e^{iθ_k} = e^{i(θm + kp)}·conj(w), then its N-th power
            let (cn, sn) = complex_powi(cm * wr + sm * wi, sm * wr - cm * wi, self.pole_count);
            out.plain += sn;
            if fork {
                out.cos += cn;
                out.sin_dtheta_dalpha += sn * sh * ch * sin_alpha / denominator;
            }
            if energy {
                out.weighted += sn * cos_alpha / denominator;
            }
        }
        out
    }
}

/// (re + i·im)^n by repeated squaring: (Re, Im) of the power.
fn complex_powi(re: f64, im: f64, n: u32) -> (f64, f64) {
    if n == 4 {
        // the paper's N: two squarings (bitwise what the loop below gives)
        let (r2, i2) = (re * re - im * im, 2.0 * re * im);
        return (r2 * r2 - i2 * i2, 2.0 * r2 * i2);
    }
    let (mut br, mut bi) = (re, im);
    let (mut rr, mut ri) = (1.0, 0.0);
    let mut n = n;
    while n > 0 {
        if n & 1 == 1 {
            (rr, ri) = (rr * br - ri * bi, rr * bi + ri * br);
        }
        n >>= 1;
        if n > 0 {
            (br, bi) = (br * br - bi * bi, 2.0 * br * bi);
        }
    }
    (rr, ri)
}

/// Sums of [`FemFit::sums`].
#[derive(Debug, Clone, Copy, Default)]
struct LimbSums {
    plain: f64,
    weighted: f64,
    cos: f64,
    sin_dtheta_dalpha: f64,
}

impl CouplingLaw for FemFit {
    fn name(&self) -> &str {
        crate::CouplingKind::FemFit.name()
    }

    fn pole_count(&self) -> u32 {
        self.pole_count
    }

    fn torques(&self, s: &AngleState) -> CouplingTorques {
        let (sa, ca) = sin_cos(s.alpha_rad);
        let a = self.scale_from_cos(ca);
        let sums = self.sums(s, ca, sa, true);
        let gamma = a * sums.plain;
        let propeller_nm = match self.projection {
            Projection::Paper => gamma * ca,
            Projection::Energy => a * sums.weighted,
        };
        // T_α = −(A/N)·[e·|cos α|^(e−1)·sin α·sgn(cos α)·Σ cos Nθ_k + N·|cos α|^e·Σ sin Nθ_k·∂θ_k/∂α]
        // with A·|cos α|^e = a, so |cos α|^(e−1) = (a/A)/|cos α|
        let n = self.pole_count as f64;
        let c = ca.abs().max(1e-300);
        let fork_nm = -(a / n)
            * (self.alpha_exponent * sa * ca.signum() / c * sums.cos + n * sums.sin_dtheta_dalpha);
        CouplingTorques {
            motor_nm: -gamma,
            propeller_nm,
            fork_nm,
            rotor_force_n: [0.0; 3],
        }
    }

    /// [T_m, T_h] without the fork sums (the same operations as [`FemFit::torques`], so the
    /// same bits).
    fn drive_torques_nm(&self, s: &AngleState) -> [f64; 2] {
        let ca = crate::trig::cos(s.alpha_rad);
        let a = self.scale_from_cos(ca);
        let sums = self.sums(s, ca, 0.0, false);
        let gamma = a * sums.plain;
        let propeller_nm = match self.projection {
            Projection::Paper => gamma * ca,
            Projection::Energy => a * sums.weighted,
        };
        [-gamma, propeller_nm]
    }

    fn energy_consistent(&self) -> bool {
        self.projection == Projection::Energy
    }

    fn energy_j(&self, s: &AngleState) -> f64 {
        let n = self.pole_count as f64;
        let pitch = 2.0 * PI / n;
        let sum: f64 = (0..self.pole_count / 2)
            .map(|k| {
                let phi = k as f64 * pitch;
                (n * limb_magnetic_angle(s.theta_m_rad, s.theta_h_rad, s.alpha_rad, phi)).cos()
            })
            .sum();
        -self.scale(s.alpha_rad) / n * sum
    }
}

#[cfg(test)]
mod tests {
    //! Eq. 15 magnitude, restoring sign, periodicity, and T = −∇U for the energy projection.
    use super::*;
    use crate::units::deg_to_rad;

    fn literal_eq15(tm: f64, th: f64, a: f64) -> f64 {
        let tminus = tm - (th.tan() * a.cos()).atan();
        let tplus = tm + PI / 2.0 - ((th + PI / 2.0).tan() * a.cos()).atan();
        0.115 * a.cos().powf(0.5) * ((4.0 * tminus).sin() + (4.0 * tplus).sin())
    }

    #[test]
    fn drive_torques_are_the_bits_of_torques_and_the_n4_power_the_loops() {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for (n, projection) in [
            (4, Projection::Paper),
            (4, Projection::Energy),
            (6, Projection::Paper),
            (8, Projection::Energy),
        ] {
            let law = FemFit {
                pole_count: n,
                projection,
                ..FemFit::default()
            };
            for _ in 0..2000 {
                let s = AngleState {
                    theta_m_rad: 4000.0 * next() - 2000.0,
                    theta_h_rad: 4000.0 * next() - 2000.0,
                    alpha_rad: 1.4 * next() - 0.7,
                };
                let t = law.torques(&s);
                let [m, p] = law.drive_torques_nm(&s);
                assert_eq!(m.to_bits(), t.motor_nm.to_bits());
                assert_eq!(p.to_bits(), t.propeller_nm.to_bits());
            }
        }
        for _ in 0..10_000 {
            let (re, im) = (2.0 * next() - 1.0, 2.0 * next() - 1.0);
            // the general repeated squaring, as for any other N
            let (mut br, mut bi, mut rr, mut ri, mut k) = (re, im, 1.0f64, 0.0f64, 4u32);
            while k > 0 {
                if k & 1 == 1 {
                    (rr, ri) = (rr * br - ri * bi, rr * bi + ri * br);
                }
                k >>= 1;
                if k > 0 {
                    (br, bi) = (br * br - bi * bi, 2.0 * br * bi);
                }
            }
            let (a, b) = complex_powi(re, im, 4);
            assert_eq!((a.to_bits(), b.to_bits()), (rr.to_bits(), ri.to_bits()));
        }
    }

    #[test]
    fn magnitude_is_eq15_everywhere() {
        let law = FemFit::default();
        for i in 0..200 {
            let tm = -3.0 + 0.031 * i as f64;
            let th = 1.7 - 0.047 * i as f64;
            for a in [0.0, deg_to_rad(15.0), deg_to_rad(30.0)] {
                let t = law.torques(&AngleState {
                    theta_m_rad: tm,
                    theta_h_rad: th,
                    alpha_rad: a,
                });
                assert!((t.motor_nm.abs() - literal_eq15(tm, th, a).abs()).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn restoring_with_peak_023_and_stiffness_092() {
        let law = FemFit::default();
        let s = AngleState::from_twist(deg_to_rad(1.0), 0.3, 0.0);
        let t = law.torques(&s);
        assert!(t.propeller_nm > 0.0 && t.motor_nm < 0.0);
        let peak = law
            .torques(&AngleState::from_twist(PI / 8.0, 0.0, 0.0))
            .propeller_nm;
        assert!((peak - 0.23).abs() < 1e-12);
        let k0 = law.stiffness_nm_per_rad(&AngleState::default());
        assert!((k0 - 0.92).abs() < 1e-6, "{k0}");
        // slope of the fit at 1.2° (the paper's "around 1.2°": 0.917, not 0.987)
        let k12 = law.stiffness_nm_per_rad(&AngleState::from_twist(deg_to_rad(1.2), 0.0, 0.0));
        assert!((k12 - 0.917).abs() < 1e-3, "{k12}");
    }

    #[test]
    fn energy_projection_is_minus_gradient_of_energy() {
        let law = FemFit {
            projection: Projection::Energy,
            ..FemFit::default()
        };
        let h = 1e-6;
        for i in 0..50 {
            let s = AngleState {
                theta_m_rad: 0.1 * i as f64,
                theta_h_rad: 0.13 * i as f64 - 2.0,
                alpha_rad: 0.5,
            };
            let t = law.torques(&s);
            let dm = (law.energy_j(&AngleState {
                theta_m_rad: s.theta_m_rad + h,
                ..s
            }) - law.energy_j(&AngleState {
                theta_m_rad: s.theta_m_rad - h,
                ..s
            })) / (2.0 * h);
            let dh = (law.energy_j(&AngleState {
                theta_h_rad: s.theta_h_rad + h,
                ..s
            }) - law.energy_j(&AngleState {
                theta_h_rad: s.theta_h_rad - h,
                ..s
            })) / (2.0 * h);
            assert!((t.motor_nm + dm).abs() < 1e-8 && (t.propeller_nm + dh).abs() < 1e-8);
        }
    }

    #[test]
    fn fork_torque_is_minus_alpha_derivative_of_energy_zero_at_alpha_0_and_odd() {
        for projection in [Projection::Paper, Projection::Energy] {
            let law = FemFit {
                projection,
                ..FemFit::default()
            };
            let h = 1e-6;
            for i in 0..60 {
                let s = AngleState {
                    theta_m_rad: 0.11 * i as f64 - 3.0,
                    theta_h_rad: 0.07 * i as f64 - 1.0,
                    alpha_rad: 0.6 - 0.02 * i as f64,
                };
                let du = (law.energy_j(&AngleState {
                    alpha_rad: s.alpha_rad + h,
                    ..s
                }) - law.energy_j(&AngleState {
                    alpha_rad: s.alpha_rad - h,
                    ..s
                })) / (2.0 * h);
                let t = law.torques(&s);
                assert!((t.fork_nm + du).abs() < 1e-8, "{} vs {}", t.fork_nm, -du);
                let mirrored = law.torques(&AngleState {
                    alpha_rad: -s.alpha_rad,
                    ..s
                });
                assert!((mirrored.fork_nm + t.fork_nm).abs() < 1e-12);
            }
            let zero = law.torques(&AngleState::from_twist(0.2, 0.7, 0.0));
            assert_eq!(zero.fork_nm, 0.0);
        }
        // pulls back toward alpha = 0 at alignment: -A e sin(a) / (2 cos(a)^(1-e)) for N = 4
        let law = FemFit::default();
        let a = deg_to_rad(30.0);
        let t = law.torques(&AngleState::from_twist(0.0, 0.0, a));
        let closed = -0.115 * 0.5 * a.sin() / (2.0 * a.cos().sqrt());
        assert!(
            (t.fork_nm - closed).abs() < 1e-12,
            "{} vs {closed}",
            t.fork_nm
        );
    }

    #[test]
    fn periodic_in_twist_and_alpha_zero_independent_of_theta_h() {
        let law = FemFit::default();
        for i in 0..40 {
            let d = 0.05 * i as f64;
            let a = law.torques(&AngleState::from_twist(d, 0.0, 0.0));
            let b = law.torques(&AngleState::from_twist(d + PI / 2.0, 1.234, 0.0));
            assert!((a.propeller_nm - b.propeller_nm).abs() < 1e-12);
        }
    }

    /// The complex-number evaluation of the limb sums equals the definition with atan2 and
    /// sin(Nθ_k) (module doc), for N = 2…12 poles, both projections, |α| up to 60° and shaft
    /// angles up to ±3000 rad (a long run): the direct form loses ~N·ulp(θ) ≈ 1e-11 there.
    #[test]
    fn limb_sums_equal_the_atan2_definition_at_any_angle() {
        let mut x = 0x2545_F491_4F6C_DD1Du64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        for n in [2u32, 4, 6, 8, 12] {
            for projection in [Projection::Paper, Projection::Energy] {
                let law = FemFit {
                    pole_count: n,
                    projection,
                    ..FemFit::default()
                };
                for _ in 0..500 {
                    let tm = (next() - 0.5) * 6000.0;
                    let s = AngleState {
                        theta_m_rad: tm,
                        theta_h_rad: tm - (next() - 0.5) * 2.0,
                        alpha_rad: (next() - 0.5) * deg_to_rad(120.0),
                    };
                    let (sa, ca) = s.alpha_rad.sin_cos();
                    let got = law.sums(&s, ca, sa, true);
                    let pitch = 2.0 * PI / n as f64;
                    let (mut plain, mut cos, mut fork, mut weighted) = (0.0, 0.0, 0.0, 0.0);
                    for k in 0..n / 2 {
                        let phi = k as f64 * pitch;
                        let th =
                            limb_magnetic_angle(s.theta_m_rad, s.theta_h_rad, s.alpha_rad, phi);
                        let (sh, ch) = (s.theta_h_rad + phi).sin_cos();
                        let den = ch * ch + ca * ca * sh * sh;
                        plain += (n as f64 * th).sin();
                        cos += (n as f64 * th).cos();
                        fork += (n as f64 * th).sin() * sh * ch * sa / den;
                        weighted += (n as f64 * th).sin() * ca / den;
                    }
                    let tol = 1e-10 * n as f64;
                    assert!(
                        (got.plain - plain).abs() < tol,
                        "N {n} {s:?}: {} vs {plain}",
                        got.plain
                    );
                    assert!((got.cos - cos).abs() < tol, "N {n} {s:?}");
                    assert!(
                        (got.sin_dtheta_dalpha - fork).abs() < 10.0 * tol,
                        "N {n} {s:?}"
                    );
                    if projection == Projection::Energy {
                        assert!((got.weighted - weighted).abs() < 10.0 * tol, "N {n} {s:?}");
                    }
                }
            }
        }
    }
}
