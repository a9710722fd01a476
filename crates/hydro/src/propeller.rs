//! [`OpenWaterPropeller`]: an open-water law at a diameter and water density, as the
//! [`PropellerLoad`] the dynamic models take.
//!
//! With n = ω_h/2π [r/s] and D the diameter:
//! - Q = K_Q(J)·ρ·n·|n|·D⁵ (opposing ω_h), T = K_T(J)·ρ·n·|n|·D⁴ (along +z3), the open-water
//!   definitions K_T = T/(ρn²D⁴), K_Q = Q/(ρn²D⁵);
//! - J = V_a/(ñ·D) with the regularised speed ñ = √(n² + n_ε²), clamped to [0, J_max].
//!
//! **Regularisation (n → 0).** n·|n| makes Q and T continuous and once differentiable in n
//! through 0 and odd in n. ñ ≥ n_ε keeps J finite at rest; the clamp at J_max (the advance
//! ratio of zero thrust for the B-series, the table's last J) keeps the regression inside the
//! first quadrant, where it was fitted: as n → 0 at V_a > 0 the coefficients freeze at J_max
//! while n·|n| → 0, so the load vanishes smoothly instead of diverging like V_a²·K(J)/J².
//! At V_a = 0, J ≡ 0 and Q = K_Q(0)·ρ·n·|n|·D⁵ exactly.
//!
//! **Reversed rotation** (n < 0) is the first-quadrant curve mirrored and scaled: at the same J
//! both load signs reverse and K_T, K_Q are multiplied by the backing ratios r_T = K_T,rev/K_T
//! and r_Q = K_Q,rev/K_Q (`[propeller.hydro] reverse_thrust_ratio`, `reverse_torque_ratio`;
//! default 1, the plain mirror). A B-series propeller backing at J = 0 gives about 60–80 % of its
//! forward K_T (docs/models.md, "Thrust reversal"). With the thruster held still (V_a = 0) a
//! reversal stays at J = 0, so these two ratios are the whole four-quadrant law it needs; at
//! V_a > 0 the backing quadrant's J-dependence is not modelled.

use crate::bseries::BSeries;
use crate::table::OpenWaterTable;
use crate::Error;
use rmct_core::design::HydroDesign;
use rmct_core::{HydroLoad, PropellerLoad};
use std::f64::consts::PI;

/// Speed scale n_ε of the regularisation [r/s] (0.01 r/s = 0.6 r/min).
pub const SPEED_SCALE_REV_PER_S: f64 = 0.01;

/// The open-water curves.
#[derive(Debug, Clone, PartialEq)]
pub enum OpenWaterCurves {
    /// The B-series regression, with the Reynolds correction when `viscosity_m2_per_s` is set.
    BSeries {
        /// Geometry.
        series: BSeries,
        /// Kinematic viscosity for R_n [m²/s]; `None`: no Reynolds correction (R_n = 2·10⁶).
        viscosity_m2_per_s: Option<f64>,
    },
    /// A tabulated law.
    Table(OpenWaterTable),
}

/// An open-water propeller of diameter D in water of density ρ.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenWaterPropeller {
    /// The K_T(J), K_Q(J) law.
    pub curves: OpenWaterCurves,
    /// Diameter D [m].
    pub diameter_m: f64,
    /// Water density ρ [kg/m³].
    pub water_density_kg_m3: f64,
    /// Advance speed of the operating point V_a = V·(1 − w) [m/s].
    pub advance_speed_m_per_s: f64,
    /// Backing ratio r_T = K_T,rev/K_T for n < 0 [-] (1: the mirror).
    pub reverse_thrust_ratio: f64,
    /// Backing ratio r_Q = K_Q,rev/K_Q for n < 0 [-] (1: the mirror).
    pub reverse_torque_ratio: f64,
    j_max: f64,
}

impl OpenWaterPropeller {
    /// A propeller from its curves and operating values (finite, D > 0, ρ > 0 expected: the
    /// design file checks them).
    pub fn new(
        curves: OpenWaterCurves,
        diameter_m: f64,
        water_density_kg_m3: f64,
        advance_speed_m_per_s: f64,
    ) -> Self {
        let j_max = match &curves {
            OpenWaterCurves::BSeries { series, .. } => series.zero_thrust_j().unwrap_or(1.5),
            OpenWaterCurves::Table(t) => t.j_max(),
        };
        Self {
            curves,
            diameter_m,
            water_density_kg_m3,
            advance_speed_m_per_s,
            reverse_thrust_ratio: 1.0,
            reverse_torque_ratio: 1.0,
            j_max,
        }
    }

    /// The propeller of a design's `[propeller.hydro]` section (validated). A section naming a
    /// `table` needs its data in `table` (parsed at the edge); otherwise `table` is ignored.
    pub fn from_design(h: &HydroDesign, table: Option<OpenWaterTable>) -> Result<Self, Error> {
        h.validate()?;
        let curves = match (&h.table, table) {
            (Some(_), Some(t)) => OpenWaterCurves::Table(t),
            (Some(name), None) => {
                return Err(Error::TableNotLoaded {
                    table: name.clone(),
                })
            }
            (None, _) => OpenWaterCurves::BSeries {
                series: BSeries::new(
                    h.blade_count.expect("validated"),
                    h.pitch_ratio.as_ref().expect("validated").value,
                    h.area_ratio.as_ref().expect("validated").value,
                ),
                viscosity_m2_per_s: h
                    .reynolds_correction
                    .then_some(h.kinematic_viscosity_m2_per_s.value),
            },
        };
        let (reverse_thrust_ratio, reverse_torque_ratio) = h.reverse_ratios();
        Ok(Self {
            reverse_thrust_ratio,
            reverse_torque_ratio,
            ..Self::new(
                curves,
                h.diameter_m(),
                h.water_density_kg_m3.value,
                h.advance_speed_at_propeller_m_per_s(),
            )
        })
    }

    /// The clamp J_max of the regularisation.
    pub fn j_max(&self) -> f64 {
        self.j_max
    }

    /// Advance ratio used at speed n [r/s] and advance speed V_a: V_a/(√(n² + n_ε²)·D),
    /// clamped to [0, J_max].
    pub fn advance_ratio(&self, n_rev_per_s: f64, advance_speed_m_per_s: f64) -> f64 {
        let n_reg = n_rev_per_s.hypot(SPEED_SCALE_REV_PER_S);
        (advance_speed_m_per_s / (n_reg * self.diameter_m)).clamp(0.0, self.j_max)
    }

    /// (K_T, K_Q) at J, for a propeller turning at n [r/s] (n enters only the Reynolds number).
    pub fn coefficients(&self, j: f64, n_rev_per_s: f64, advance_speed_m_per_s: f64) -> (f64, f64) {
        match &self.curves {
            OpenWaterCurves::BSeries {
                series,
                viscosity_m2_per_s,
            } => {
                let (mut kt, mut kq) = (series.kt(j), series.kq(j));
                if let Some(nu) = viscosity_m2_per_s {
                    let d = self.diameter_m;
                    let u = advance_speed_m_per_s.hypot(0.75 * PI * n_rev_per_s * d);
                    let rn = series.chord_075_m(d) * u / nu;
                    let (dkt, dkq) = series.reynolds_correction(j, rn);
                    kt += dkt;
                    kq += dkq;
                }
                (kt, kq)
            }
            OpenWaterCurves::Table(t) => t.coefficients(j),
        }
    }
}

impl PropellerLoad for OpenWaterPropeller {
    fn name(&self) -> &str {
        match self.curves {
            OpenWaterCurves::BSeries { .. } => "b-series",
            OpenWaterCurves::Table(_) => "table",
        }
    }

    /// Q = K_Q(J)·ρ·n·|n|·D⁵, T = K_T(J)·ρ·n·|n|·D⁴, K scaled by the backing ratios for n < 0
    /// (module doc).
    fn load(&self, omega_h_rad_per_s: f64, advance_speed_m_per_s: f64) -> HydroLoad {
        let n = omega_h_rad_per_s / (2.0 * PI);
        let j = self.advance_ratio(n, advance_speed_m_per_s);
        let (mut kt, mut kq) = self.coefficients(j, n, advance_speed_m_per_s);
        if n < 0.0 {
            kt *= self.reverse_thrust_ratio;
            kq *= self.reverse_torque_ratio;
        }
        let rho_n2_d4 = self.water_density_kg_m3 * n * n.abs() * self.diameter_m.powi(4);
        HydroLoad {
            torque_nm: kq * rho_n2_d4 * self.diameter_m,
            thrust_n: kt * rho_n2_d4,
        }
    }

    fn advance_speed_m_per_s(&self) -> f64 {
        self.advance_speed_m_per_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Backing at V_a = 0: the loads reverse sign and scale by r_T, r_Q; forward is unchanged;
    /// with r = 1 the load is odd in ω.
    #[test]
    fn backing_ratios_scale_the_reversed_loads_only() {
        let mirror = b4_70(0.06, 0.0);
        let backing = OpenWaterPropeller {
            reverse_thrust_ratio: 0.7,
            reverse_torque_ratio: 0.8,
            ..b4_70(0.06, 0.0)
        };
        let w = 90.0;
        let (f, r) = (mirror.load(w, 0.0), mirror.load(-w, 0.0));
        assert_eq!((r.thrust_n, r.torque_nm), (-f.thrust_n, -f.torque_nm));
        assert_eq!(backing.load(w, 0.0), f);
        let b = backing.load(-w, 0.0);
        assert!((b.thrust_n + 0.7 * f.thrust_n).abs() < 1e-12 * f.thrust_n);
        assert!((b.torque_nm + 0.8 * f.torque_nm).abs() < 1e-12 * f.torque_nm);
        assert!(f.thrust_n > 0.0 && f.torque_nm > 0.0);
    }

    fn b4_70(d: f64, va: f64) -> OpenWaterPropeller {
        OpenWaterPropeller::new(
            OpenWaterCurves::BSeries {
                series: BSeries::new(4, 1.0, 0.7),
                viscosity_m2_per_s: None,
            },
            d,
            1025.0,
            va,
        )
    }

    #[test]
    fn bollard_load_is_k_rho_n2_d5_and_d4() {
        let p = b4_70(0.08, 0.0);
        let w = 2.0 * PI * 15.0;
        let l = p.load_at(w);
        // K_Q = Q/(ρn²D⁵), K_T = T/(ρn²D⁴): thrust is a force, one power of D fewer
        let s = 1025.0 * 225.0 * 0.08f64.powi(5);
        assert!((l.torque_nm - p.coefficients(0.0, 15.0, 0.0).1 * s).abs() < 1e-15);
        assert!((l.thrust_n / (s / 0.08) - 0.4547).abs() < 1e-3);
        // dimensions: T·D/Q = K_T/K_Q (a pure number), 0.4547/0.0627 for B4-70 at J = 0
        let ratio = l.thrust_n * 0.08 / l.torque_nm;
        let (kt, kq) = p.coefficients(0.0, 15.0, 0.0);
        assert!((ratio - kt / kq).abs() < 1e-12 && ratio > 5.0, "{ratio}");
        // T ∝ D⁴ at fixed speed
        let t2 = b4_70(0.16, 0.0).load_at(w).thrust_n / l.thrust_n;
        assert!((t2 - 16.0).abs() < 1e-12, "{t2}");
        // Q ∝ D⁵ at fixed speed
        let r = b4_70(0.16, 0.0).load_at(w).torque_nm / l.torque_nm;
        assert!((r - 32.0).abs() < 1e-12, "{r}");
    }

    #[test]
    fn load_is_odd_finite_and_continuous_through_zero_speed() {
        for va in [0.0, 0.5, 2.0] {
            let p = b4_70(0.1, va);
            let mut prev = p.load_at(-1e-3);
            for i in -1000..=1000 {
                let w = i as f64 * 1e-6;
                let l = p.load_at(w);
                assert!(l.torque_nm.is_finite() && l.thrust_n.is_finite());
                assert!((l.torque_nm - prev.torque_nm).abs() < 1e-9, "va {va} w {w}");
                assert_eq!(p.load_at(-w).torque_nm, -l.torque_nm);
                prev = l;
            }
            assert_eq!(p.load_at(0.0), HydroLoad::default());
        }
    }

    #[test]
    fn advance_speed_moves_along_the_curve() {
        let p = b4_70(0.1, 0.6);
        // n = 10 r/s, D = 0.1 m, V_a = 0.6 m/s: J = 0.6 (the regularisation shifts it by 5e-7)
        let j = p.advance_ratio(10.0, 0.6);
        assert!((j - 0.6).abs() < 1e-6, "{j}");
        let l = p.load_at(2.0 * PI * 10.0);
        // K_T = T/(ρn²D⁴)
        let s = 1025.0 * 100.0 * 1e-4;
        assert!((l.thrust_n / s - 0.2256).abs() < 2e-4, "{}", l.thrust_n / s);
    }
}
